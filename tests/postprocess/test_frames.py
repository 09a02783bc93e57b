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
