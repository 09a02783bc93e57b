"""vibroBed: Pearson correlation between frames a whole number of periods apart.

    r = sum (G'_i - mean G')(G_i - mean G) / sqrt(sum (G'_i - mean G')^2 sum (G_i - mean G)^2)

for a frame G at time t and G' at t + lag, means over the window's pixels.  The
measure of Guo et al. is lag 2/f (r = 1 for exact repetition every two periods,
~0 for none); lag 1/f is reported beside it because a triangular lattice gives
r(2/f) >> r(1/f), while a bed that barely moves gives both close to one.

Fluctuation r: the same r of g = G - <G>_t, the frame minus the time-mean field
of the run (per pixel, over the analysed frames).  A static structure (a density
gradient, a dense wall layer, the bed/freeboard contrast of a surface that does
not move) is part of <G>_t and cancels, so it cannot inflate this r.

Lateral r: the same r of the row deviation, the frame minus its own mean over each
pixel row.  What repeats in horizontal bands (a voidage band, gas layers, a bed
that pulses as a whole) is in the row means and cancels; what is left is where
across the bed the bubbles sit, which is what a lattice is.  The floor is the
frame's, as for the fluctuation r.

Undefined pairs: a frame whose pixel standard deviation over the window is below
``variance_floor`` x |its mean| (default 1 %) carries no structure to
correlate; every pair with it is NaN ("undefined", counted), not the r of
rounding noise.  The fluctuation r uses the same floor on the fluctuation's
standard deviation (relative to the frame's mean, not the fluctuation's).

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
from .frames import Frame, PixelGrid, check_same_grid, row_deviation

#: A lag target counts as "on a frame" within this fraction of the frame interval.
DEFAULT_RELATIVE_TIME_TOLERANCE = 0.05

#: A frame whose pixel standard deviation is below this fraction of |its mean| has undefined r.
DEFAULT_VARIANCE_FLOOR = 0.01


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
        late = t >= spin_up if r.size else np.zeros(0, dtype=bool)
        after = r[late & np.isfinite(r)] if r.size else r
        return {
            "lag": self.lag,
            "mean": float(after.mean()) if after.size else None,
            "sd": float(after.std(ddof=1)) if after.size > 1 else None,
            "count": int(after.size),
            "min": float(after.min()) if after.size else None,
            "max": float(after.max()) if after.size else None,
            "pairs_total": int(r.size),
            "pairs_undefined": int(np.count_nonzero(~np.isfinite(r))) if r.size else 0,
            "undefined_after_spin_up": int(np.count_nonzero(late & ~np.isfinite(r))) if r.size else 0,
            "pairs_interpolated": self.interpolated,
        }


@dataclass
class _Buffered:
    time: float
    unit: np.ndarray | None  # zero-mean unit-norm valid pixels (None: below the variance floor)
    fluctuation: np.ndarray | None  # the same of G - <G>_t (None: floor, or no time mean given)
    raw: np.ndarray | None  # kept only for interpolation
    lateral: np.ndarray | None = None  # the same of the row deviation (None: floor, or not asked)


def _mean(values: np.ndarray, ones: np.ndarray) -> float:
    """The mean as a BLAS dot product with ones, several times faster than a reduction;
    its float32 rounding (~1e-5 relative) changes r by far less."""
    return float(np.dot(values, ones)) / values.size


def _normalise(values: np.ndarray, mean: float, scale: float, floor: float) -> np.ndarray | None:
    """Zero mean (``mean`` is that of ``values``), unit norm, float32 (a float64 scalar would
    promote the whole array); None when the standard deviation is at most ``floor`` x ``scale``."""
    centred = values - np.float32(mean)
    norm = float(np.sqrt(np.dot(centred, centred)))
    # Also a uniform frame leaves float32 rounding (~1e-7 |mean|) after centring:
    # the 1e-5 bound keeps its r undefined even with the floor set to zero.
    if norm == 0.0 or norm <= max(floor, 1e-5) * scale * np.sqrt(values.size):
        return None
    centred *= np.float32(1.0 / norm)
    return centred


class PeriodicCorrelator:
    """Feed frames in time order with :meth:`push`; read the r series from :attr:`series`.

    ``lags_in_periods`` are multiples of ``period``.  A lag that does not land
    on a written frame (within ``time_tolerance`` seconds; default 5 % of the
    frame interval) raises FrameTimeError, or, with ``interpolate``, pairs the
    frame with a linear interpolation of its two neighbours in time.

    ``time_mean``: the time-mean field <G>_t on the frames' grid; with it the
    fluctuation r is computed too (:attr:`fluctuation_series`).
    ``variance_floor``: see the module text.
    ``lateral``: compute the lateral r too (:attr:`lateral_series`).
    """

    def __init__(
        self,
        period: float,
        lags_in_periods: tuple[float, ...] = (2.0, 1.0),
        interpolate: bool = False,
        time_tolerance: float | None = None,
        time_mean: np.ndarray | None = None,
        variance_floor: float = DEFAULT_VARIANCE_FLOOR,
        lateral: bool = False,
    ) -> None:
        if not (period > 0 and np.isfinite(period)):
            raise VibrobedError(f"the vibration period must be positive, got {period}")
        if not variance_floor >= 0:
            raise VibrobedError(f"the variance floor must not be negative, got {variance_floor}")
        self.period = period
        self.interpolate = interpolate
        self.time_tolerance = time_tolerance
        self.variance_floor = variance_floor
        self._time_mean = None if time_mean is None else np.asarray(time_mean)
        self._time_mean_values: np.ndarray | None = None
        self.series = [
            LagSeries(n * period, f"{n:g}T") for n in sorted(lags_in_periods, reverse=True)
        ]
        self.fluctuation_series = (
            [LagSeries(s.lag, s.label) for s in self.series] if self._time_mean is not None else []
        )
        self.lateral_series = [LagSeries(s.lag, s.label) for s in self.series] if lateral else []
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
    def _r(first: np.ndarray | None, second: np.ndarray | None) -> float:
        if first is None or second is None:
            return float("nan")  # a (nearly) uniform frame has no defined correlation
        return float(np.dot(first, second))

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
        mean = _mean(values, self._ones)
        scale = abs(mean)
        fluctuation = None
        if self._time_mean is not None:
            if self._time_mean_values is None:
                if self._time_mean.shape != data.shape:
                    raise VibrobedError(f"the time-mean field {self._time_mean.shape} does not match the frames "
                                        f"{data.shape}")
                self._time_mean_values = self._valid_values(self._time_mean).astype(np.float32)
            departure = values - self._time_mean_values
            fluctuation = _normalise(departure, _mean(departure, self._ones), scale, self.variance_floor)
        lateral = None
        if self.lateral_series:
            deviation = self._valid_values(row_deviation(data)[0].astype(np.float32))
            lateral = _normalise(deviation, _mean(deviation, self._ones), scale, self.variance_floor)
        return _Buffered(time, _normalise(values, mean, scale, self.variance_floor), fluctuation,
                         data if keep_raw else None, lateral)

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
        for index, lag_series in enumerate(self.series):
            partner, interpolated = self._partner(frame.time - lag_series.lag, tolerance, frame.time, lag_series.lag)
            if partner is not None:
                lag_series.times.append(partner.time)
                lag_series.values.append(self._r(partner.unit, entry.unit))
                lag_series.interpolated += int(interpolated)
                for derived, kind in ((self.fluctuation_series, "fluctuation"), (self.lateral_series, "lateral")):
                    if derived:
                        derived[index].times.append(partner.time)
                        derived[index].values.append(self._r(getattr(partner, kind), getattr(entry, kind)))
                        derived[index].interpolated += int(interpolated)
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
            "variance_floor": self.variance_floor,
            "r": {s.label: s.summary(spin_up) for s in self.series},
            **({"r_fluctuation": {s.label: s.summary(spin_up) for s in self.fluctuation_series}}
               if self.fluctuation_series else {}),
            **({"r_lateral": {s.label: s.summary(spin_up) for s in self.lateral_series}}
               if self.lateral_series else {}),
        }

    def rows(self) -> list[dict[str, float]]:
        """Time series as rows {t, r_2T, r_1T, ..., rf_2T, rf_1T, ..., rl_2T, ...} keyed by the
        earlier frame's time (rf_: the fluctuation r, when a time mean was given; rl_: the lateral r,
        when asked)."""
        table: dict[float, dict[str, float]] = {}
        columns = ([(f"r_{s.label}", s) for s in self.series] + [(f"rf_{s.label}", s) for s in self.fluctuation_series]
                   + [(f"rl_{s.label}", s) for s in self.lateral_series])
        for label, s in columns:
            for t, r in zip(s.times, s.values):
                table.setdefault(round(t, 12), {"t": t})[label] = r
        labels = [label for label, _ in columns]
        return [
            {"t": row["t"], **{label: row.get(label, float("nan")) for label in labels}}
            for _, row in sorted(table.items())
        ]
