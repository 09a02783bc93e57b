"""vibroBed tests: the rows' spacing from their passage (rowpassage), on heaving beds with a
freeboard and a start-up transient whose voids are clear only in the upper bed, as in the slab's
two-fluid runs: there a frame rarely holds two rows, and the per-frame spacing cannot see them.

License: GPL-3.0-or-later
"""

import numpy as np
import pytest

from synthetic import HeavingBed, Lattice, heaving_frames, lattice_centres
from vibrobed.analysis import AnalysisSettings, run_analysis
from vibrobed.errors import VibrobedError
from vibrobed.frames import Frame, PixelGrid
from vibrobed.rowpassage import RowPassage, RowPassageSettings, describe
from vibrobed.sources import FrameSource

GRID = PixelGrid(0.0, 0.2, 0.0, 0.30, 2e-3)
BED = HeavingBed()  # surface 0.12 m heaving +-0.01 m, starting 0.03 m lower
PER_PERIOD = 10
TIMES = [k * BED.period / PER_PERIOD for k in range(12 * PER_PERIOD + 1)]
SPIN_UP = 3 * BED.period
# the slab's proportions: 12 mm voids, rows a period apart rising at 0.33 m/s (66 mm apart)
LATTICE = Lattice(rise_speed=0.33, lambda_h=0.05, diameter=0.012, y_start=0.02, bed_height=GRID.y1)
GREY_SOLIDS = 0.3  # a void below the clear height: gas fraction 0.7, under the 0.8 threshold


def _grey_below(frames, clear_from: float):
    """The voids (solids fraction 0 inside the bed) below ``clear_from`` made grey."""
    _, y = GRID.pixel_centres()
    for frame in frames:
        data = frame.data.copy()
        data[(data == 0.0) & (y < clear_from)] = GREY_SOLIDS
        yield Frame(data, frame.time, frame.grid)


def _source(centres_at, clear_from: float = 0.0, diameter: float = LATTICE.diameter) -> FrameSource:
    return FrameSource("synthetic", "synthetic heaving bed", GRID, len(TIMES),
                       lambda: _grey_below(heaving_frames(GRID, BED, TIMES, centres_at, diameter), clear_from))


def _analyse(source: FrameSource, tmp_path) -> dict:
    settings = AnalysisSettings(frequency=1 / BED.period, spin_up=SPIN_UP, progress=False, window_mode="bed",
                                bubbles=True)
    return run_analysis(source, settings, tmp_path, "synthetic")


def rising_random_centres(rate: float, speed: float = 0.33, seed: int = 5):
    """Chaotic bubbling that still rises: bubbles born at random times (``rate`` per second) and
    places at 20 mm, rising at ``speed``; the same time always gives the same bubbles."""
    rng = np.random.default_rng(seed)
    span = TIMES[-1] + 1.0
    births = np.sort(rng.uniform(-1.0, span, int(rate * (span + 1.0))))
    xs = rng.uniform(GRID.x0 + 0.01, GRID.x1 - 0.01, births.size)

    def centres_at(time: float, _index: int) -> np.ndarray:
        y = 0.02 + speed * (time - births)
        alive = (time >= births) & (y < BED.surface(time))
        return np.column_stack([xs[alive], y[alive]])
    return centres_at


@pytest.mark.parametrize("clear_from", [0.06, 0.0], ids=["clear-in-the-upper-bed", "clear-throughout"])
def test_a_lattice_keeps_its_row_spacing_where_frames_show_one_row(tmp_path, clear_from):
    summary = _analyse(_source(lattice_centres(GRID, LATTICE), clear_from), tmp_path)
    passage, bubbles = summary["row_passage"], summary["bubbles"]
    print(describe(passage), f"| per-frame lambda_V {bubbles['lambda_V']}")
    assert passage["period"] == pytest.approx(LATTICE.period, rel=0.02)
    assert passage["period_over_T"] == pytest.approx(1.0, rel=0.02)
    assert passage["phase_speed"] == pytest.approx(LATTICE.rise_speed, rel=0.05)
    assert passage["lambda_v"] == pytest.approx(LATTICE.lambda_v, rel=0.05)
    assert "row_passage.png" in summary["figures"] and (tmp_path / "row_passage.png").stat().st_size > 0
    if clear_from > 0:
        # the voids are clear from 60 mm to the window's top (about 108 mm): 48 mm, less than
        # the 66 mm spacing, so no frame holds two rows and the per-frame spacing has no sample
        assert passage["band"][0] >= clear_from - LATTICE.diameter / 2
        assert bubbles["lambda_V"]["count"] == 0
    else:
        # the band (about 20-108 mm) is taller than the spacing: the lag is followed past the
        # heights where the row before correlates as well
        assert passage["band"][1] - passage["band"][0] > LATTICE.lambda_v


@pytest.mark.parametrize("seed", [1, 2])
def test_chaotic_rising_bubbles_have_no_row_spacing(tmp_path, seed):
    # bubbles born at random, three a period on average, rising steadily: their passage
    # autocorrelates by chance at one lag or another (up to about 0.4 over ten seeds), seldom at
    # a lag and its double
    summary = _analyse(_source(rising_random_centres(rate=15.0, seed=seed), clear_from=0.06), tmp_path)
    passage = summary["row_passage"]
    print(describe(passage), passage.get("period_peak"))
    assert summary["bubbles"]["bubbles_per_frame"]["mean"] > 1.0  # there are voids, rising
    assert passage["lambda_v"] is None and passage["period"] is None
    assert passage["why"] == "the voids pass at no regular interval"


def test_a_bed_that_only_heaves_has_no_row_passage(tmp_path):
    summary = _analyse(_source(None), tmp_path)
    passage = summary["row_passage"]
    assert passage["frames"] > 50 and passage["lambda_v"] is None
    assert "row_passage.png" in summary["figures"]  # drawn all the same: an empty picture says it too
    assert passage["why"] == "no void pixel in any frame"


def test_row_passage_needs_evenly_spaced_frames_and_a_positive_period():
    passage = RowPassage(RowPassageSettings(spin_up=0.0))
    for t in (0.0, 0.02, 0.04, 0.07, 0.09):
        passage.push(Frame(np.full(GRID.shape, 0.6, dtype=np.float32), t, GRID))
    assert passage.summary()["why"] == "frames not evenly spaced in time"
    with pytest.raises(VibrobedError, match="period must be positive"):
        RowPassageSettings(period=0.0)
