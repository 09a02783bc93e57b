"""vibroBed: the vertical spacing of the bubble rows from their passage, not from one frame.

lambda_V of ``bubbles.row_spacings`` is the height step between neighbouring rows seen in one
frame.  A frame shows two rows only where the bed above the height at which the voids become
clear is taller than the spacing.  In a 0.1 m bed whose rows are about 60 mm apart and clear only
in its upper half, most frames hold a single row; the frames that hold two are those where the
rows happen to be close, or where one ragged row was split, so the per-frame step reads low
however many frames are averaged.

The rows' passage gives the spacing of a train of rows without that bias.  Per frame and pixel
row of the window, the void share o(y, t) is the fraction of the row's pixels that are bubble
(gas fraction above the threshold; for camera frames, the binarised level).  Then, over the
frames after the spin-up, in the band of heights where voids are common (mean share at least
BAND_FRACTION of its highest value):

- the passage period tau: the first peak, after its first trough, of the autocorrelation in
  time of o(y, t) less its time mean, averaged over the band's heights.  Unless the
  autocorrelation reaches PERIOD_PEAK_FLOOR both there and at 2 tau, the voids do not pass at
  a regular interval (chaotic bubbling): no period and no spacing;
- the rows' phase speed c: at every height of the band, the time lag of the peak of the
  cross-correlation of o(y, t) with o at the band's middle, refined to a fraction of a frame by
  a parabola through the peak.  A train of rows correlates once every tau, so the lag is
  followed from the middle outwards, taking at each height the peak nearest to the lag of the
  height before; c is the inverse slope of the least-squares line of lag against height;
- lambda_V = c tau, the distance a row rises before the next one takes its place.

A lattice that forms one row every period T has tau = T, and its lambda_V is the rise of a
row in one period: u_b / f when the rows rise at the bubbles' own speed.

License: GPL-3.0-or-later
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bubbles import DetectionSettings, gas_mask
from .errors import VibrobedError
from .frames import Frame
from .pattern import first_peak

#: the band: heights whose mean void share is at least this fraction of the highest one
BAND_FRACTION = 0.25
#: the autocorrelation in time must reach this at its first peak tau and again at 2 tau for a
#: passage period to exist (bubbles born at random times and rising steadily reach about 0.4 at
#: one of the two, seldom at both: tests/postprocess/test_rowpassage.py)
PERIOD_PEAK_FLOOR = 0.5
#: heights whose cross-correlation peak with the band's middle is lower than this are left out of the speed fit
LAG_PEAK_FLOOR = 0.3
#: fewest heights (pixel rows) in the speed fit
MIN_HEIGHTS = 3
#: frame times may differ from a uniform spacing by this fraction of a step
STEP_TOLERANCE = 0.05


@dataclass(frozen=True)
class RowPassageSettings:
    detection: DetectionSettings = DetectionSettings()  # what makes a pixel bubble
    spin_up: float = 0.0
    period: float | None = None  # the vibration period, to give tau in periods

    def __post_init__(self) -> None:
        if self.period is not None and not self.period > 0:
            raise VibrobedError(f"row passage: the period must be positive, not {self.period:g} s")


def _parabolic_offset(left: float, centre: float, right: float) -> float:
    """Offset in (-0.5, 0.5) of the vertex of the parabola through three equally spaced values."""
    curvature = left - 2.0 * centre + right
    if curvature >= 0.0:
        return 0.0
    return float(np.clip(0.5 * (left - right) / curvature, -0.5, 0.5))


class RowPassage:
    """Fed the window's frames in time order; ``summary`` gives tau, c and lambda_V."""

    def __init__(self, settings: RowPassageSettings) -> None:
        self.settings = settings
        self.grid = None
        self.times: list[float] = []
        self.shares: list[np.ndarray] = []

    def push(self, frame: Frame) -> None:
        if frame.time < self.settings.spin_up:
            return
        if self.grid is None:
            self.grid = frame.grid
        elif frame.grid.nx != self.grid.nx or frame.grid.ny != self.grid.ny:
            return  # a frame on another grid is not part of this window
        mask = gas_mask(frame, self.settings.detection)
        self.times.append(float(frame.time))
        self.shares.append(mask.mean(axis=1))

    def _undefined(self, why: str, **found) -> dict:
        return {"frames": len(self.times), "gas_threshold": self.settings.detection.gas_threshold, "band": None,
                "period": None, "period_peak": None, "second_peak": None, "period_over_T": None, "phase_speed": None,
                "heights_fitted": 0, "lambda_v": None, "why": why, **found}

    def summary(self) -> dict:
        times = np.asarray(self.times)
        if times.size < 4:
            return self._undefined("fewer than 4 frames after the spin-up")
        steps = np.diff(times)
        step = float(np.median(steps))
        if not step > 0 or np.any(np.abs(steps - step) > STEP_TOLERANCE * step):
            return self._undefined("frames not evenly spaced in time")
        shares = np.array(self.shares)  # (frames, rows)
        mean = shares.mean(axis=0)
        if not mean.max() > 0:
            return self._undefined("no void pixel in any frame")
        band = np.flatnonzero(mean >= BAND_FRACTION * mean.max())
        heights = self.grid.y_centres()
        y_band = [float(heights[band[0]]), float(heights[band[-1]])]
        deviation = shares[:, band] - mean[band]
        spread = deviation.std(axis=0)
        live = spread > 0
        if live.sum() < MIN_HEIGHTS:
            return self._undefined("too few heights where voids come and go", band=y_band)
        signal = deviation[:, live] / spread[live]
        band, count = band[live], times.size
        max_lag = count // 2  # longer lags average too few products
        autocorrelation = np.array([np.mean(signal[:count - k] * signal[k:]) for k in range(max_lag + 1)])
        k = first_peak(autocorrelation[:max_lag // 2 + 2])  # 2 tau must be a lag of the record
        if k is None:
            return self._undefined("the voids pass at no regular interval", band=y_band)
        refined = k + (_parabolic_offset(*autocorrelation[k - 1:k + 2]) if k + 1 < autocorrelation.size else 0.0)
        twice = int(round(2 * refined))
        second_peak = float(autocorrelation[twice]) if twice < autocorrelation.size else None
        if autocorrelation[k] < PERIOD_PEAK_FLOOR or second_peak is None or second_peak < PERIOD_PEAK_FLOOR:
            return self._undefined("the voids pass at no regular interval", band=y_band,
                                   period_peak=float(autocorrelation[k]), second_peak=second_peak)
        period = refined * step
        # the lag of every height against the band's middle: a train of rows correlates once a
        # period, so the lag is followed outwards from the middle, height by height, choosing the
        # peak nearest to the neighbour's (a height more than half a spacing away would
        # otherwise pick the row before or after)
        reach = max(2, int(np.ceil(refined)))
        middle_column = signal.shape[1] // 2
        middle = signal[:, middle_column]
        shifts = np.arange(-reach, reach + 1)
        lag_of: dict[int, float] = {}
        for walk in (range(middle_column, signal.shape[1]), range(middle_column, -1, -1)):
            previous = 0.0
            for column in walk:
                values = np.array([np.mean(middle[max(0, -j):count - max(0, j)]
                                           * signal[max(0, j):count - max(0, -j), column]) for j in shifts])
                inner = np.arange(1, values.size - 1)
                peaks = inner[(values[inner] >= values[inner - 1]) & (values[inner] >= values[inner + 1])
                              & (values[inner] >= LAG_PEAK_FLOOR)]
                if peaks.size == 0:
                    break  # the rows are lost here; heights beyond are not followed
                candidates = [(shifts[p] + _parabolic_offset(*values[p - 1:p + 2])) * step for p in peaks]
                lag = min(candidates, key=lambda value: abs(value - previous))
                if abs(lag - previous) > 0.25 * period:
                    break  # a jump of a quarter period between neighbouring pixel rows: not the same row
                lag_of[column], previous = lag, lag
        fitted = [float(heights[band[column]]) for column in sorted(lag_of)]
        lags = [lag_of[column] for column in sorted(lag_of)]
        found = {"band": y_band, "period": float(period), "period_peak": float(autocorrelation[k]),
                 "second_peak": second_peak,
                 "period_over_T": float(period / self.settings.period) if self.settings.period else None}
        if len(fitted) < MIN_HEIGHTS or np.ptp(fitted) <= 0:
            return self._undefined("too few heights follow the band's middle", **found)
        slope = float(np.polyfit(fitted, lags, 1)[0])  # s per m: the inverse phase speed
        if not slope > 0:
            return self._undefined("the voids do not rise", heights_fitted=len(fitted), **found)
        speed = 1.0 / slope
        return {"frames": int(count), "gas_threshold": self.settings.detection.gas_threshold, **found,
                "phase_speed": speed, "heights_fitted": len(fitted), "lambda_v": speed * period, "why": None}


def describe(summary: dict) -> str:
    """One line for the terminal."""
    if not summary or not summary.get("frames"):
        return "row passage: no frames after the spin-up"
    if summary.get("lambda_v") is None:
        return f"row passage (gas fraction {summary['gas_threshold']:g}): no spacing ({summary.get('why')})"
    periods = (f" = {summary['period_over_T']:.2f} T" if summary.get("period_over_T") is not None else "")
    return (f"row passage (gas fraction {summary['gas_threshold']:g}, band {summary['band'][0] * 1e3:.0f}-"
            f"{summary['band'][1] * 1e3:.0f} mm): a row every {summary['period']:.3f} s{periods} "
            f"(peak {summary['period_peak']:.2f}), rising at {summary['phase_speed']:.3f} m/s, "
            f"lambda_V {summary['lambda_v'] * 1e3:.0f} mm")
