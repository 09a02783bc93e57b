"""vibroBed: Pearson correlation between frames a whole number of periods apart (SPEC §5).

    r = sum (G'_i - mean G')(G_i - mean G) / sqrt(sum (G'_i - mean G')^2 sum (G_i - mean G)^2)

for a frame G at time t and G' at t + lag, means over the frame's pixels.  The
paper's measure is lag 2/f (r = 1 for exact repetition every two periods, ~0
for none); lag 1/f is reported beside it because a triangular lattice gives
r(2/f) >> r(1/f), while a bed that barely moves gives both close to one.

Streaming: each frame is normalised once (zero mean, unit norm over its valid
pixels) so that r is a dot product; only the frames within the largest lag
are kept (a ring buffer).

License: GPL-3.0-or-later
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from .errors import FrameTimeError, VibrobedError
from .frames import Frame, PixelGrid, check_same_grid

#: A lag target counts as "on a frame" within this fraction of the frame interval.
DEFAULT_RELATIVE_TIME_TOLERANCE = 0.05


def pearson_r(first: np.ndarray, second: np.ndarray) -> float:
    """Pearson r of two equally shaped arrays over the pixels valid (finite) in both."""
    if first.shape != second.shape:
        raise VibrobedError(f"frames of different shapes {first.shape} and {second.shape}")
    valid = np.isfinite(first) & np.isfinite(second)
    a = first[valid].astype(np.float64)
    b = second[valid].astype(np.float64)
    if a.size < 2:
        return float("nan")
    a -= a.mean()
    b -= b.mean()
    denominator = np.sqrt(np.dot(a, a) * np.dot(b, b))
    return float(np.dot(a, b) / denominator) if denominator > 0 else float("nan")


@dataclass
class LagSeries:
    """r(t) for one lag; ``times`` are those of the earlier frame of each pair."""

    lag: float
    label: str
    times: list[float] = field(default_factory=list)
    values: list[float] = field(default_factory=list)
    interpolated: int = 0

    def summary(self, spin_up: float) -> dict[str, float | int | None]:
        t = np.asarray(self.times)
        r = np.asarray(self.values)
        after = r[(t >= spin_up) & np.isfinite(r)] if r.size else r
        return {
            "lag": self.lag,
            "mean": float(after.mean()) if after.size else None,
            "sd": float(after.std(ddof=1)) if after.size > 1 else None,
            "count": int(after.size),
            "min": float(after.min()) if after.size else None,
            "max": float(after.max()) if after.size else None,
            "pairs_total": int(r.size),
            "pairs_undefined": int(np.count_nonzero(~np.isfinite(r))) if r.size else 0,
            "pairs_interpolated": self.interpolated,
        }


@dataclass
class _Buffered:
    time: float
    unit: np.ndarray | None  # zero-mean unit-norm valid pixels (None: constant frame)
    raw: np.ndarray | None  # kept only for interpolation


def _normalise(values: np.ndarray, ones: np.ndarray) -> np.ndarray | None:
    """Zero mean, unit norm, float32 (a float64 scalar would promote the whole array).

    The mean is a BLAS dot product with ones, several times faster than a
    reduction; its float32 rounding (~1e-5 relative) changes r by far less.
    """
    mean = float(np.dot(values, ones)) / values.size
    centred = values - np.float32(mean)
    norm = float(np.sqrt(np.dot(centred, centred)))
    # A uniform frame leaves only float32 rounding (~1e-7 |mean|) after centring:
    # its correlation is undefined, not whatever the rounding noise gives.
    if norm <= 1e-5 * abs(mean) * np.sqrt(values.size) or norm == 0.0:
        return None
    centred *= np.float32(1.0 / norm)
    return centred


class PeriodicCorrelator:
    """Feed frames in time order with :meth:`push`; read the r series from :attr:`series`.

    ``lags_in_periods`` are multiples of ``period``.  A lag that does not land
    on a written frame (within ``time_tolerance`` seconds; default 5 % of the
    frame interval) raises FrameTimeError, or, with ``interpolate``, pairs the
    frame with a linear interpolation of its two neighbours in time.
    """

    def __init__(
        self,
        period: float,
        lags_in_periods: tuple[float, ...] = (2.0, 1.0),
        interpolate: bool = False,
        time_tolerance: float | None = None,
    ) -> None:
        if not (period > 0 and np.isfinite(period)):
            raise VibrobedError(f"the vibration period must be positive, got {period}")
        self.period = period
        self.interpolate = interpolate
        self.time_tolerance = time_tolerance
        self.series = [
            LagSeries(n * period, f"{n:g}T") for n in sorted(lags_in_periods, reverse=True)
        ]
        self._max_lag = max(s.lag for s in self.series)
        self._buffer: deque[_Buffered] = deque()
        self._grid: PixelGrid | None = None
        self._mask: np.ndarray | None = None
        self._mask_is_full = True
        self._ones: np.ndarray | None = None
        self._first_time: float | None = None
        self._min_interval = np.inf
        self.frames_seen = 0

    # -- internal helpers -------------------------------------------------------------
    def _tolerance(self) -> float:
        if self.time_tolerance is not None:
            return self.time_tolerance
        if np.isfinite(self._min_interval):
            return DEFAULT_RELATIVE_TIME_TOLERANCE * self._min_interval
        return 1e-9 * self.period

    def _valid_values(self, data: np.ndarray) -> np.ndarray:
        flat = data.reshape(-1)
        return flat if self._mask_is_full else flat[self._mask]

    @staticmethod
    def _r(earlier: _Buffered, later: _Buffered) -> float:
        if earlier.unit is None or later.unit is None:
            return float("nan")  # a uniform frame has no defined correlation
        return float(np.dot(earlier.unit, later.unit))

    def _interpolated(self, before: _Buffered, after: _Buffered, target: float) -> _Buffered:
        weight = (target - before.time) / (after.time - before.time)
        raw = (1.0 - weight) * before.raw + weight * after.raw
        return self._entry(target, raw, keep_raw=True)

    def _entry(self, time: float, data: np.ndarray, keep_raw: bool) -> _Buffered:
        values = self._valid_values(data).astype(np.float32, copy=False)
        # The pixels with data are fixed by the first frame (a static mesh and
        # window); a change means the frames do not describe the same window.
        if not np.isfinite(values).all() or (
            not self._mask_is_full and not np.array_equal(np.isfinite(data.reshape(-1)), self._mask)
        ):
            raise VibrobedError(
                f"inconsistent frames: the set of pixels with data changed at t={time:g} s "
                "(did the mesh or the window change?)"
            )
        if self._ones is None or self._ones.size != values.size:
            self._ones = np.ones(values.size, dtype=np.float32)
        return _Buffered(time, _normalise(values, self._ones), data if keep_raw else None)

    def _partner(self, target: float, tolerance: float, now: float, lag: float) -> tuple[_Buffered | None, bool]:
        if self._first_time is None or target < self._first_time - tolerance:
            return None, False  # not enough history yet: normal at the start of a run
        nearest = min(self._buffer, key=lambda e: abs(e.time - target))
        if abs(nearest.time - target) <= tolerance:
            return nearest, False
        before = [e for e in self._buffer if e.time < target]
        after = [e for e in self._buffer if e.time > target]
        if self.interpolate and before and after:
            return self._interpolated(before[-1], after[0], target), True
        raise FrameTimeError(
            f"lag {lag:g} s from the frame at t={now:g} s needs a frame at t={target:g} s; "
            f"the nearest frame is at t={nearest.time:g} s (tolerance {tolerance:.3g} s). "
            "Write frames at T/N so that t + 2T lands on a frame, or pass --interpolate"
        )

    # -- public API ---------------------------------------------------------------------
    def push(self, frame: Frame) -> None:
        if self._grid is None:
            self._grid = frame.grid
            self._mask = np.isfinite(frame.data.reshape(-1))
            self._mask_is_full = bool(self._mask.all())
            if not self._mask.any():
                raise VibrobedError(f"empty window: the frame at t={frame.time:g} s holds no data")
        else:
            check_same_grid(self._grid, frame)
        if self._buffer:
            interval = frame.time - self._buffer[-1].time
            if interval <= 0:
                raise FrameTimeError(
                    f"frames out of order or duplicated: t={frame.time:g} s after "
                    f"t={self._buffer[-1].time:g} s"
                )
            self._min_interval = min(self._min_interval, interval)
        entry = self._entry(frame.time, frame.data, keep_raw=self.interpolate)
        tolerance = self._tolerance()
        for lag_series in self.series:
            partner, interpolated = self._partner(frame.time - lag_series.lag, tolerance, frame.time, lag_series.lag)
            if partner is not None:
                lag_series.times.append(partner.time)
                lag_series.values.append(self._r(partner, entry))
                lag_series.interpolated += int(interpolated)
        if self._first_time is None:
            self._first_time = frame.time
        self._buffer.append(entry)
        # Drop frames no future lag can reach (keep one before, for interpolation).
        oldest_needed = frame.time - self._max_lag - tolerance
        while len(self._buffer) > 1 and self._buffer[1].time <= oldest_needed:
            self._buffer.popleft()
        self.frames_seen += 1

    @property
    def buffered_frames(self) -> int:
        return len(self._buffer)

    def summary(self, spin_up: float = 0.0) -> dict:
        return {
            "period": self.period,
            "frequency": 1.0 / self.period,
            "spin_up": spin_up,
            "frames": self.frames_seen,
            "frame_interval": None if not np.isfinite(self._min_interval) else self._min_interval,
            "r": {s.label: s.summary(spin_up) for s in self.series},
        }

    def rows(self) -> list[dict[str, float]]:
        """Time series as rows {t, r_2T, r_1T, ...} keyed by the earlier frame's time."""
        table: dict[float, dict[str, float]] = {}
        for s in self.series:
            for t, r in zip(s.times, s.values):
                table.setdefault(round(t, 12), {"t": t})[f"r_{s.label}"] = r
        labels = [f"r_{s.label}" for s in self.series]
        return [
            {"t": row["t"], **{label: row.get(label, float("nan")) for label in labels}}
            for _, row in sorted(table.items())
        ]
