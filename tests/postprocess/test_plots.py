"""vibroBed tests: figures are written and their data readers check input.

License: GPL-3.0-or-later
"""

import warnings

import numpy as np
import pytest

from synthetic import Lattice, lattice_frames
from vibrobed import plots
from vibrobed.bubbles import DetectionSettings, detect_bubbles
from vibrobed.errors import VibrobedError
from vibrobed.frames import PixelGrid


def _png_size(path):
    import cv2
    image = cv2.imread(str(path))
    assert image is not None
    return image.shape


def test_snapshot_strip_outlines_bubbles(tmp_path):
    grid = PixelGrid(0, 0.2, 0, 0.35, 2e-3)
    frames = list(lattice_frames(Lattice(), grid, 2, 2))[-4:]
    snapshots = [(f, detect_bubbles(f, DetectionSettings(), keep_labels=True)) for f in frames]
    path = plots.snapshot_strip(snapshots, tmp_path / "strip.png", "lattice")
    height, width, _ = _png_size(path)
    assert width > height * 0.8  # four panels side by side
    import cv2
    image = cv2.imread(str(path))
    red = (image[:, :, 2] > 200) & (image[:, :, 1] < 80) & (image[:, :, 0] < 80)
    assert red.sum() > 100  # outlines drawn
    with pytest.raises(VibrobedError):
        plots.snapshot_strip([], tmp_path / "empty.png")


def test_snapshot_strip_draws_the_window_and_places_its_bubbles(tmp_path):
    import cv2

    from vibrobed.frames import BedWindowSettings, bed_window

    grid = PixelGrid(0, 0.2, 0, 0.35, 2e-3)
    frames = list(lattice_frames(Lattice(), grid, 2, 2))[-2:]
    window = bed_window(grid, np.array([0.25]), BedWindowSettings(distributor_margin=0.02, surface_margin=0.05))
    snapshots = [(f, detect_bubbles(f.cropped(window), DetectionSettings(), keep_labels=True)) for f in frames]
    path = plots.snapshot_strip(snapshots, tmp_path / "strip.png", "window", window)
    image = cv2.imread(str(path)).astype(int)
    blue = (image[:, :, 0] > 150) & (image[:, :, 2] < 100) & (image[:, :, 0] - image[:, :, 1] > 40)
    red = (image[:, :, 2] > 200) & (image[:, :, 1] < 80) & (image[:, :, 0] < 80)
    assert blue.sum() > 100 and red.sum() > 100
    # The outlines lie inside the window rectangle (labels on the window's grid, not the frame's).
    rows_blue, rows_red = np.flatnonzero(blue.any(axis=1)), np.flatnonzero(red.any(axis=1))
    assert rows_blue.min() <= rows_red.min() and rows_red.max() <= rows_blue.max()
    whole = [(frames[0], detect_bubbles(frames[0], DetectionSettings(), keep_labels=True))]
    without = plots.snapshot_strip(whole, tmp_path / "plain.png", "", None)
    assert without.stat().st_size > 0


def test_frictional_csv_reader(tmp_path):
    path = tmp_path / "c.csv"
    path.write_text("# model: GuoBoyce\n# gammaDot: 1\n# alphaMax: 0.63\nalpha,Pc,Pf,PfPrime,nuf,muf\n"
                    "0.55,1,2,3,4,5\n0.60,10,20,30,40,50\n")
    metadata, columns = plots.read_frictional_csv(path)
    assert metadata == {"model": "GuoBoyce", "gammaDot": "1", "alphaMax": "0.63"}
    assert np.allclose(columns["Pf"], [2, 20])
    path.write_text("alpha,Pc,Pf,PfPrime,nuf,muf\n0.5,1,x,3,4,5\n")
    with pytest.raises(VibrobedError, match="non-numeric"):
        plots.read_frictional_csv(path)
    with pytest.raises(VibrobedError, match="cannot read"):
        plots.read_frictional_csv(tmp_path / "missing.csv")


def test_series_sweep_and_histogram_files(tmp_path):
    rows = [{"t": 0.1 * k, "r_2T": 0.9, "r_1T": 0.2} for k in range(10)]
    assert _png_size(plots.correlation_series(rows, tmp_path / "r.png", 0.3))[0] > 100
    series = {"r(2T)": ([0.8, 0.4, 0.5], [0.05, None, 0.1]), "r(1T)": ([-0.1, 0.3, 0.2], [0.05, 0.05, None])}
    assert _png_size(plots.sweep([5, 3, 7], series, tmp_path / "s.png", "f [Hz]"))[0] > 100
    edges = np.arange(0, 0.05, 0.001)
    assert _png_size(plots.bubble_size_histogram(edges, np.ones(edges.size - 1, int), tmp_path / "h.png"))[0] > 100
    with pytest.raises(VibrobedError, match="no correlation pairs"):
        plots.correlation_series([], tmp_path / "x.png")


def test_series_of_a_lag_scan_keeps_its_legend_beside_the_axes(tmp_path):
    lags = [0.25 * k for k in range(1, 19)]
    rows = [{"t": 0.1 * k, **{f"r_{lag:g}T": 0.5 for lag in lags}, **{f"rf_{lag:g}T": 0.4 for lag in lags}}
            for k in range(10)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # matplotlib warns when the layout cannot fit the legend
        height, width, _ = _png_size(plots.correlation_series(rows, tmp_path / "r.png", 0.3))
    assert width > 1.5 * height * 6.0 / 3.2


def test_lag_scan_draws_runs_with_undefined_lags(tmp_path):
    runs = {"vibrated": {"lags": [0.5, 1, 2, 4], "r_mean": [-0.2, 0.0, 0.8, 0.77], "r_sd": [0.05, None, 0.06, 0.1],
                         "rf_mean": [-0.25, -0.1, 0.7, 0.7]},
            "free": {"lags": [0.5, 1, 2, 4], "r_mean": [-0.2, None, 0.3, 0.05], "r_sd": [0.05, None, 0.1, 0.1],
                     "rf_mean": [-0.2, None, 0.25, 0.0]}}
    height, width, _ = _png_size(plots.lag_scan(runs, tmp_path / "lags.png"))
    assert height > 300 and width > 500


def test_pattern_map_marks_the_lattice_peaks_and_says_when_there_are_none(tmp_path):
    from vibrobed.pattern import PatternAutocorrelation

    grid = PixelGrid(0, 0.2, 0, 0.14, 2e-3)
    pattern = PatternAutocorrelation(spin_up=0.6)  # the rows fill the window first
    for frame in lattice_frames(Lattice(rise_speed=0.2, bed_height=1.0), grid, 8, 5):
        pattern.push(frame)
    spacing = pattern.spacing().as_dict()
    assert spacing["lambda_v"] is not None
    import cv2
    marked = cv2.imread(str(plots.pattern_map(pattern.mean(), grid.pixel_size, spacing, tmp_path / "lattice.png")))
    bare = cv2.imread(str(plots.pattern_map(pattern.mean(), grid.pixel_size, {}, tmp_path / "none.png")))
    assert marked.shape == bare.shape
    # the markers are black rings over the red peaks: more dark pixels than the unmarked map
    dark = lambda image: int(((image < 60).all(axis=2)).sum())
    assert dark(marked) > dark(bare) + 100


def test_pattern_map_leaves_out_the_offsets_beyond_the_searched_reach(tmp_path):
    """A few wall pixel pairs correlate strongly at the largest offsets; the figure must not draw
    them, or a chaotic bed's map shows 'peaks' the measure never counted."""
    import cv2
    from vibrobed.pattern import search_reach

    ny, nx = 50, 100
    quiet = np.zeros((ny, 2 * nx - 1))
    quiet[0, nx - 1] = 1.0
    noisy = quiet.copy()
    reach_x, reach_y = search_reach(noisy.shape)
    noisy[:, : nx - 1 - reach_x] = 1.0  # far left, outside the reach
    noisy[reach_y:, :] = 1.0  # far up, outside the reach
    def red(image):  # BGR: red clearly above green and blue (the dark red of +1 is (31, 0, 103))
        b, g, r = (image[:, :, k].astype(int) for k in range(3))
        return int(((r > g + 60) & (r > b + 60)).sum())

    drawn = [cv2.imread(str(plots.pattern_map(m, 2e-3, {}, tmp_path / f"{n}.png")))
             for n, m in (("quiet", quiet), ("noisy", noisy))]
    assert red(drawn[1]) == red(drawn[0])
    # and the check sees red where it is drawn: a strong peak inside the reach shows
    inside = quiet.copy()
    inside[reach_y // 2, nx - 1 + reach_x // 2] = 1.0
    inside[max(reach_y // 2 - 1, 0):reach_y // 2 + 2, nx - 1 + reach_x // 2 - 1:nx + reach_x // 2 + 1] = 1.0
    assert red(cv2.imread(str(plots.pattern_map(inside, 2e-3, {}, tmp_path / "inside.png")))) > red(drawn[0]) + 20
