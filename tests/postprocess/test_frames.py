"""vibroBed tests: pixel grid and Frame checks.

License: GPL-3.0-or-later
"""

import numpy as np
import pytest

from vibrobed.errors import VibrobedError
from vibrobed.frames import Frame, PixelGrid, check_same_grid


def test_grid_geometry():
    grid = PixelGrid(0.01, 0.21, -0.05, 0.30, 5e-4)
    assert grid.shape == (700, 400)
    assert grid.x_centres()[0] == pytest.approx(0.01025) and grid.y_centres()[-1] == pytest.approx(0.29975)
    assert grid.to_y(0) == pytest.approx(-0.04975)


@pytest.mark.parametrize("window, pixel, message", [
    ((0, 0.2, 0, 0.35), 0.003, "inconsistent pixel spacing"),
    ((0, 0, 0, 0.35), 0.001, "empty window"),
    ((0, 0.2, 0.35, 0.0), 0.001, "empty window"),
    ((0, 0.2, 0, 0.35), 0.0, "pixel size must be positive"),
])
def test_bad_grids_are_refused(window, pixel, message):
    with pytest.raises(VibrobedError, match=message):
        PixelGrid(*window, pixel)


def test_frame_shape_and_grid_consistency():
    grid = PixelGrid(0, 0.01, 0, 0.02, 0.001)
    with pytest.raises(VibrobedError, match="does not match"):
        Frame(np.zeros((10, 20)), 0.0, grid)
    frame = Frame(np.full((20, 10), 0.6), 0.0, grid)
    assert np.allclose(frame.gas_fraction(), 0.4)
    with pytest.raises(VibrobedError, match="inconsistent pixel spacing"):
        check_same_grid(PixelGrid(0, 0.01, 0, 0.02, 0.0005), frame)


# --------------------------------------------------------------------------- #
# Bed surface and bed window
# --------------------------------------------------------------------------- #

from vibrobed.frames import GREY_LEVEL, BedWindowSettings, bed_surface_height, bed_window  # noqa: E402

BED_GRID = PixelGrid(0.0, 0.2, 0.0, 0.3, 1e-3)


def _bed(height: float, alpha: float = 0.6) -> np.ndarray:
    _, y = BED_GRID.pixel_centres()
    return np.where(y < height, alpha, 0.0)


@pytest.mark.parametrize("height", [0.12, 0.1234, 0.0875])
def test_surface_of_a_flat_bed_to_a_fraction_of_a_pixel(height):
    data = _bed(height)
    # A partly filled row holds the filled fraction of the bed value (a cell-averaged field).
    row = int(height / BED_GRID.pixel_size)
    data[row] = 0.6 * (height / BED_GRID.pixel_size - row)
    assert bed_surface_height(Frame(data, 0.0, BED_GRID)) == pytest.approx(height, abs=0.5e-3)


def test_a_row_of_big_bubbles_inside_the_bed_is_not_the_surface():
    data = _bed(0.15)
    data[60:90, :150] = 0.0  # 75 % of the width open at 60-90 mm: the lateral mean drops to 0.15
    # ... plus a dense wall layer and a dilute splash just above the surface.
    data[:, :4] = 0.63
    data[150:160] = 0.05
    assert bed_surface_height(Frame(data, 0.0, BED_GRID)) == pytest.approx(0.15, abs=1e-3)


def test_surface_of_a_full_frame_and_of_camera_grey_levels():
    assert bed_surface_height(Frame(np.full(BED_GRID.shape, 0.6), 0.0, BED_GRID)) == pytest.approx(BED_GRID.y1)
    assert bed_surface_height(Frame(np.zeros(BED_GRID.shape), 0.0, BED_GRID)) == pytest.approx(BED_GRID.y0)
    bed = _bed(0.16) > 0
    bright_gas = np.where(bed, 60.0, 230.0)
    bright_gas[50:80, 80:120] = 220.0  # a bright bubble in the dark bed
    assert bed_surface_height(Frame(bright_gas, 0.0, BED_GRID, GREY_LEVEL)) == pytest.approx(0.16, abs=1e-3)
    dark_gas = np.where(bed, 200.0, 20.0)
    assert bed_surface_height(Frame(dark_gas, 0.0, BED_GRID, GREY_LEVEL), gas_is_bright=False) == pytest.approx(
        0.16, abs=1e-3)


def test_bed_window_bounds_margins_and_refusal():
    surfaces = np.array([0.121, 0.1105, 0.13])
    window = bed_window(BED_GRID, surfaces, BedWindowSettings())
    assert window.rows == (2, 108) and window.columns == (0, 200)  # 2 pixels above, below 0.1105 - 2 mm
    assert (window.grid.y0, window.grid.y1) == pytest.approx((0.002, 0.108))
    assert window.surfaces == {"min": 0.1105, "mean": pytest.approx(surfaces.mean()), "max": 0.13, "count": 3}
    frame = Frame(np.arange(BED_GRID.nx * BED_GRID.ny, dtype=float).reshape(BED_GRID.shape), 0.0, BED_GRID)
    cropped = frame.cropped(window)
    assert cropped.grid is window.grid and cropped.data[0, 0] == frame.data[2, 0]
    wide = bed_window(BED_GRID, surfaces, BedWindowSettings(0.0105, 0.005, 0.0101))
    assert wide.rows == (11, 105) and wide.columns == (11, 189)
    with pytest.raises(VibrobedError, match="bed too shallow for a window"):
        bed_window(BED_GRID, np.array([0.0065]), BedWindowSettings())
    with pytest.raises(VibrobedError, match="missing frames"):
        bed_window(BED_GRID, np.array([]), BedWindowSettings())
    with pytest.raises(VibrobedError, match="must not be negative"):
        bed_window(BED_GRID, surfaces, BedWindowSettings(wall_margin=-0.01))


from vibrobed.frames import lateral_profile, row_band  # noqa: E402


def test_lateral_profile_averages_the_upper_half_of_each_column():
    grid = PixelGrid(0.0, 0.004, 0.0, 0.010, 1e-3)  # 4 columns x 10 rows
    data = np.tile(np.arange(10, dtype=float)[:, None], (1, 4))  # row index in every column
    data[7, 1] = np.nan  # a missing pixel is left out of its column's mean
    data[:, 3] = 20.0
    profile = lateral_profile(Frame(data, 1.5, grid))
    assert row_band(grid) == (5, 10)
    assert profile.data.shape == (1, 4) and profile.time == 1.5
    assert profile.data[0] == pytest.approx([7.0, (5 + 6 + 8 + 9) / 4, 7.0, 20.0])
    assert profile.grid.y0 == pytest.approx(0.005) and profile.grid.x1 == pytest.approx(0.004)
    assert row_band(grid, (0.0, 0.25)) == (0, 3)
    with pytest.raises(VibrobedError, match="row band"):
        row_band(grid, (0.6, 0.4))


def test_row_deviation_leaves_pixels_without_data_out_and_warns_of_nothing():
    import warnings

    from vibrobed.frames import row_deviation

    data = np.array([[1.0, 2.0, 3.0], [np.nan, 4.0, 6.0], [np.nan, np.nan, np.nan]], dtype=np.float32)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        deviation, valid = row_deviation(data)
    assert deviation.tolist() == [[-1.0, 0.0, 1.0], [0.0, -1.0, 1.0], [0.0, 0.0, 0.0]]
    assert valid.tolist() == [[True, True, True], [False, True, True], [False, False, False]]
