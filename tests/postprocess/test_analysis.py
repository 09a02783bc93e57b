"""vibroBed tests: the analysis of a run in the bed window, on beds with a freeboard, a heaving
surface and a start-up transient (synthetic frames with known structure).

The bed (mean surface 0.12 m, heaving +-0.01 m at f, starting 0.03 m lower and expanding over
the first two periods) fills 40 % of a 0.30 m high domain.  The whole-domain numbers are
asserted too: they show that these beds hold the confounder the bed window removes.

License: GPL-3.0-or-later
"""

import csv

import numpy as np
import pytest

from synthetic import HeavingBed, Lattice, SloshingBed, heaving_frames, lattice_centres, random_centres
from vibrobed.analysis import AnalysisSettings, run_analysis
from vibrobed.errors import VibrobedError
from vibrobed.frames import BedWindowSettings, PixelGrid
from vibrobed.sources import FrameSource

GRID = PixelGrid(0.0, 0.2, 0.0, 0.30, 2e-3)
BED = HeavingBed()
PER_PERIOD = 10
TIMES = [k * BED.period / PER_PERIOD for k in range(12 * PER_PERIOD + 1)]
SPIN_UP = 3 * BED.period  # after the transient


def _source(centres_at=None, noise: float = 0.0, grid: PixelGrid = GRID, bed: HeavingBed = BED,
            window_given: bool = False, diameter: float = 0.02) -> FrameSource:
    return FrameSource("synthetic", "synthetic heaving bed", grid, len(TIMES),
                       lambda: heaving_frames(grid, bed, TIMES, centres_at, diameter, noise=noise), window_given)


def _analyse(source: FrameSource, tmp_path, mode: str = "auto", bubbles: bool = False, **extra) -> dict:
    settings = AnalysisSettings(frequency=1 / BED.period, spin_up=SPIN_UP, progress=False, window_mode=mode,
                                bubbles=bubbles, **extra)
    return run_analysis(source, settings, tmp_path / mode, "synthetic")


def _r(summary: dict, key: str = "r", lag: str = "2T") -> float | None:
    return summary["correlation"][key][lag]["mean"]


def test_chaotic_bubbles_are_unstructured_in_the_bed_window(tmp_path):
    source = _source(random_centres(GRID, BED, bubbles=8))
    bed = _analyse(source, tmp_path, "bed")
    full = _analyse(source, tmp_path, "full")
    print(f"random bubbles r(2T): bed window {_r(bed):.3f}, whole domain {_r(full):.3f}; "
          f"fluctuation r(2T) bed {_r(bed, 'r_fluctuation'):.3f}")
    assert bed["window"]["mode"] == "bed"
    assert abs(_r(bed)) < 0.1 and abs(_r(bed, "r", "1T")) < 0.1
    assert abs(_r(bed, "r_fluctuation")) < 0.1
    assert bed["correlation"]["r"]["2T"]["count"] > 50
    # The confounder: the bed/freeboard contrast of the heaving surface, same phase every T.
    assert full["window"]["mode"] == "full" and _r(full) > 0.6


def test_triangular_lattice_repeats_every_two_periods_in_the_bed_window(tmp_path):
    source = _source(lattice_centres(GRID, Lattice(bed_height=GRID.y1)))
    bed = _analyse(source, tmp_path, "bed")
    full = _analyse(source, tmp_path, "full")
    print(f"lattice r(2T), r(T): bed window {_r(bed):.3f}, {_r(bed, 'r', '1T'):.3f}; "
          f"whole domain {_r(full):.3f}, {_r(full, 'r', '1T'):.3f}")
    assert _r(bed) - _r(bed, "r", "1T") > 0.9
    assert _r(bed, "r_fluctuation") - _r(bed, "r_fluctuation", "1T") > 0.9
    # In the whole domain the freeboard makes even the half-shifted rows look alike.
    assert _r(full, "r", "1T") > 0.6 and _r(full) - _r(full, "r", "1T") < 0.3


def _rows(summary: dict, lag: str) -> float | None:
    return summary["lateral_rows"]["r"][lag]["mean"]


def test_rows_of_a_lattice_alternate_by_half_a_spacing_in_the_upper_bed(tmp_path):
    lattice = Lattice(bed_height=GRID.y1)
    rows = _analyse(_source(lattice_centres(GRID, lattice)), tmp_path, "bed")["lateral_rows"]
    print(f"lattice rows: r(2T) {rows['r']['2T']['mean']:.2f}, r(T) {rows['r']['1T']['mean']:.2f}, "
          f"spacing {rows['wavelength'] * 1e3:.1f} mm, shift {rows['shift_1T'] * 1e3:.1f} mm")
    # r(T) is not -1: dips 20 mm wide every 50 mm, shifted by 25 mm, do not overlap, and the
    # shifted rows hold one bubble fewer (3 instead of 4 at the walls)
    assert rows["r"]["1T"]["mean"] < -0.25 and rows["r"]["2T"]["mean"] > 0.9
    assert rows["wavelength"] == pytest.approx(lattice.lambda_h, rel=0.05)
    assert rows["shift_over_wavelength"] == pytest.approx(0.5, abs=0.08) and rows["shift_pairs"] > 50
    assert rows["band"]["y0"] > 0.04 and rows["band"]["y1"] < BED.lowest_after_transient


def test_rows_of_chaotic_bubbles_do_not_alternate_and_a_bed_without_bubbles_has_none(tmp_path):
    chaotic = _analyse(_source(random_centres(GRID, BED, bubbles=8)), tmp_path, "bed")
    print(f"random rows: r(2T) {_rows(chaotic, '2T'):.2f}, r(T) {_rows(chaotic, '1T'):.2f}")
    assert abs(_rows(chaotic, "2T")) < 0.2 and abs(_rows(chaotic, "1T")) < 0.2
    flat = _analyse(_source(), tmp_path, "bed")["lateral_rows"]
    assert flat["r"]["2T"]["mean"] is None and flat["r"]["1T"]["mean"] is None
    assert flat["r"]["2T"]["undefined_after_spin_up"] > 0
    assert flat["wavelength"] is None and flat["shift_1T"] is None


def test_lattice_spacings_from_the_pattern_in_a_heaving_bed_and_none_for_chaos(tmp_path):
    lattice = Lattice(bed_height=GRID.y1)
    pattern = _analyse(_source(lattice_centres(GRID, lattice)), tmp_path, "bed")["pattern"]
    print(f"lattice pattern: {pattern}")
    assert pattern["lambda_h"] == pytest.approx(lattice.lambda_h, abs=GRID.pixel_size)
    assert pattern["lambda_v"] == pytest.approx(lattice.lambda_v, abs=GRID.pixel_size)
    assert pattern["row_shift"] == pytest.approx(0.5, abs=0.05)
    chaotic = _analyse(_source(random_centres(GRID, BED, bubbles=8)), tmp_path / "chaotic", "bed")["pattern"]
    assert chaotic["frames"] > 50 and chaotic["lambda_v"] is None and chaotic["lambda_h"] is None
    flat = _analyse(_source(), tmp_path / "flat", "bed")
    assert flat["pattern"]["frames"] == 0 and "pattern.png" not in flat["figures"]


def _ragged(centres_at, scatter: float, seed: int = 11):
    """``centres_at`` with every bubble moved up or down by up to ``scatter``, anew each frame."""
    def moved(time: float, index: int) -> np.ndarray:
        centres = centres_at(time, index).copy()
        centres[:, 1] += np.random.default_rng([seed, index]).uniform(-scatter, scatter, len(centres))
        return centres
    return moved


def test_ragged_rows_in_a_heaving_bed_keep_their_spacing_and_their_count(tmp_path):
    # Bubbles 12 mm across, rows 36 mm apart: the slab's proportions.  Scattered in height by up
    # to half a diameter, as the slab's rows are, the rows must still read as rows.
    lattice = Lattice(rise_speed=0.18, lambda_h=0.05, diameter=0.012, y_start=0.02, bed_height=GRID.y1)
    level = _analyse(_source(lattice_centres(GRID, lattice), diameter=lattice.diameter), tmp_path / "level", "bed",
                     bubbles=True)["bubbles"]
    ragged = _analyse(_source(_ragged(lattice_centres(GRID, lattice), 0.5 * lattice.diameter), diameter=lattice.diameter),
                      tmp_path / "ragged", "bed", bubbles=True)["bubbles"]
    print(f"level: lambda_V {level['lambda_V']['mean']}, per row {level['bubbles_per_row']['mean']}; "
          f"ragged: lambda_V {ragged['lambda_V']['mean']}, per row {ragged['bubbles_per_row']['mean']}")
    assert level["lambda_V"]["mean"] == pytest.approx(lattice.lambda_v, abs=GRID.pixel_size)
    assert ragged["lambda_V"]["mean"] == pytest.approx(lattice.lambda_v, rel=0.1)
    assert ragged["bubbles_per_row"]["mean"] == pytest.approx(level["bubbles_per_row"]["mean"], rel=0.1)
    assert ragged["bubbles_per_row"]["mean"] > 2.0


def test_the_voids_of_every_frame_after_the_spin_up_are_written_with_place_and_size(tmp_path):
    lattice = Lattice(bed_height=GRID.y1)
    summary = _analyse(_source(lattice_centres(GRID, lattice)), tmp_path, "bed", bubbles=True)
    with open(tmp_path / "bed" / "voids.csv") as handle:
        voids = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(handle)]
    frames = summary["bubbles"]["bubbles_per_frame"]
    assert len(voids) == round(frames["mean"] * frames["count"]) and min(v["t"] for v in voids) >= SPIN_UP - 1e-9
    # one frame's voids are the lattice's discs inside the window, at their centres and size
    t = TIMES[4 * PER_PERIOD + 3]
    mine = sorted((v["x"], v["y"]) for v in voids if abs(v["t"] - t) < 1e-9)
    window = summary["window"]
    r = lattice.diameter / 2
    inside = sorted((x, y) for x, y in lattice.centres(t, GRID.x1 - GRID.x0)
                    if window["y0"] + 2 * GRID.pixel_size < y - r and y + r < window["y1"])
    assert len(mine) == len(inside) > 0
    # the summary names the analysis code that made it, so a later re-analysis is traceable
    from vibrobed.provenance import head_commit
    assert summary["code"]["commit"] == head_commit() and summary["code"]["uncommitted"] >= 0
    assert np.allclose(mine, inside, atol=GRID.pixel_size)
    assert all(abs(v["D"] - lattice.diameter) < 2 * GRID.pixel_size for v in voids if abs(v["t"] - t) < 1e-9)


def test_phases_in_the_bed_window_exclude_the_freeboard_and_see_the_bubbles(tmp_path):
    # the bed is at 0.6 everywhere outside its bubbles; the freeboard above the heaving surface
    # would read as bubble if the window let it in
    lattice = Lattice(bed_height=GRID.y1)
    phases = _analyse(_source(lattice_centres(GRID, lattice)), tmp_path, "bed")["phases"]
    assert phases["emulsion_alpha"]["mean"] == pytest.approx(0.6, abs=1e-6)
    assert 0.02 < phases["bubble_fraction"]["mean"] < 0.2
    flat = _analyse(_source(), tmp_path / "flat", "bed")["phases"]
    assert flat["bubble_fraction"]["mean"] == 0.0 and flat["emulsion_alpha"]["count"] > 50


@pytest.mark.parametrize("mode", [1, 2])
def test_a_sloshing_surface_is_flagged(tmp_path, mode):
    # The surface sloshes at f/2 with a gas pocket under its lowest point: the bed window then
    # shows the f/2 contrast of a lattice (the confounder), and the surface modes give it away.
    bed = SloshingBed(mode=mode)
    source = FrameSource("synthetic", "synthetic sloshing bed", GRID, len(TIMES),
                         lambda: (bed.frame(GRID, t) for t in TIMES))
    summary = _analyse(source, tmp_path, "bed")
    sloshing = summary["sloshing"]
    entry = sloshing["modes"][mode - 1]
    print(f"sloshing mode {mode}: r(2T) {_r(summary):.2f}, r(T) {_r(summary, 'r', '1T'):.2f}; "
          f"a{mode} rms {entry['rms'] * 1e3:.1f} mm, r(T) {entry['r']['1T']['mean']:.2f}")
    assert _r(summary) - _r(summary, "r", "1T") > 0.3
    assert sloshing["detected"] and sloshing["mode"] == mode
    assert entry["n"] == mode and entry["r"]["1T"]["mean"] < -0.9 and entry["r"]["2T"]["mean"] > 0.9
    assert entry["rms"] == pytest.approx(bed.amplitude / np.sqrt(2), rel=0.15)  # a_n = amplitude cos(pi t/T)
    with open(tmp_path / "bed" / "bed_surface.csv") as handle:
        assert {"a1", "a2"} <= set(next(csv.DictReader(handle)))
    assert (tmp_path / "bed" / "bed_surface.png").stat().st_size > 0 and "bed_surface.png" in summary["figures"]


def test_a_weak_surface_wave_is_measured_but_not_flagged(tmp_path):
    # 6 mm on a 60 mm bed (rms 7 % of its height, below the 10 % floor): a two-fluid bed's
    # weak f/2 surface wave, not a sloshing bed
    bed = SloshingBed(mode=2, amplitude=0.006)
    source = FrameSource("synthetic", "weak surface wave", GRID, len(TIMES),
                         lambda: (bed.frame(GRID, t) for t in TIMES))
    sloshing = _analyse(source, tmp_path, "bed")["sloshing"]
    assert sloshing["modes"][1]["r"]["1T"]["mean"] < -0.9 and not sloshing["detected"]


def test_a_lattice_chaotic_bubbles_and_a_heaving_surface_do_not_slosh(tmp_path):
    for name, centres in (("lattice", lattice_centres(GRID, Lattice(bed_height=GRID.y1))),
                          ("lattice-surface", lattice_centres(GRID, Lattice(bed_height=BED.height))),
                          ("random", random_centres(GRID, BED, bubbles=8)), ("heave", None)):
        summary = _analyse(_source(centres), tmp_path / name, "bed")
        print(name, [(m["n"], round(m["rms"] * 1e3, 2), m["r"]["1T"]["mean"]) for m in summary["sloshing"]["modes"]])
        assert not summary["sloshing"]["detected"], name


def test_a_bed_that_only_heaves_never_reads_as_structured(tmp_path):
    uniform = _analyse(_source(), tmp_path, "bed")
    for key in ("r", "r_fluctuation"):
        for lag in ("2T", "1T"):
            stat = uniform["correlation"][key][lag]
            assert stat["mean"] is None and stat["count"] == 0
            assert stat["undefined_after_spin_up"] == stat["pairs_total"] - sum(
                1 for t in TIMES if t < SPIN_UP and t + float(lag[:-1]) * BED.period <= TIMES[-1] + 1e-9)
    # Noise below the variance floor (0.3 % of the bed's 0.6): still undefined, not noise r.
    quiet = _analyse(_source(noise=0.002), tmp_path / "quiet", "bed")
    assert quiet["correlation"]["r"]["2T"]["mean"] is None
    # Noise above it: defined, and near zero (nothing repeats).
    noisy = _analyse(_source(noise=0.03), tmp_path / "noisy", "bed")
    assert abs(_r(noisy)) < 0.1 and abs(_r(noisy, "r_fluctuation")) < 0.1
    # The whole domain reads a perfect repetition (the surface heaves at f): the confounder.
    full = _analyse(_source(), tmp_path, "full")
    print(f"heave only: whole domain r(2T) {_r(full):.3f}, fluctuation r(2T) {_r(full, 'r_fluctuation'):.3f}")
    assert _r(full) > 0.99


def test_base_packing_below_rows_in_a_heaving_bed_and_none_without_bubbles(tmp_path):
    """Rows of bubbles at fixed lateral places (50 mm apart) in the heaving bed, over a base
    15 mm deep that is denser below them (0.63 against 0.57): the bed window's base correlates
    positively with the gas at the rows' heights; a bed that only heaves has nothing to say."""
    lattice = Lattice(bed_height=GRID.y1)
    x, y = GRID.pixel_centres()
    offset = (x - lattice.x_first + lattice.lambda_h / 2) % lattice.lambda_h - lattice.lambda_h / 2
    background = np.where(y < 0.015, np.where(np.abs(offset) < lattice.diameter / 2, 0.63, 0.57), 0.6)

    def aligned(time: float, _index: int) -> np.ndarray:
        centres = lattice.centres(time, GRID.x1 - GRID.x0).copy()
        centres[:, 0] = lattice.x_first + np.round((centres[:, 0] - lattice.x_first) / lattice.lambda_h) \
            * lattice.lambda_h
        return centres

    source = FrameSource("synthetic", "rows over a packed base", GRID, len(TIMES),
                         lambda: heaving_frames(GRID, BED, TIMES, aligned, background=background))
    summary = _analyse(source, tmp_path, "bed")
    birth = summary["row_birth"]
    print(f"rows over a base packed below them: r {birth['min']:+.2f} .. {birth['max']:+.2f} at "
          f"{birth['max_height'] * 1e3:.0f} mm")
    assert birth["max"] > 0.8 and birth["min"] > -0.3
    assert birth["base_band"][0] >= summary["window"]["y0"] - 1e-12
    assert "row_birth.png" in summary["figures"] and (tmp_path / "bed" / "row_birth.png").exists()
    heave = _analyse(_source(), tmp_path / "heave", "bed")["row_birth"]
    assert heave["max"] is None and all(r is None for r in heave["r"])


def test_window_lies_between_the_distributor_margin_and_the_lowest_surface_after_spin_up(tmp_path):
    summary = _analyse(_source(random_centres(GRID, BED, bubbles=8)), tmp_path, bubbles=True, snapshots=3)
    window = summary["window"]
    pixel = GRID.pixel_size
    lowest = BED.lowest_after_transient
    assert window["mode"] == "bed" and (window["x0"], window["x1"]) == (GRID.x0, GRID.x1)
    assert window["y0"] == pytest.approx(2 * pixel)  # default distributor margin: 2 pixels
    assert lowest - 2 * pixel - pixel - 1e-9 <= window["y1"] <= lowest - 2 * pixel + 1e-9
    # Measured surfaces: min/mean/max of the frames after the spin-up (bubbles do not lower them).
    surface = window["surface"]
    assert surface["min"] == pytest.approx(lowest, abs=pixel)
    assert surface["max"] == pytest.approx(BED.height + BED.amplitude, abs=pixel)
    assert surface["mean"] == pytest.approx(BED.height, abs=pixel)
    assert surface["count"] == sum(t >= SPIN_UP for t in TIMES)
    # ... the collapsed start lies below the window top: it did not set it.
    assert BED.surface(0.0) < window["y1"]
    with open(tmp_path / "auto" / "bed_surface.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == len(TIMES)
    assert float(rows[0]["surface"]) == pytest.approx(BED.surface(0.0), abs=pixel)
    # Bubbles: the bed-window surface statistic is the frames' bed surface.
    assert summary["bubbles"]["free_surface_height"]["mean"] == pytest.approx(BED.height, abs=pixel)
    assert summary["bubbles"]["D_b"]["mean"] == pytest.approx(0.02, abs=2 * pixel)
    assert (tmp_path / "auto" / "snapshots.png").stat().st_size > 0 and "snapshots.png" in summary["figures"]
    # The strip shows the developed bed: the last 3 frames of the half-period chain from the spin-up.
    chain = [t for t in TIMES if t >= SPIN_UP][::PER_PERIOD // 2]
    assert summary["snapshot_times"] == pytest.approx(chain[-3:])
    assert TIMES[-1] - summary["snapshot_times"][-1] < BED.period / 2
    # Without the spin-up the transient's collapsed surface sets the window top.
    early = run_analysis(_source(random_centres(GRID, BED, bubbles=8)),
                         AnalysisSettings(frequency=5.0, spin_up=0.0, progress=False, bubbles=False),
                         tmp_path / "early", "early")
    assert early["window"]["y1"] <= BED.surface(0.0) - 2 * pixel + 1e-9


def test_margins_given_window_and_too_shallow_bed(tmp_path):
    source = _source(random_centres(GRID, BED, bubbles=8))
    margins = BedWindowSettings(distributor_margin=0.01, surface_margin=0.02, wall_margin=0.006)
    window = _analyse(source, tmp_path, "bed", bed_window=margins)["window"]
    assert (window["x0"], window["x1"], window["y0"]) == pytest.approx((0.006, 0.194, 0.01))
    assert window["y1"] <= BED.lowest_after_transient - 0.02 + 1e-9
    # A window the user gave is used as it is (mode 'auto' -> 'given') ...
    given_grid = PixelGrid(0.0, 0.2, 0.02, 0.1, 2e-3)
    given = _analyse(_source(random_centres(given_grid, BED, bubbles=8), grid=given_grid, window_given=True),
                     tmp_path / "given", "auto")["window"]
    assert given["mode"] == "given" and (given["y0"], given["y1"]) == pytest.approx((0.02, 0.1))
    # ... and the bed window can be searched inside it (particle dumps bin into --window).
    tall_grid = PixelGrid(0.0, 0.2, 0.0, 0.3, 2e-3)
    inside = _analyse(_source(random_centres(tall_grid, BED, bubbles=8), grid=tall_grid, window_given=True),
                      tmp_path / "inside", "bed")["window"]
    assert inside["mode"] == "bed" and inside["y1"] < BED.lowest_after_transient
    shallow = HeavingBed(height=0.008, amplitude=0.0, collapse=0.0)
    with pytest.raises(VibrobedError, match="bed too shallow for a window"):
        _analyse(_source(grid=GRID, bed=shallow), tmp_path / "shallow", "bed")


def test_second_reading_must_give_the_same_frames(tmp_path):
    passes = iter([TIMES, TIMES[1:]])
    source = FrameSource("synthetic", "changing", GRID, None,
                         lambda: heaving_frames(GRID, BED, next(passes), random_centres(GRID, BED, 8)))
    with pytest.raises(VibrobedError, match="second reading"):
        _analyse(source, tmp_path)


def test_time_mean_is_taken_after_the_spin_up():
    from vibrobed.analysis import first_pass

    first = first_pass(_source(), AnalysisSettings(spin_up=SPIN_UP, progress=False))
    rows_always_bed = GRID.y_centres() < BED.lowest_after_transient
    assert np.allclose(first.time_mean[rows_always_bed], 0.6, atol=1e-6)
    # A row inside the heave is bed for part of the period only; the collapsed start is excluded.
    row = int(np.searchsorted(GRID.y_centres(), BED.height))
    late_times = [t for t in TIMES if t >= SPIN_UP]
    expected = 0.6 * np.mean([BED.surface(t) > GRID.y_centres()[row] for t in late_times])
    assert first.time_mean[row].mean() == pytest.approx(expected, abs=1e-6)
