"""vibroBed tests: the packing at the base against the bubbles above it (vibrobed.rowbirth), on
synthetic beds whose answer is known: rows of bubbles over a base packed densely below them or
between them, random bubbles over a uniform base, a bed without bubbles.

License: GPL-3.0-or-later
"""

import numpy as np
import pytest

from synthetic import Lattice, bed_frame
from vibrobed.errors import VibrobedError
from vibrobed.frames import Frame, PixelGrid
from vibrobed.rowbirth import RowBirth, RowBirthSettings, base_profile, gas_rows

GRID = PixelGrid(0.0, 0.2, 0.0, 0.12, 1e-3)  # a bed window: no freeboard
LATTICE = Lattice()  # 0.2 s, rows 60 mm apart, 50 mm spacing, 20 mm bubbles, born at 30 mm
TIMES = np.arange(0.0, 3.0, 0.02)
SPIN_UP = 0.4


def _aligned(t: float) -> np.ndarray:
    """The lattice's rows, all at the lateral positions of its first row."""
    centres = LATTICE.centres(t, GRID.x1 - GRID.x0).copy()
    centres[:, 0] = LATTICE.x_first + np.round((centres[:, 0] - LATTICE.x_first) / LATTICE.lambda_h) * LATTICE.lambda_h
    return centres


def _summary(frames) -> dict:
    birth = RowBirth(RowBirthSettings(LATTICE.period, SPIN_UP))
    for frame in frames:
        birth.push(frame)
    return birth.summary()


def _base(dense_below: bool) -> np.ndarray:
    """A base 15 mm deep, 0.63 dense under the rows' columns and 0.57 between (or the reverse)."""
    x, y = GRID.pixel_centres()
    offset = (x - LATTICE.x_first + LATTICE.lambda_h / 2) % LATTICE.lambda_h - LATTICE.lambda_h / 2
    under = np.abs(offset) < LATTICE.diameter / 2
    dense, loose = (0.63, 0.57) if dense_below else (0.57, 0.63)
    return np.where(y < 0.015, np.where(under, dense, loose), 0.6)


def _height_r(summary: dict, y: float) -> float:
    return summary["r"][int(np.argmin(np.abs(np.asarray(summary["height"]) - y)))]


@pytest.mark.parametrize("dense_below", [True, False])
def test_the_base_packing_takes_the_sign_of_the_packing_below_the_bubbles(dense_below):
    frames = (bed_frame(GRID, _aligned(t), LATTICE.diameter, t, bed_height=1.0, background=_base(dense_below))
              for t in TIMES)
    summary = _summary(frames)
    print(f"base dense {'below' if dense_below else 'between'}: r {summary['min']:+.2f} .. {summary['max']:+.2f}")
    assert summary["frames"] == int(np.sum(TIMES >= SPIN_UP))
    assert sum(summary["by_phase"]["frames"]) == summary["frames"]
    if dense_below:
        assert summary["max"] > 0.8 and summary["min"] > -0.3
    else:
        assert summary["min"] < -0.8 and summary["max"] < 0.3
    # Within the base band gas and solids are one field: r = -1 there, and it is not searched.
    assert _height_r(summary, 0.005) == pytest.approx(-1.0, abs=0.05)
    assert summary["searched_from"] > summary["base_band"][1]


def test_a_triangular_lattice_over_a_base_dense_below_one_row_changes_sign_a_row_higher():
    """Rows alternate by half a spacing; the base is dense below the newest row's columns at
    every time, i.e. below every other row: r > 0 at the heights of those rows, < 0 at the others."""
    def frames():
        for t in TIMES:
            centres = LATTICE.centres(t, GRID.x1 - GRID.x0)
            newest = int(np.floor(t / LATTICE.period + 1e-9))
            shift = LATTICE.lambda_h / 2 if newest % 2 else 0.0
            x, y = GRID.pixel_centres()
            offset = (x - LATTICE.x_first - shift + LATTICE.lambda_h / 2) % LATTICE.lambda_h - LATTICE.lambda_h / 2
            base = np.where(y < 0.015, np.where(np.abs(offset) < LATTICE.diameter / 2, 0.63, 0.57), 0.6)
            yield bed_frame(GRID, centres, LATTICE.diameter, t, bed_height=1.0, background=base)
    summary = _summary(frames())
    # a period after its birth the newest row (rows 60 mm apart, born at 30 mm) is at 90 mm
    by_phase = summary["by_phase"]
    first = by_phase["r"][0]
    at = lambda y: first[int(np.argmin(np.abs(np.asarray(summary["height"]) - y)))]
    print(f"lattice, phase bin 0: r at 30 mm {at(0.03):+.2f}, at 90 mm {at(0.09):+.2f}")
    assert at(0.03) > 0.5 and at(0.09) < -0.5


def test_random_bubbles_over_a_uniform_base_show_no_packing_below_them():
    rng = np.random.default_rng(3)
    x, y = GRID.pixel_centres()
    frames = []
    for t in np.arange(0.0, 12.0, 0.02):
        base = np.where(y < 0.015, 0.6 + rng.normal(0.0, 0.01, y.shape), 0.6)
        centres = np.column_stack([rng.uniform(0.01, 0.19, 6), rng.uniform(0.035, 0.11, 6)])
        frames.append(bed_frame(GRID, centres, 0.02, t, bed_height=1.0, background=base))
    summary = _summary(frames)
    print(f"random: r {summary['min']:+.3f} .. {summary['max']:+.3f}")
    assert abs(summary["min"]) < 0.15 and abs(summary["max"]) < 0.15


def test_a_bed_without_bubbles_has_no_answer():
    summary = _summary(bed_frame(GRID, np.empty((0, 2)), 0.02, t, bed_height=1.0) for t in TIMES)
    assert summary["max"] is None and summary["min"] is None
    assert all(r is None for r in summary["r"])


def test_profiles_and_settings():
    grid = PixelGrid(0.0, 0.004, 0.0, 0.01, 1e-3)
    data = np.full((10, 4), 0.6)
    data[0, 2] = 0.64  # the base denser in column 2
    data[8:, 1] = np.nan  # no data there
    base = base_profile(Frame(data, 0.0, grid), (0.0, 0.1))
    assert base.sum() == pytest.approx(0.0, abs=1e-12) and np.argmax(base) == 2
    gas = gas_rows(data)
    assert gas[9, 1] == 0.0 and np.allclose(gas[5], 0.0)
    with pytest.raises(VibrobedError, match="period"):
        RowBirthSettings(0.0)
    with pytest.raises(VibrobedError, match="phase bins"):
        RowBirthSettings(0.2, phase_bins=0)


@pytest.mark.parametrize("per_period, bins", [(20, 10), (8, 8), (16, 8), (7, 7), (30, 10)])
def test_phase_bins_hold_the_same_frames_of_every_period(per_period, bins):
    times = np.arange(0, 6 * per_period) * LATTICE.period / per_period
    summary = _summary(bed_frame(GRID, _aligned(t), LATTICE.diameter, t, bed_height=1.0, background=_base(True))
                       for t in times)
    counts = summary["by_phase"]["frames"]
    assert len(counts) == bins and len(set(counts)) == 1
