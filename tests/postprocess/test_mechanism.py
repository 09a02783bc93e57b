"""vibroBed tests: below-bubble pressure ratio on synthetic fields with known caps.

License: GPL-3.0-or-later
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

from vtk_cases import slab_mesh
from vibrobed.bubbles import DetectionSettings
from vibrobed.cli import main
from vibrobed.frames import Frame, PixelGrid
from vibrobed.mechanism import MechanismSettings, band_ratio, bubble_bands, frame_ratio, measure, paired

PIXEL = 0.002
GRID = PixelGrid(0.0, 0.2, 0.0, 0.2, PIXEL)  # 100 x 100 pixels, row 0 at the bottom
SIDE = 10  # square bubbles of 10 x 10 pixels
DEPTH = round(math.sqrt(4 * SIDE * SIDE / math.pi))  # their equivalent diameter in pixels, 11
BUBBLES = ((40, 20), (40, 60), (70, 40))  # (lowest row, leftmost column)


def _alpha(bubbles=BUBBLES) -> np.ndarray:
    alpha = np.full(GRID.shape, 0.6, dtype=np.float32)
    for row, col in bubbles:
        alpha[row:row + SIDE, col:col + SIDE] = 0.0
    return alpha


def _cap_mask(bubbles=BUBBLES) -> np.ndarray:
    """The known band: the bubble's columns, DEPTH rows below its lowest row."""
    cap = np.zeros(GRID.shape, dtype=bool)
    for row, col in bubbles:
        if row - DEPTH >= 0:
            cap[row - DEPTH:row, col:col + SIDE] = True
    return cap


def _hydrostatic() -> np.ndarray:
    _, y = GRID.pixel_centres()
    return 1000.0 * (1.0 + (0.2 - y) / 0.2)  # grows downwards, as a bed's weight


SETTINGS = MechanismSettings(DetectionSettings(gas_threshold=0.8, min_diameter_pixels=3,
                                               drop_touching_free_surface=True))


def _ratio(alpha, pressure, time=0.0):
    result, _ = frame_ratio(Frame(alpha, time, GRID), Frame(pressure, time, GRID, "pressure"), SETTINGS)
    return result


def test_band_mask_is_the_known_region_below_each_bubble():
    labels = np.zeros(GRID.shape, dtype=np.int32)
    for k, (row, col) in enumerate(BUBBLES, start=1):
        labels[row:row + SIDE, col:col + SIDE] = k
    diameters = np.full(len(BUBBLES), math.sqrt(4 * SIDE * SIDE / math.pi))
    band, fitting = bubble_bands(labels, diameters)
    assert fitting == 3
    assert np.array_equal(band, _cap_mask())
    deeper, _ = bubble_bands(labels, diameters, depth_diameters=2.0)
    assert deeper.sum() == 3 * SIDE * round(2 * diameters[0])


def test_multiplicative_cap_gives_its_factor_over_a_hydrostatic_bed():
    pressure = _hydrostatic()
    pressure[_cap_mask()] *= 1.5
    result = _ratio(_alpha(), pressure)
    assert result.bubbles == 3 and result.bands == 3
    assert result.ratio == pytest.approx(1.5, rel=1e-12)


def test_additive_cap_on_a_uniform_bed():
    pressure = np.full(GRID.shape, 200.0)
    pressure[_cap_mask()] += 300.0
    result = _ratio(_alpha(), pressure)
    assert result.ratio == pytest.approx(500.0 / 200.0, rel=1e-12)
    assert result.band_pressure == pytest.approx(500.0)
    assert result.control_pressure == pytest.approx(200.0)


def test_no_cap_gives_one_even_with_a_vertical_gradient_and_noise():
    assert _ratio(_alpha(), _hydrostatic()).ratio == pytest.approx(1.0, abs=1e-12)
    noisy = _hydrostatic() * (1 + 0.05 * np.random.default_rng(3).standard_normal(GRID.shape))
    assert _ratio(_alpha(), noisy).ratio == pytest.approx(1.0, abs=0.02)


def test_a_cap_elsewhere_does_not_count_and_a_cut_band_is_skipped():
    pressure = _hydrostatic()
    # a high-pressure patch between bubbles, away from every band: raises the control, ratio < 1
    pressure[30:40, 40:50] *= 2.0
    assert _ratio(_alpha(), pressure).ratio < 1.0
    # a bubble too close to the bottom for a full band: detected, but no band
    low = ((5, 80),) + BUBBLES
    p = _hydrostatic()
    p[_cap_mask(BUBBLES)] *= 1.5
    result = _ratio(_alpha(low), p)
    assert result.bubbles == 4 and result.bands == 3
    assert result.ratio == pytest.approx(1.5, rel=1e-12)


def test_voids_the_detection_drops_are_not_control():
    """A 2 x 2 void (below the minimum bubble size) at a band's height holds no pressure; it must not lower
    the control (it would make the ratio 1.5 x (N/(N-4)) instead of 1.5)."""
    alpha = _alpha()
    alpha[33:35, 45:47] = 0.0
    pressure = _hydrostatic()
    pressure[_cap_mask()] *= 1.5
    pressure[33:35, 45:47] = 0.0
    result = _ratio(alpha, pressure)
    assert result.bubbles == 3
    assert result.ratio == pytest.approx(1.5, rel=1e-12)


def test_frame_without_bubbles_has_an_undefined_ratio_and_runs_average():
    empty = _ratio(np.full(GRID.shape, 0.6, dtype=np.float32), _hydrostatic())
    assert empty.bands == 0 and math.isnan(empty.ratio)
    frames = []
    for k, factor in enumerate((1.2, 1.4, 1.6)):
        p = _hydrostatic()
        p[_cap_mask()] *= factor
        frames.append((Frame(_alpha(), 0.1 * k, GRID), Frame(p, 0.1 * k, GRID, "pressure")))
    frames.append((Frame(np.full(GRID.shape, 0.6, dtype=np.float32), 0.3, GRID), Frame(_hydrostatic(), 0.3, GRID)))
    summary = measure(frames, SETTINGS).summary()
    assert summary["frames"] == 4 and summary["frames_with_bands"] == 3
    # without any band the last frame is still kept for the figure
    bare = measure(frames[-1:], SETTINGS)
    assert bare.shown is not None and bare.shown[0].time == 0.3 and math.isnan(bare.shown[3].ratio)
    # a chosen figure time draws the nearest frame, with or without bands
    for wanted, drawn in ((0.12, 0.1), (0.29, 0.3)):
        chosen = measure(frames, MechanismSettings(SETTINGS.detection, figure_time=wanted)).shown
        assert chosen[0].time == pytest.approx(drawn)
    assert summary["ratio"]["mean"] == pytest.approx(1.4)
    assert summary["ratio"]["sd"] == pytest.approx(0.2)


def test_pairing_by_time_skips_unmatched_frames():
    a = [Frame(_alpha(), t, GRID) for t in (0.0, 0.1, 0.2, 0.3)]
    p = [Frame(_hydrostatic(), t, GRID) for t in (0.1, 0.3, 0.4)]
    assert [(x.time, y.time) for x, y in paired(a, p)] == [(0.1, 0.1), (0.3, 0.3)]


def _write_case(case: Path, factor: float, times=(0.0, 0.05, 0.1)) -> Path:
    """vtkWrite-like frames of alpha.particles and a pressure field on a mesh whose cells are the pixels."""
    mesh = slab_mesh(0.2, 0.2, PIXEL)
    out = case / "postProcessing" / "vtkWrite"
    out.mkdir(parents=True)
    entries = []
    pressure = _hydrostatic()
    pressure[_cap_mask()] *= factor
    for k, t in enumerate(times):
        block = mesh.copy()
        block.cell_data["alpha.particles"] = _alpha().ravel()
        block.cell_data["pParticles"] = pressure.ravel()
        name = f"{case.name}_{k}.vtm"
        pv.MultiBlock({"internal": block}).save(out / name)
        entries.append({"name": name, "time": t})
    (out / f"{case.name}.vtm.series").write_text(json.dumps({"file-series-version": "1.0", "files": entries}))
    return case


def test_cli_on_vtk_frames_writes_json_csv_and_figure(tmp_path, capsys):
    case = _write_case(tmp_path / "capped", 1.5)
    out = tmp_path / "out"
    assert main(["mechanism", str(case), "--pressure-field", "pParticles", "--pixel-size", str(PIXEL),
                 "-o", str(out)]) == 0
    content = json.loads((out / "mechanism.json").read_text())
    assert content["frames"] == 3
    assert content["ratio"]["mean"] == pytest.approx(1.5, rel=1e-5)
    assert content["ratio"]["sd"] == pytest.approx(0.0, abs=1e-6)
    assert (out / "mechanism.png").stat().st_size > 0 and (out / "mechanism.csv").exists()
    assert content["colour_scales"]["solids_fraction"] == [0.0, 0.65]
    assert "1.5" in capsys.readouterr().out
    # unknown field: bad data, exit 1; missing option: usage, exit 2
    assert main(["mechanism", str(case), "--pressure-field", "nope", "--pixel-size", str(PIXEL),
                 "-o", str(tmp_path / "o2")]) == 1
    with pytest.raises(SystemExit) as stop:
        main(["mechanism", str(case), "-o", str(tmp_path / "o3")])
    assert stop.value.code == 2


# --------------------------------------------------------------------------- #
# Fig. 5-form zoom figure from particle dumps
# --------------------------------------------------------------------------- #

LATTICE = 1e-3  # simple-cubic spacing of the dumped particles
RADIUS = 0.45e-3
SLAB = 4e-3


def _dumped_bed(tmp_path: Path, steps=(0, 100, 200)) -> tuple[Path, np.ndarray]:
    """A 40 x 40 x 4 lattice with an 8 mm void; the left half moves down-right, the right half up;
    each particle's stress trace gives 1 + (row index) weights of contact force."""
    i, j, k = np.meshgrid(np.arange(40), np.arange(40), np.arange(4), indexing="ij")
    positions = np.column_stack([(i.ravel() + 0.5) * LATTICE, (j.ravel() + 0.5) * LATTICE,
                                 (k.ravel() + 0.5) * LATTICE])
    x, y = positions[:, 0], positions[:, 1]
    keep = ~((x > 0.016) & (x < 0.024) & (y > 0.020) & (y < 0.028))
    positions = positions[keep]
    x, y = positions[:, 0], positions[:, 1]
    velocity = np.where((x < 0.02)[:, None], [0.01, -0.02, 0.0], [0.0, 0.03, 0.0])
    weight = 2500.0 * 4.0 / 3.0 * math.pi * RADIUS**3 * 9.81
    ratio = 1.0 + np.floor(y / LATTICE)
    stress = np.zeros((len(positions), 6))
    stress[:, :3] = -(ratio * RADIUS * weight / 3.0)[:, None]  # -tr(s) = r W x ratio
    post = tmp_path / "post"
    post.mkdir()
    for step in steps:
        cloud = pv.PolyData(positions)
        cloud.point_data["radius"] = np.full(len(positions), RADIUS)
        cloud.point_data["v"] = velocity
        cloud.point_data["c_stress[1-6]"] = stress
        cloud.save(post / f"stress_{step}.vtp")
    return post, ratio


def test_zoom_panel_bins_the_zoom_region_and_keeps_particle_values(tmp_path):
    from vibrobed.mechanism import zoom_panel
    from vibrobed.readers import TimedFile

    post, ratio = _dumped_bed(tmp_path, steps=(0,))
    zoom = PixelGrid(0.010, 0.030, 0.004, 0.016, 2e-3)  # below the void, 10 x 6 bins
    panel = zoom_panel(TimedFile(0.0, post / "stress_0.vtp"), zoom, SLAB, 2500.0)
    full = 16 * 4.0 / 3.0 * math.pi * RADIUS**3 / (zoom.pixel_area * SLAB)  # 2 x 2 x 4 particles per bin
    assert panel.alpha == pytest.approx(np.full(zoom.shape, full), rel=1e-12)
    # arrow cells of 2 mm: the left five columns move (0.01, -0.02), the right five (0, 0.03)
    assert panel.arrows.shape == (6, 10)
    assert panel.velocity[:, :5] == pytest.approx(np.broadcast_to([0.01, -0.02], (6, 5, 2)))
    assert panel.velocity[:, 5:] == pytest.approx(np.broadcast_to([0.0, 0.03], (6, 5, 2)))
    assert panel.inside.sum() == 20 * 12 * 4
    assert panel.contact_force == pytest.approx(ratio, rel=1e-12)


def test_mechanism_draws_the_zoom_figure_of_two_dumps(tmp_path):
    post, _ = _dumped_bed(tmp_path)
    out = tmp_path / "out"
    args = ["mechanism", str(post), "--kind", "liggghts", "--pressure-field", "c_stress", "--contact-force", "2500",
            "--window", "0", "0.04", "0", "0.04", "--pixel-size", "2e-3", "--slab-thickness", str(SLAB),
            "--dem-timestep", "1e-5", "--zoom", "0.010", "0.030", "0.004", "0.016", "-o", str(out)]
    assert main(args) == 0
    content = json.loads((out / "mechanism.json").read_text())
    assert content["figures"] == ["mechanism.png", "zoom.png"]
    assert (out / "zoom.png").stat().st_size > 10_000
    zoom = content["zoom"]
    # the figure frame (the first with the most bands, t = 0) and the next dump
    assert zoom["times"] == pytest.approx([0.0, 1e-3])
    # zoomed rows 4..15: the mean of 1 + row index is 10.5
    assert zoom["zoom_mean_contact_force_over_weight"] == pytest.approx([10.5, 10.5])
    assert zoom["colour_scales"]["longest_arrow_m_s"] == pytest.approx(0.03)  # the right half, upwards
    assert main([*args[:-2], "--zoom-times", "0.002", "-o", str(tmp_path / "out2")]) == 0
    assert json.loads((tmp_path / "out2" / "mechanism.json").read_text())["zoom"]["times"] == pytest.approx([2e-3])
    # a zoom figure needs the particle density and particle dumps
    assert main([a for a in args if a not in ("--contact-force", "2500")][:-2] + ["-o", str(tmp_path / "o3")]) == 1
