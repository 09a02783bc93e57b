"""vibroBed tests: bubble detection, tracking and lattice spacings on synthetic beds.

License: GPL-3.0-or-later
"""

import numpy as np
import pytest

from synthetic import Lattice, bed_frame, lattice_frames
from vibrobed.bubbles import (
    BubbleStatistics,
    DetectionSettings,
    TrackingSettings,
    detect_bubbles,
    row_spacings,
    table1_row,
)
from vibrobed.errors import VibrobedError
from vibrobed.frames import Frame, PixelGrid

GRID = PixelGrid(0.0, 0.2, 0.0, 0.35, 1e-3)


@pytest.mark.parametrize("diameter", [0.006, 0.011, 0.0173, 0.025, 0.04])
def test_circle_diameter_within_one_pixel(diameter):
    centres = np.array([[0.05, 0.08], [0.13, 0.15], [0.071, 0.2033]])
    found = detect_bubbles(bed_frame(GRID, centres, diameter, 0.0), DetectionSettings())
    assert len(found) == 3
    assert np.all(np.abs(found.diameter - diameter) <= GRID.pixel_size)
    order = np.argsort(found.y)
    assert np.allclose(found.x[order], centres[:, 0], atol=0.5 * GRID.pixel_size)
    assert np.allclose(found.y[order], centres[:, 1], atol=0.5 * GRID.pixel_size)


def test_distributor_free_surface_and_tiny_regions_are_dropped():
    centres = np.array([
        [0.05, 0.005],   # touches the distributor (bottom edge)
        [0.10, 0.245],   # erupting through the free surface at 0.25 m
        [0.15, 0.10],    # tiny: 2 mm across
        [0.10, 0.12],    # a proper bubble
    ])
    frame = bed_frame(GRID, centres, np.array([0.02, 0.02, 0.002, 0.02]), 0.0)
    found = detect_bubbles(frame, DetectionSettings(min_diameter_pixels=3))
    assert len(found) == 1
    assert found.x[0] == pytest.approx(0.10, abs=1e-3) and found.y[0] == pytest.approx(0.12, abs=1e-3)
    assert found.free_surface_height == pytest.approx(0.25, abs=1e-3)
    kept_all = detect_bubbles(frame, DetectionSettings(min_diameter_pixels=1, drop_touching_distributor=False))
    assert len(kept_all) == 3  # tiny one and the distributor region come back; the eruption stays dropped


def test_a_gas_gap_one_row_up_and_a_flat_gas_layer_are_not_bubbles():
    centres = np.array([
        [0.15, 0.014],   # lowest pixel 4 rows up: a bubble leaving the distributor, kept
        [0.06, 0.15],    # a proper bubble
        [0.099, 0.20],   # two discs side by side: a coalescing pair 1.8 times as wide as high, kept
        [0.111, 0.20],
    ])
    frame = bed_frame(GRID, centres, np.array([0.02, 0.02, 0.015, 0.015]), 0.0)
    data = frame.data.copy()
    data[1:3, 10:190] = 0.0     # the gap under a lifted bed, starting one row above the window bottom
    data[60:66, 50:120] = 0.0   # a horizontal gas layer 70 x 6 pixels
    frame = Frame(data, 0.0, GRID)
    found = detect_bubbles(frame, DetectionSettings())
    assert len(found) == 3 and found.layers == 1
    assert sorted(np.round(found.y, 3)) == pytest.approx([0.014, 0.15, 0.20], abs=1e-3)
    one_row = detect_bubbles(frame, DetectionSettings(distributor_band_pixels=1))
    assert len(one_row) == 3 and one_row.layers == 2  # the gap is no longer the distributor's: a layer
    as_bubbles = detect_bubbles(frame, DetectionSettings(distributor_band_pixels=1, layer_aspect=None))
    assert len(as_bubbles) == 5 and as_bubbles.layers == 0
    statistics = BubbleStatistics(DetectionSettings(), TrackingSettings(), GRID.pixel_size)
    statistics.push(frame)
    summary = statistics.summary()
    assert summary["bubbles_per_frame"]["mean"] == 3 and summary["gas_layers_per_frame"]["mean"] == 1
    with pytest.raises(VibrobedError, match="distributor band"):
        DetectionSettings(distributor_band_pixels=0)
    with pytest.raises(VibrobedError, match="aspect"):
        DetectionSettings(layer_aspect=1.0)


def test_threshold_sensitivity_on_a_bubble_with_a_dense_rim():
    # Gas fraction 1 inside r < 8 mm, 0.75 in a rim up to 10 mm: threshold decides the size.
    x, y = GRID.pixel_centres()
    radius = np.hypot(x - 0.1, y - 0.1)
    data = np.where(y < 0.25, 0.6, 0.0)
    data = np.where(radius < 0.010, 0.25, data)
    data = np.where(radius < 0.008, 0.0, data).astype(np.float32)
    frame = Frame(data, 0.0, GRID)
    d70 = detect_bubbles(frame, DetectionSettings(gas_threshold=0.7)).diameter[0]
    d80 = detect_bubbles(frame, DetectionSettings(gas_threshold=0.8)).diameter[0]
    assert d70 == pytest.approx(0.020, abs=1e-3) and d80 == pytest.approx(0.016, abs=1e-3)


def test_rise_velocity_within_two_percent():
    lattice = Lattice(rise_speed=0.27, diameter=0.018)
    stats = BubbleStatistics(DetectionSettings(), TrackingSettings(), GRID.pixel_size)
    for frame in lattice_frames(lattice, GRID, frames_per_period=20, periods=5):
        stats.push(frame)
    summary = stats.summary()
    assert summary["tracks"] >= 10
    assert summary["u_b"]["mean"] == pytest.approx(0.27, rel=0.02)
    assert summary["u_b"]["sd"] < 0.02 * 0.27


@pytest.mark.parametrize("c1", [0.5, 0.71])
def test_rise_coefficient_recovers_the_rise_law(c1):
    # Bubbles rising at C1 sqrt(g D): the per-track u_b / sqrt(g D_b) reads C1 back,
    # which tells planar (about 0.5) from three-dimensional (0.71) rise.
    diameter = 0.018
    lattice = Lattice(rise_speed=c1 * np.sqrt(9.81 * diameter), diameter=diameter)
    stats = BubbleStatistics(DetectionSettings(), TrackingSettings(), GRID.pixel_size)
    for frame in lattice_frames(lattice, GRID, frames_per_period=20, periods=5):
        stats.push(frame)
    summary = stats.summary()
    coefficient = summary["rise_coefficient"]
    assert coefficient["count"] == summary["tracks"] >= 10
    assert coefficient["mean"] == pytest.approx(c1, rel=0.02)
    assert table1_row(summary)["rise_coefficient"] == coefficient["mean"]


def test_lattice_spacings_recovered():
    lattice = Lattice(lambda_h=0.045, rise_speed=0.31, diameter=0.02)
    stats = BubbleStatistics(DetectionSettings(), TrackingSettings(), GRID.pixel_size, spin_up=1.0)
    for frame in lattice_frames(lattice, GRID, frames_per_period=10, periods=10):
        stats.push(frame)
    summary = stats.summary()
    assert summary["lambda_H"]["mean"] == pytest.approx(0.045, abs=GRID.pixel_size)
    assert summary["lambda_V"]["mean"] == pytest.approx(lattice.lambda_v, abs=GRID.pixel_size)
    assert summary["D_b"]["mean"] == pytest.approx(0.02, abs=GRID.pixel_size)
    row = table1_row(summary)
    assert row["h_1c"] == pytest.approx(lattice.lambda_v - 0.02, abs=2 * GRID.pixel_size)
    assert row["u_b_star"] == pytest.approx(0.71 * np.sqrt(9.81 * summary["D_b"]["mean"]))
    # Histogram counts every detected bubble once.
    assert sum(summary["histogram"]["counts"]) == summary["D_b"]["count"]


def test_rows_of_one_frame():
    centres = np.array([[0.03, 0.05], [0.08, 0.051], [0.13, 0.049], [0.055, 0.11], [0.105, 0.111]])
    found = detect_bubbles(bed_frame(GRID, centres, 0.015, 0.0), DetectionSettings())
    spacings = row_spacings(found)
    assert sorted(spacings.bubbles_per_row.tolist()) == [2, 3]
    assert np.allclose(spacings.horizontal, 0.05, atol=1e-3)
    assert spacings.vertical == pytest.approx([0.0607], abs=1e-3)


def test_tracker_refuses_downward_moves_and_size_jumps():
    stats = BubbleStatistics(DetectionSettings(), TrackingSettings(min_track_points=3), GRID.pixel_size)
    # A bubble that moves down every frame never forms a track of 3 points.
    for k in range(6):
        stats.push(bed_frame(GRID, np.array([[0.1, 0.2 - 0.004 * k]]), 0.02, 0.01 * k))
    assert stats.summary()["tracks"] == 0
    stats = BubbleStatistics(DetectionSettings(), TrackingSettings(min_track_points=3), GRID.pixel_size)
    # Rising but doubling in size each frame: refused too.
    for k in range(6):
        stats.push(bed_frame(GRID, np.array([[0.1, 0.05 + 0.003 * k]]), 0.006 * 1.6**k, 0.01 * k))
    assert stats.summary()["tracks"] == 0


def test_bubbles_cut_by_the_bed_window_top_are_dropped_and_the_surface_comes_from_outside():
    from vibrobed.frames import BedWindowSettings, bed_surface_height, bed_window

    centres = np.array([[0.05, 0.11], [0.15, 0.06], [0.10, 0.118]])  # cut by the window top, inside, erupting
    full = bed_frame(GRID, centres, 0.02, 0.0, bed_height=0.12)
    surface = bed_surface_height(full)
    window = bed_window(GRID, np.array([surface]), BedWindowSettings())
    assert 0.117 - 1e-9 <= window.grid.y1 <= 0.118 + 1e-9  # 2 pixels below the 0.12 m surface, whole pixels
    framed = full.cropped(window)
    found = detect_bubbles(framed, DetectionSettings())
    assert len(found) == 1 and found.x[0] == pytest.approx(0.15, abs=1e-3)
    # The window has no freeboard: the regions touching its top are cut bubbles, not a surface.
    statistics = BubbleStatistics(DetectionSettings(), TrackingSettings(), GRID.pixel_size)
    statistics.push(framed, surface_height=surface)
    summary = statistics.summary()
    assert summary["free_surface_height"]["mean"] == pytest.approx(0.12, abs=1e-3)
    assert summary["D_b"]["count"] == 1
