"""vibroBed tests: synthetic beds with known bubbles (a triangular lattice, random bubbles).

A bed of solids fraction ``bed_alpha`` up to ``bed_height`` with an empty
freeboard above; bubbles are discs of zero solids fraction.  In the lattice,
one row of bubbles forms per period T at ``y_start`` and rises at ``rise_speed``;
every other row is shifted by lambda_H / 2, so the picture repeats every 2T.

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
              bed_height: float = 0.25, bed_alpha: float = 0.6) -> Frame:
    x, y = grid.pixel_centres()
    data = np.where(y < bed_height, bed_alpha, 0.0).astype(np.float32)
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
