"""vibroBed: the Frame type every reader produces and every analysis consumes.

A frame is a 2D array on a uniform pixel grid over a fixed window
[x0, x1] x [y0, y1] (metres) with square pixels of a physical size.  Row 0 is
the BOTTOM of the window (y = y0), column 0 its left side, so array indices
follow physical coordinates; image readers flip camera images to match.

License: GPL-3.0-or-later
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import VibrobedError

#: Relative tolerance for "the window is a whole number of pixels".
_WHOLE_PIXEL_TOLERANCE = 1e-6

#: Quantities a frame can hold.
SOLIDS_FRACTION = "solids_fraction"
GREY_LEVEL = "grey_level"


@dataclass(frozen=True)
class PixelGrid:
    """A uniform grid of square pixels covering the window [x0, x1] x [y0, y1]."""

    x0: float
    x1: float
    y0: float
    y1: float
    pixel_size: float
    nx: int = field(init=False)
    ny: int = field(init=False)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.pixel_size) and self.pixel_size > 0):
            raise VibrobedError(f"pixel size must be positive, got {self.pixel_size}")
        width, height = self.x1 - self.x0, self.y1 - self.y0
        if width <= 0 or height <= 0:
            raise VibrobedError(
                f"empty window [{self.x0}, {self.x1}] x [{self.y0}, {self.y1}] m"
            )
        nx, ny = width / self.pixel_size, height / self.pixel_size
        for name, n, length in (("width", nx, width), ("height", ny, height)):
            if abs(n - round(n)) > _WHOLE_PIXEL_TOLERANCE * max(1.0, n):
                raise VibrobedError(
                    f"inconsistent pixel spacing: window {name} {length:g} m is not a whole "
                    f"number of {self.pixel_size:g} m pixels ({n:.4f})"
                )
        object.__setattr__(self, "nx", int(round(nx)))
        object.__setattr__(self, "ny", int(round(ny)))

    @property
    def shape(self) -> tuple[int, int]:
        """Array shape (rows, columns) = (ny, nx)."""
        return (self.ny, self.nx)

    @property
    def pixel_area(self) -> float:
        return self.pixel_size * self.pixel_size

    def x_centres(self) -> np.ndarray:
        return self.x0 + (np.arange(self.nx) + 0.5) * self.pixel_size

    def y_centres(self) -> np.ndarray:
        return self.y0 + (np.arange(self.ny) + 0.5) * self.pixel_size

    def pixel_centres(self) -> tuple[np.ndarray, np.ndarray]:
        """Coordinates (X, Y) of all pixel centres, each of shape (ny, nx)."""
        return np.meshgrid(self.x_centres(), self.y_centres())

    def to_x(self, column: np.ndarray | float) -> np.ndarray | float:
        """Physical x of a (fractional) column index measured at pixel centres."""
        return self.x0 + (np.asarray(column) + 0.5) * self.pixel_size

    def to_y(self, row: np.ndarray | float) -> np.ndarray | float:
        return self.y0 + (np.asarray(row) + 0.5) * self.pixel_size

    def same_as(self, other: "PixelGrid") -> bool:
        tol = 1e-9 * max(abs(self.x1 - self.x0), abs(self.y1 - self.y0))
        return self.shape == other.shape and all(
            abs(a - b) <= tol
            for a, b in (
                (self.x0, other.x0),
                (self.y0, other.y0),
                (self.x1, other.x1),
                (self.y1, other.y1),
            )
        )

    def as_dict(self) -> dict[str, float | int]:
        return {
            "x0": self.x0,
            "x1": self.x1,
            "y0": self.y0,
            "y1": self.y1,
            "pixel_size": self.pixel_size,
            "nx": self.nx,
            "ny": self.ny,
        }


@dataclass(frozen=True)
class Frame:
    """One snapshot: ``data`` of shape grid.shape (NaN = no data), at ``time`` seconds."""

    data: np.ndarray
    time: float
    grid: PixelGrid
    quantity: str = SOLIDS_FRACTION
    source: str = ""

    def __post_init__(self) -> None:
        if self.data.shape != self.grid.shape:
            raise VibrobedError(
                f"frame data shape {self.data.shape} does not match its pixel grid "
                f"{self.grid.shape}"
            )

    def gas_fraction(self) -> np.ndarray:
        """Gas fraction 1 - solids fraction (only meaningful for solids-fraction frames)."""
        return 1.0 - self.data


def check_same_grid(reference: PixelGrid, frame: Frame) -> None:
    """Refuse a stream whose frames change window or pixel spacing half-way."""
    if not reference.same_as(frame.grid):
        raise VibrobedError(
            f"inconsistent pixel spacing: frame at t={frame.time:g} s has grid "
            f"{frame.grid.as_dict()}, earlier frames {reference.as_dict()}"
        )
