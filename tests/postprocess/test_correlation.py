"""vibroBed tests: the correlation coefficient (and its fluctuation form) on synthetic frames.

License: GPL-3.0-or-later
"""

import numpy as np
import pytest

from synthetic import Lattice, bed_frame, lattice_frames, random_bubble_frames
from vibrobed.correlation import PeriodicCorrelator, pearson_r
from vibrobed.errors import FrameTimeError, VibrobedError
from vibrobed.frames import Frame, PixelGrid

GRID = PixelGrid(0.0, 0.2, 0.0, 0.35, 1e-3)


def test_pearson_r_matches_numpy_and_ignores_nan_pixels():
    rng = np.random.default_rng(3)
    a = rng.normal(size=(40, 30))
    b = 0.5 * a + rng.normal(size=(40, 30))
    assert pearson_r(a, b) == pytest.approx(np.corrcoef(a.ravel(), b.ravel())[0, 1], rel=1e-12)
    a_nan = a.copy()
    a_nan[:5] = np.nan
    expected = np.corrcoef(a[5:].ravel(), b[5:].ravel())[0, 1]
    assert pearson_r(a_nan, b) == pytest.approx(expected, rel=1e-12)
    assert pearson_r(a, -a) == pytest.approx(-1.0)


def test_triangular_lattice_repeats_every_two_periods():
    lattice = Lattice()
    correlator = PeriodicCorrelator(lattice.period, (2.0, 1.0))
    for frame in lattice_frames(lattice, GRID, frames_per_period=10, periods=12):
        correlator.push(frame)
    spin_up = 1.0  # rows fill the bed from the distributor up in about 0.75 s
    summary = correlator.summary(spin_up)["r"]
    assert summary["2T"]["count"] > 30
    assert summary["2T"]["mean"] == pytest.approx(1.0, abs=1e-4)
    assert summary["2T"]["min"] > 0.999
    # One period later every row sits lambda_H/2 aside: bubbles fall on particles.
    assert summary["1T"]["mean"] < summary["2T"]["mean"] - 0.15
    # Only the frames within the largest lag are kept (ring buffer).
    assert correlator.buffered_frames <= 2 * 10 + 2


def test_random_bubbles_give_r_near_zero_inside_the_bed():
    grid = PixelGrid(0.0, 0.2, 0.02, 0.22, 1e-3)  # window inside the bed: no free surface
    correlator = PeriodicCorrelator(0.2, (2.0,))
    for frame in random_bubble_frames(grid, count=60, bubbles=25, dt=0.02, bed_height=0.5):
        correlator.push(frame)
    r = correlator.summary(0.0)["r"]["2T"]
    assert r["count"] == 60 - 20
    assert abs(r["mean"]) < 0.05
    assert r["sd"] < 0.1


def _frame(t: float, value: float = 0.0) -> Frame:
    rng = np.random.default_rng(int(t * 1000))
    return Frame(rng.random(GRID.shape).astype(np.float32) + value, t, GRID)


def test_lag_between_frames_is_refused():
    correlator = PeriodicCorrelator(0.2, (2.0,))
    times = [0.0, 0.03, 0.06, 0.09, 0.12, 0.15, 0.18, 0.21, 0.24, 0.27, 0.30, 0.33, 0.36, 0.39, 0.42]
    with pytest.raises(FrameTimeError, match=r"needs a frame at t=0\.02"):
        for t in times:
            correlator.push(_frame(t))


def test_interpolation_when_asked_pairs_with_a_blend():
    # Linear-in-time frames: the blend of the neighbours equals the exact frame.
    base = np.random.default_rng(5).random(GRID.shape)
    ramp = np.random.default_rng(6).random(GRID.shape)

    def frame(t):
        return Frame((base + t * ramp).astype(np.float32), t, GRID)

    correlator = PeriodicCorrelator(0.2, (2.0,), interpolate=True)
    for t in np.arange(0.0, 0.9, 0.03):
        correlator.push(frame(float(t)))
    series = correlator.series[0]
    assert series.interpolated > 0
    for t_early, r in zip(series.times, series.values):
        assert r == pytest.approx(pearson_r(frame(t_early).data, frame(t_early + 0.4).data), abs=1e-5)


def test_frames_out_of_order_and_changed_grid_are_refused():
    correlator = PeriodicCorrelator(0.2)
    correlator.push(_frame(0.1))
    with pytest.raises(FrameTimeError, match="out of order"):
        correlator.push(_frame(0.05))
    other = PixelGrid(0.0, 0.2, 0.0, 0.35, 5e-4)
    with pytest.raises(VibrobedError, match="inconsistent pixel spacing"):
        correlator.push(Frame(np.zeros(other.shape, np.float32), 0.2, other))


def test_uniform_frame_gives_undefined_not_fake_r():
    correlator = PeriodicCorrelator(0.1, (1.0,))
    for t in (0.0, 0.05, 0.1, 0.15):
        correlator.push(Frame(np.full(GRID.shape, 0.6, np.float32), t, GRID))
    summary = correlator.summary()["r"]["1T"]
    assert summary["pairs_total"] == 2 and summary["pairs_undefined"] == 2 and summary["mean"] is None


def test_variance_floor_makes_near_uniform_frames_undefined():
    rng = np.random.default_rng(11)

    def run(noise: float, floor: float = 0.01) -> dict:
        correlator = PeriodicCorrelator(0.1, (1.0,), variance_floor=floor)
        for k in range(12):
            data = 0.6 + rng.normal(0.0, noise, GRID.shape)
            correlator.push(Frame(data.astype(np.float32), 0.05 * k, GRID))
        return correlator.summary()["r"]["1T"]

    quiet = run(0.003)  # 0.5 % of the mean: below the 1 % floor
    assert quiet["pairs_undefined"] == quiet["pairs_total"] == 10 and quiet["mean"] is None
    loud = run(0.03)  # 5 %: defined, and independent noise does not repeat
    assert loud["pairs_undefined"] == 0 and abs(loud["mean"]) < 0.02
    assert run(0.003, floor=0.0)["pairs_undefined"] == 0  # the floor is a setting
    with pytest.raises(VibrobedError, match="variance floor"):
        PeriodicCorrelator(0.1, variance_floor=-1)


def test_fluctuation_r_is_not_inflated_by_a_static_structure():
    # A fixed density gradient (0.45 at the bottom to 0.62 at the top, denser walls) with a few
    # independent random bubbles: r reads the gradient, the fluctuation r only the bubbles.
    grid = PixelGrid(0.0, 0.2, 0.0, 0.1, 1e-3)
    x, y = grid.pixel_centres()
    background = 0.45 + 1.7 * y + np.where((x < 0.01) | (x > 0.19), 0.05, 0.0)
    frames = [bed_frame(grid, centres, 0.006, 0.02 * k, bed_height=1.0, background=background)
              for k, centres in enumerate(np.random.default_rng(4).uniform((0, 0), (0.2, 0.1), (40, 3, 2)))]
    mean = np.mean([f.data for f in frames], axis=0)
    correlator = PeriodicCorrelator(0.2, (2.0, 1.0), time_mean=mean)
    for frame in frames:
        correlator.push(frame)
    summary = correlator.summary()
    assert summary["r"]["2T"]["mean"] > 0.4  # the static structure
    assert abs(summary["r_fluctuation"]["2T"]["mean"]) < 0.05 and abs(summary["r_fluctuation"]["1T"]["mean"]) < 0.05
    rows = correlator.rows()
    assert list(rows[0]) == ["t", "r_2T", "r_1T", "rf_2T", "rf_1T"] and len(rows) == 40 - 10
    # Exact repetition every 2T stays r = 1 for both.
    repeating = PeriodicCorrelator(0.2, (2.0,), time_mean=np.mean([f.data for f in frames[:20]], axis=0))
    for k in range(40):
        repeating.push(Frame(frames[k % 20].data, 0.02 * k, grid))
    assert repeating.summary()["r_fluctuation"]["2T"]["min"] > 0.999
    with pytest.raises(VibrobedError, match="time-mean field"):
        PeriodicCorrelator(0.2, time_mean=np.zeros((3, 3))).push(frames[0])


def test_lateral_r_ignores_bands_that_repeat_and_keeps_the_lattice():
    # A bed that pulses as a whole: a horizontal voidage band climbs the bed and returns every
    # 2T, with independent random bubbles in it; r(2T) reads the band, the lateral r only the
    # bubbles.  A corner outside the mesh (NaN) is left out of every row mean.
    grid = PixelGrid(0.0, 0.2, 0.0, 0.1, 1e-3)
    x, y = grid.pixel_centres()
    rng = np.random.default_rng(8)
    banded = PeriodicCorrelator(0.2, (2.0, 1.0), lateral=True)
    for k in range(60):
        t = 0.02 * k
        height = 0.02 + 0.06 * (0.5 - 0.5 * np.cos(np.pi * t / 0.2))  # period 0.4 s = 2T
        background = 0.6 - 0.25 * np.exp(-((y - height) / 0.008) ** 2)
        frame = bed_frame(grid, rng.uniform((0, 0), (0.2, 0.1), (3, 2)), 0.008, t, bed_height=1.0,
                          background=background)
        frame.data[:10, :10] = np.nan
        banded.push(frame)
    summary = banded.summary()
    assert summary["r"]["2T"]["mean"] > 0.5
    assert abs(summary["r_lateral"]["2T"]["mean"]) < 0.05 and abs(summary["r_lateral"]["1T"]["mean"]) < 0.05
    assert list(banded.rows()[0]) == ["t", "r_2T", "r_1T", "rl_2T", "rl_1T"]
    lattice = Lattice()
    rows = PeriodicCorrelator(lattice.period, (2.0, 1.0), lateral=True)
    for frame in lattice_frames(lattice, GRID, frames_per_period=10, periods=8):
        rows.push(frame)
    lateral = rows.summary(1.0)["r_lateral"]
    assert lateral["2T"]["mean"] == pytest.approx(1.0, abs=1e-4) and lateral["1T"]["mean"] < -0.2
