"""vibroBed tests: synthetic beds with known bubbles (a triangular lattice, random bubbles).

A bed of solids fraction ``bed_alpha`` up to ``bed_height`` with an empty
freeboard above; bubbles are discs of zero solids fraction.  In the lattice,
one row of bubbles forms per period T at ``y_start`` and rises at ``rise_speed``;
every other row is shifted by lambda_H / 2, so the picture repeats every 2T.

``HeavingBed``: a bed that fills only part of the domain, whose surface heaves
sinusoidally at the vibration frequency and which starts collapsed (a start-up
transient over the first periods); ``heaving_frames`` draws any bubbles in it.

License: GPL-3.0-or-later
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vibrobed.frames import Frame, PixelGrid


@dataclass(frozen=True)
class Lattice:
    period: float = 0.2
    rise_speed: float = 0.3  # [m/s]
    lambda_h: float = 0.05  # [m]
    diameter: float = 0.02  # [m]
    y_start: float = 0.03  # [m] centre height of a new row
    bed_height: float = 0.25  # [m]
    bed_alpha: float = 0.6
    x_first: float = 0.025  # [m] first bubble of an unshifted row

    @property
    def lambda_v(self) -> float:
        return self.rise_speed * self.period

    def centres(self, time: float, width: float) -> np.ndarray:
        """(x, y) of all bubbles present at ``time`` (rows below the free surface)."""
        newest = int(np.floor(time / self.period + 1e-9))
        centres = []
        for row in range(newest, -1, -1):
            y = self.y_start + self.rise_speed * (time - row * self.period)
            if y + self.diameter / 2 >= self.bed_height:
                break
            x0 = self.x_first + (self.lambda_h / 2 if row % 2 else 0.0)
            xs = np.arange(x0, width - self.diameter / 2, self.lambda_h)
            centres += [(x, y) for x in xs]
        return np.array(centres).reshape(-1, 2)


def bed_frame(grid: PixelGrid, centres: np.ndarray, diameter: float | np.ndarray, time: float,
              bed_height: float = 0.25, bed_alpha: float = 0.6, background: np.ndarray | None = None) -> Frame:
    """Bubbles (discs of zero solids fraction) in a bed of ``bed_alpha`` (or ``background``,
    an array on the grid) below ``bed_height``, empty above."""
    x, y = grid.pixel_centres()
    bed = bed_alpha if background is None else background
    data = np.where(y < bed_height, bed, 0.0).astype(np.float32)
    radii = np.broadcast_to(np.asarray(diameter, dtype=float) / 2, (len(centres),))
    for (cx, cy), r in zip(centres, radii):
        # Only the bounding box of the disc is touched: cheap for many bubbles.
        c0, c1 = np.searchsorted(grid.x_centres(), [cx - r, cx + r])
        r0, r1 = np.searchsorted(grid.y_centres(), [cy - r, cy + r])
        sub = (x[r0:r1, c0:c1] - cx) ** 2 + (y[r0:r1, c0:c1] - cy) ** 2 < r * r
        data[r0:r1, c0:c1][sub] = 0.0
    return Frame(data, time, grid)


def lattice_frames(lattice: Lattice, grid: PixelGrid, frames_per_period: int, periods: float):
    """Frames at t = k T / N (so t + 2T lands on a frame)."""
    dt = lattice.period / frames_per_period
    for k in range(int(round(periods * frames_per_period)) + 1):
        t = k * dt
        yield bed_frame(grid, lattice.centres(t, grid.x1 - grid.x0) + [grid.x0, 0.0], lattice.diameter, t,
                        lattice.bed_height, lattice.bed_alpha)


def random_bubble_frames(grid: PixelGrid, count: int, bubbles: int, dt: float, seed: int = 1,
                         diameter: float = 0.02, bed_height: float = 0.25):
    rng = np.random.default_rng(seed)
    for k in range(count):
        xs = rng.uniform(grid.x0 + diameter, grid.x1 - diameter, bubbles)
        ys = rng.uniform(grid.y0 + diameter, bed_height - diameter, bubbles)
        yield bed_frame(grid, np.column_stack([xs, ys]), diameter, k * dt, bed_height)


@dataclass(frozen=True)
class HeavingBed:
    """Surface height h(t) = height + amplitude sin(2 pi t / period) - collapse (1 - t / (transient T)), the
    last term only during the first ``transient_periods`` (the bed expands from a collapsed start)."""

    period: float = 0.2
    height: float = 0.12  # [m] mean surface height after the transient
    amplitude: float = 0.01  # [m] heave of the surface
    collapse: float = 0.03  # [m] how much lower the surface starts
    transient_periods: float = 2.0

    def surface(self, time: float) -> float:
        transient = self.collapse * max(0.0, 1.0 - time / (self.transient_periods * self.period))
        return self.height + self.amplitude * np.sin(2 * np.pi * time / self.period) - transient

    @property
    def lowest_after_transient(self) -> float:
        return self.height - self.amplitude


def heaving_frames(grid: PixelGrid, bed: HeavingBed, times, centres_at=None, diameter: float = 0.02,
                   noise: float = 0.0, background: np.ndarray | None = None, seed: int = 7):
    """Frames of ``bed`` at ``times``; ``centres_at(t, k)`` gives the bubble centres of frame k
    (none: a bubble-free bed).  ``noise``: sd of independent per-pixel noise in the bed."""
    rng = np.random.default_rng(seed)
    for k, t in enumerate(times):
        centres = np.empty((0, 2)) if centres_at is None else centres_at(t, k)
        frame = bed_frame(grid, centres, diameter, t, bed.surface(t), background=background)
        if noise:
            inside = frame.data > 0
            frame.data[inside] += rng.normal(0.0, noise, int(inside.sum())).astype(np.float32)
        yield frame


def random_centres(grid: PixelGrid, bed: HeavingBed, bubbles: int, diameter: float = 0.02, seed: int = 1):
    """``centres_at`` of independent random bubbles in every frame (chaotic bubbling); the
    same frame index always gets the same bubbles (a source is read twice)."""
    def centres_at(time: float, index: int) -> np.ndarray:
        rng = np.random.default_rng([seed, index])
        top = bed.surface(time) - diameter
        xs = rng.uniform(grid.x0 + diameter / 2, grid.x1 - diameter / 2, bubbles)
        ys = rng.uniform(diameter, top, bubbles)
        return np.column_stack([xs, ys])
    return centres_at


def lattice_centres(grid: PixelGrid, lattice: Lattice):
    """``centres_at`` of the triangular lattice (rows above the surface vanish in the freeboard)."""
    def centres_at(time: float, _index: int) -> np.ndarray:
        return lattice.centres(time, grid.x1 - grid.x0) + [grid.x0, 0.0]
    return centres_at


@dataclass(frozen=True)
class SloshingBed:
    """A bed whose surface sloshes at f/2 in the container mode n:
    h(x, t) = height + amplitude cos(n pi x / W) cos(pi t / period) (n = 1 rocks side to side,
    n = 2 alternates a central heap and a central trough), and a flat gas pocket above the
    distributor under the lowest point of the surface, which moves every period.  No bubble
    lattice, yet frames two periods apart are alike and frames one period apart are not."""

    mode: int = 1
    period: float = 0.2
    height: float = 0.06  # [m] mean surface
    amplitude: float = 0.02  # [m] of the surface mode
    pocket_height: float = 0.014  # [m] centre of the gas pocket above the distributor
    pocket_size: tuple[float, float] = (0.06, 0.008)  # [m] its width and height

    def frame(self, grid: PixelGrid, time: float, bed_alpha: float = 0.6) -> Frame:
        x, y = grid.pixel_centres()
        width = grid.x1 - grid.x0
        shape = np.cos(self.mode * np.pi * (x - grid.x0) / width) * np.cos(np.pi * time / self.period)
        data = np.where(y < self.height + self.amplitude * shape, bed_alpha, 0.0).astype(np.float32)
        low = x[0, int(np.argmin(shape[0]))]
        a, b = self.pocket_size[0] / 2, self.pocket_size[1] / 2
        data[((x - low) / a) ** 2 + ((y - self.pocket_height) / b) ** 2 < 1.0] = 0.0
        return Frame(data, time, grid)
