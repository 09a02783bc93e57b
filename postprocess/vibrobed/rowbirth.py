"""vibroBed: the packing at the base against the bubbles above it, where the next row is born.

In the paper's discrete simulations (Guo, Boyce et al., PNAS 2021, Fig. 5) the particles sink
around each rising bubble and pack densely at the distributor below it; the next row then forms
where the base stayed loose, halfway between the bubbles above, and the lattice repeats every
two periods.  A bed whose rows stand one above the other forms each row below the last one.
This measure asks the frames of a bed window what the base does, without detecting a single
bubble.

Per frame, the lateral profile of the base (the column means of the solids fraction over
BASE_BAND, a fraction of the window height from the bottom, less its lateral mean) is correlated
with the gas fraction of every pixel row above it (less that row's mean), pooled over the frames
after the spin-up:

    r(y) = sum_frames <b, g_y> / sum_frames |b| |g_y|

the mean of each frame's Pearson r weighted by |b| |g_y|: frames with strong profiles weigh more,
frames without bubbles at y (a flat row) drop out, and r(y) = 1 when the base is denser below
the bubbles at y in every frame that has any, however seldom bubbles pass there.

- r(y) > 0: the base is denser below the bubbles at height y than between them;
- r(y) < 0: looser below them (the base's own voids, under bubbles at y, give the same sign).

A triangular lattice whose base packs below the row above shows r > 0 at that row's height and
r < 0 a row higher (the row above it, offset by half a spacing); aligned rows over a loose base
show r < 0 at every row.  The pooled r is also given per phase of the vibration period (bins of
t mod T), so the phase before a row forms can be read apart from the one after.  Within the base
band gas and solids are the same field, r = -1 there; heights below ``searched_from`` (the base
band's top plus ``BASE_GAP`` of the window) are left out of the extremes.

License: GPL-3.0-or-later
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import VibrobedError
from .frames import Frame, lateral_profile, row_band, row_deviation

#: the base band, fractions of the window height from the bottom
BASE_BAND = (0.0, 0.15)
#: rows less than this fraction of the window above the base band are not searched for extremes
BASE_GAP = 0.05
#: a pooled correlation whose profiles have less rms than this (fraction units) is undefined
RMS_FLOOR = 1e-3


@dataclass(frozen=True)
class RowBirthSettings:
    period: float
    spin_up: float = 0.0
    phase_bins: int = 10  # at most; fewer when the frames per period have no such divisor
    base_band: tuple[float, float] = BASE_BAND

    def __post_init__(self) -> None:
        if not self.period > 0:
            raise VibrobedError(f"row birth: the period must be positive, not {self.period:g} s")
        if self.phase_bins < 1:
            raise VibrobedError(f"row birth: {self.phase_bins} phase bins: at least 1 is needed")


def base_profile(frame: Frame, band: tuple[float, float]) -> np.ndarray:
    """The lateral deviation of the band's column means of the frame's solids fraction
    (frames.lateral_profile less its mean); columns without data count as the mean (deviation 0)."""
    values = lateral_profile(frame, band).data[0]
    if not np.isfinite(values).any():
        return np.zeros_like(values)
    return np.where(np.isfinite(values), values - np.nanmean(values), 0.0)


def gas_rows(data: np.ndarray) -> np.ndarray:
    """The gas fraction of every pixel row less that row's mean (no data: 0): minus the solids
    fraction's row deviation."""
    return -row_deviation(data)[0]


class RowBirth:
    """Fed the bed window's frames one by one (solids fraction, any order in time).

    Each frame leaves its phase and two vectors over the window's rows (the products <b, g_y>
    and the weights |b| |g_y|); the phase bins are chosen when the summary is asked for, from the
    frames' own spacing in time, so that every bin holds the same frames of each period."""

    def __init__(self, settings: RowBirthSettings) -> None:
        self.settings = settings
        self.grid = None
        self.times: list[float] = []
        self.products: list[np.ndarray] = []
        self.norms: list[np.ndarray] = []
        self.base_rms: list[float] = []

    def push(self, frame: Frame) -> None:
        s = self.settings
        if frame.time < s.spin_up:
            return
        if self.grid is None:
            self.grid = frame.grid
        elif frame.grid.nx != self.grid.nx or frame.grid.ny != self.grid.ny:
            return  # a frame on another grid is not part of this window
        base = base_profile(frame, s.base_band)
        gas = gas_rows(frame.data)
        floor = RMS_FLOOR * np.sqrt(base.size)
        base_norm = float(np.sqrt(base @ base))
        gas_norm = np.sqrt(np.einsum("ij,ij->i", gas, gas))
        counted = (gas_norm > floor) & (base_norm > floor)  # flat profiles: no answer, no weight
        self.times.append(float(frame.time))
        self.products.append(np.where(counted, gas @ base, 0.0))
        self.norms.append(np.where(counted, gas_norm * base_norm, 0.0))
        self.base_rms.append(base_norm / np.sqrt(base.size))

    def phase_bins(self) -> int:
        """The settings' bin count, or fewer: a divisor of the frames per period."""
        times = np.sort(np.asarray(self.times))
        if times.size < 2:
            return 1
        steps = np.diff(times)
        steps = steps[steps > 1e-9 * self.settings.period]
        if steps.size == 0:
            return 1
        per_period = max(1, int(round(self.settings.period / float(np.median(steps)))))
        return max(d for d in range(1, min(per_period, self.settings.phase_bins) + 1) if per_period % d == 0)

    def summary(self) -> dict:
        s, grid = self.settings, self.grid
        if grid is None:
            return {"frames": 0}
        heights = grid.y_centres()
        r0, r1 = row_band(grid, s.base_band)
        searched_from = grid.y0 + r1 * grid.pixel_size + BASE_GAP * (grid.y1 - grid.y0)
        products, norms = np.array(self.products), np.array(self.norms)

        def pooled(rows: np.ndarray) -> np.ndarray:
            weight = norms[rows].sum(axis=0)
            with np.errstate(invalid="ignore", divide="ignore"):
                return np.where(weight > 0, products[rows].sum(axis=0) / weight, np.nan)

        as_list = lambda values: [None if not np.isfinite(v) else float(v) for v in values]
        curve = pooled(np.ones(len(self.times), dtype=bool))
        searched = (heights >= searched_from) & np.isfinite(curve)
        out: dict = {
            "frames": len(self.times),
            "base_band": [grid.y0 + r0 * grid.pixel_size, grid.y0 + r1 * grid.pixel_size],
            "searched_from": float(searched_from),
            "height": heights.tolist(),
            "r": as_list(curve),
            "max": None, "max_height": None, "min": None, "min_height": None,
        }
        if searched.any():
            index = np.flatnonzero(searched)
            hi, lo = index[np.argmax(curve[index])], index[np.argmin(curve[index])]
            out.update({"max": float(curve[hi]), "max_height": float(heights[hi]),
                        "min": float(curve[lo]), "min_height": float(heights[lo])})
        bins = self.phase_bins()
        # frames at k T / N must not fall into the bin below by rounding
        which = np.floor((np.asarray(self.times) / s.period % 1.0) * bins + 1e-6).astype(int) % bins
        rms = np.asarray(self.base_rms)
        out["by_phase"] = {
            "phase": [(k + 0.5) / bins for k in range(bins)],
            "frames": [int(np.sum(which == k)) for k in range(bins)],
            "rms_base": [float(rms[which == k].mean()) if np.any(which == k) else None for k in range(bins)],
            "r": [as_list(pooled(which == k)) for k in range(bins)],
        }
        return out


def describe(summary: dict) -> str:
    """One line for the terminal."""
    if not summary.get("frames") or summary.get("max") is None:
        return (f"base packing against the bubbles above: undefined ({summary.get('frames', 0)} frames, "
                "no lateral structure)")
    mm = lambda v: f"{1000 * v:.0f} mm"
    return (f"base packing (y {mm(summary['base_band'][0])}-{mm(summary['base_band'][1])}) against the gas above, "
            f"{summary['frames']} frames: r up to {summary['max']:+.2f} at y {mm(summary['max_height'])} "
            f"(denser below those bubbles), down to {summary['min']:+.2f} at y {mm(summary['min_height'])} "
            f"(looser below them)")
