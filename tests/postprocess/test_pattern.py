"""vibroBed tests: the lattice's spacings from the mean autocorrelation map (vibrobed.pattern).

The confounder the map exists for: the rows of a real lattice are not level.  Here every bubble
is drawn up to 0.7 of a diameter above or below its row's height, independently in every frame;
the map reads the spacings as if the rows were level, and so does the height grouping of
bubbles.row_spacings with its one-diameter step (a half-diameter step would split the rows).

License: GPL-3.0-or-later
"""

import numpy as np
import pytest

from synthetic import Lattice, bed_frame
from vibrobed.bubbles import DetectionSettings, detect_bubbles, row_spacings
from vibrobed.frames import Frame, PixelGrid
from vibrobed.pattern import PatternAutocorrelation, autocorrelation, first_peak

GRID = PixelGrid(0.0, 0.2, 0.0, 0.14, 1e-3)  # a bed window: no freeboard
LATTICE = Lattice(rise_speed=0.2, lambda_h=0.05, diameter=0.017, y_start=0.015)  # lambda_V 40 mm
TIMES = np.arange(0.0, 3.0, 0.025)
SPIN_UP = 0.4


def _frames(scatter: float, aligned: bool = False, random_bubbles: int = 0, seed: int = 5):
    rng = np.random.default_rng(seed)
    for t in TIMES:
        if random_bubbles:
            centres = np.column_stack([rng.uniform(0.01, 0.19, random_bubbles), rng.uniform(0.01, 0.13, random_bubbles)])
        else:
            centres = LATTICE.centres(t, GRID.x1 - GRID.x0).copy()
            if aligned:  # every row at the lateral positions of the first
                centres[:, 0] = LATTICE.x_first + np.round((centres[:, 0] - LATTICE.x_first) / LATTICE.lambda_h) \
                    * LATTICE.lambda_h
            centres[:, 1] += rng.uniform(-scatter, scatter, len(centres))
        yield bed_frame(GRID, centres, LATTICE.diameter, t, bed_height=1.0)


def _spacing(frames):
    pattern = PatternAutocorrelation(SPIN_UP)
    for frame in frames:
        pattern.push(frame)
    return pattern.spacing()


@pytest.mark.parametrize("scatter", [0.0, 0.012])
def test_triangular_lattice_spacings_whatever_the_height_scatter_of_its_rows(scatter):
    spacing = _spacing(_frames(scatter))
    assert spacing.frames == int(np.sum(TIMES >= SPIN_UP))
    assert spacing.lambda_h == pytest.approx(LATTICE.lambda_h, abs=GRID.pixel_size)
    assert spacing.lambda_v == pytest.approx(LATTICE.lambda_v, rel=0.05)
    assert spacing.row_shift == pytest.approx(0.5, abs=0.05)
    assert spacing.row_peak > 0.25


def test_the_row_grouping_reads_ragged_rows_as_the_map_does_and_a_half_diameter_step_would_not():
    # The same frames through the bubble detection.  The default step (one diameter) keeps each
    # ragged row whole; half a diameter cuts the rows and under-reads lambda_V by over a quarter.
    default, half = [], []
    for frame in _frames(0.012):
        if frame.time >= SPIN_UP:
            found = detect_bubbles(frame, DetectionSettings())
            default.append(row_spacings(found).vertical)
            half.append(row_spacings(found, 0.5 * float(np.median(found.diameter))).vertical)
    assert np.mean(np.concatenate(default)) == pytest.approx(LATTICE.lambda_v, rel=0.1)
    assert np.mean(np.concatenate(half)) < 0.75 * LATTICE.lambda_v


def test_aligned_rows_have_no_lateral_shift():
    spacing = _spacing(_frames(0.008, aligned=True))
    assert spacing.lambda_v == pytest.approx(LATTICE.lambda_v, rel=0.05)
    assert spacing.row_shift < 0.05


def test_chaotic_bubbles_have_no_lattice():
    spacing = _spacing(_frames(0.0, random_bubbles=10))
    assert spacing.frames > 100
    assert spacing.lambda_h is None and spacing.lambda_v is None and spacing.row_shift is None


def test_a_bed_without_deviation_has_no_map():
    x, y = GRID.pixel_centres()
    layered = Frame((0.6 - 0.1 * np.sin(40 * y)).astype(np.float32), 1.0, GRID)  # horizontal layers only
    assert autocorrelation(layered.data) is None
    pattern = PatternAutocorrelation()
    pattern.push(layered)
    assert pattern.frames == 0 and pattern.spacing().lambda_v is None


def test_first_peak_needs_a_trough_and_a_peak_above_the_floor():
    assert first_peak(np.array([1.0, 0.5, 0.0, 0.3, 0.1, 0.5, 0.2])) == 3  # 0.3 reaches half of 0.5
    assert first_peak(np.array([1.0, 0.5, 0.0, 0.2, 0.1, 0.5, 0.2])) == 5  # 0.2 does not
    assert first_peak(np.array([1.0, 0.5, 0.0, 0.05, 0.0, 0.08, 0.0])) is None  # below the floor
    assert first_peak(np.array([1.0, 0.8, 0.6, 0.4])) is None  # no trough


@pytest.mark.parametrize("shape", [(40, 1), (2, 40), (3, 3)])
def test_a_window_a_few_pixels_across_has_no_neighbour(shape):
    rng = np.random.default_rng(1)
    pattern = PatternAutocorrelation()
    for k in range(5):
        pattern.push(Frame(rng.random(shape).astype(np.float32), 0.1 * k,
                           PixelGrid(0.0, shape[1] * 1e-3, 0.0, shape[0] * 1e-3, 1e-3)))
    spacing = pattern.spacing()
    assert spacing.lambda_h is None and spacing.lambda_v is None
