"""vibroBed: the Frame type every reader produces and every analysis consumes.

A frame is a 2D array on a uniform pixel grid over a fixed window
[x0, x1] x [y0, y1] (metres) with square pixels of a physical size.  Row 0 is
the BOTTOM of the window (y = y0), column 0 its left side, so array indices
follow physical coordinates; image readers flip camera images to match.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import warnings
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

    def crop(self, rows: tuple[int, int], columns: tuple[int, int]) -> "PixelGrid":
        """The grid of the pixels ``rows[0] <= row < rows[1]``, ``columns[0] <= column < columns[1]``."""
        (r0, r1), (c0, c1) = rows, columns
        if not (0 <= r0 < r1 <= self.ny and 0 <= c0 < c1 <= self.nx):
            raise VibrobedError(f"empty window: rows {r0}..{r1}, columns {c0}..{c1} of a {self.ny} x {self.nx} grid")
        p = self.pixel_size
        return PixelGrid(self.x0 + c0 * p, self.x0 + c1 * p, self.y0 + r0 * p, self.y0 + r1 * p, p)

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

    def cropped(self, window: "Window") -> "Frame":
        """The part of this frame inside ``window`` (a view, no copy)."""
        (r0, r1), (c0, c1) = window.rows, window.columns
        return Frame(self.data[r0:r1, c0:c1], self.time, window.grid, self.quantity, self.source)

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


# --------------------------------------------------------------------------- #
# The bed window: the part of the frames below the bed surface
# --------------------------------------------------------------------------- #

#: A row belongs to the freeboard when its lateral mean is below this fraction of the bed value.
SURFACE_LEVEL = 0.5


@dataclass(frozen=True)
class Window:
    """A rectangle of whole pixels of a frame grid and how it was chosen."""

    grid: PixelGrid  # the window's own grid
    rows: tuple[int, int]  # rows [r0, r1) of the frame grid
    columns: tuple[int, int]  # columns [c0, c1)
    mode: str  # 'bed' (found from the frames), 'full' (the whole frame) or 'given' (--window)
    how: str  # one line: how the bounds were found
    surfaces: dict | None = None  # bed-surface heights of the analysed frames (min/mean/max/count)

    @classmethod
    def whole(cls, grid: PixelGrid, mode: str, how: str, surfaces: dict | None = None) -> "Window":
        return cls(grid, (0, grid.ny), (0, grid.nx), mode, how, surfaces)

    @property
    def is_whole(self) -> bool:
        return self.rows == (0, self.grid.ny) and self.columns == (0, self.grid.nx)

    def as_dict(self) -> dict:
        return {"mode": self.mode, "how": self.how, **self.grid.as_dict(),
                "rows": list(self.rows), "columns": list(self.columns), "surface": self.surfaces}


def solids_profile(frame: Frame, gas_is_bright: bool = True) -> np.ndarray:
    """Laterally averaged 'solids-likeness' per row, zero in a clear freeboard.

    Solids-fraction frames: the mean solids fraction of each row.  Camera frames
    (grey levels): the distance of each row's mean grey level from the freeboard's
    (the gas-side extreme of the profile: the brightest row when gas is bright),
    so the same rule finds the surface; this assumes the picture shows a freeboard.
    Rows without data are NaN.
    """
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN rows (outside the mesh)
        profile = np.nanmean(frame.data, axis=1).astype(np.float64)
    if frame.quantity == GREY_LEVEL and np.isfinite(profile).any():
        gas = np.nanmax(profile) if gas_is_bright else np.nanmin(profile)
        profile = np.abs(profile - gas)
    return profile


def bed_surface_height(frame: Frame, gas_is_bright: bool = True) -> float:
    """Height [m] of the bed surface of one frame.

    The bed value b is the median of the row profile over the rows above half
    its maximum (rows in the bed: a dense wall or distributor layer and bubble
    rows hardly move it).  The surface is the lowest height above which the
    profile stays below ``SURFACE_LEVEL`` x b up to the top of the frame, located
    to a fraction of a pixel between the last bed row and the row above it.
    "Stays below from there upward", not "the first drop": a row of big bubbles
    inside the bed dips below the level but has bed above it again.  A frame
    whose top row is still bed has its surface at the top of the frame.
    """
    grid = frame.grid
    profile = solids_profile(frame, gas_is_bright)
    finite = np.isfinite(profile)
    if not finite.any() or np.nanmax(profile) <= 0:
        return grid.y0  # no bed at all
    peak = np.nanmax(profile)
    bed = float(np.median(profile[finite & (profile >= 0.5 * peak)]))
    level = SURFACE_LEVEL * bed
    in_bed = np.flatnonzero(finite & (profile >= level))
    top = int(in_bed[-1])  # the highest row at or above the level: everything above it is freeboard
    if top == grid.ny - 1:
        return grid.y1
    below, above = profile[top], profile[top + 1]
    fraction = 0.5 if not np.isfinite(above) or below == above else (below - level) / (below - above)
    return float(grid.to_y(top) + min(max(fraction, 0.0), 1.0) * grid.pixel_size)


#: the container's sloshing modes looked for in the bed surface: cos(n pi x / W), n = 1, 2
SLOSHING_MODES = (1, 2)
#: column bins of the surface profile they are projected from
SURFACE_BINS = 16


def surface_mode_amplitudes(frame: Frame, gas_is_bright: bool = True,
                            modes: tuple[int, ...] = SLOSHING_MODES, bins: int = SURFACE_BINS) -> np.ndarray:
    """Amplitudes a_n [m] of the modes cos(n pi (x - x0) / W) in the frame's bed surface profile.

    The profile is bed_surface_height of each of ``bins`` column bins; a_n is its projection
    (a surface h = H + a cos(n pi x / W) gives a_n = a).  These are the container's standing
    surface waves: a fluidized bed that sloshes at f/2 rocks in them (n = 1 side to side,
    n = 2 a central heap and trough), and its frames then repeat every two periods without any
    bubble lattice.  The bubbles of a lattice (several per row) live in higher modes.
    """
    grid = frame.grid
    size, width = grid.pixel_size, grid.x1 - grid.x0
    edges = np.linspace(0, grid.nx, max(1, min(bins, grid.nx)) + 1).round().astype(int)
    heights = np.array([bed_surface_height(
        Frame(frame.data[:, c0:c1], frame.time,
              PixelGrid(grid.x0 + c0 * size, grid.x0 + c1 * size, grid.y0, grid.y1, size), frame.quantity),
        gas_is_bright) for c0, c1 in zip(edges[:-1], edges[1:])])
    weights = np.diff(edges) * size
    centres = (edges[:-1] + edges[1:]) * size / (2 * width)
    deviation = heights - np.average(heights, weights=weights)
    return np.array([2.0 * np.sum(weights * deviation * np.cos(n * np.pi * centres)) / width for n in modes])


def row_deviation(data: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The field less its mean over each pixel row (float64; NaN pixels, outside the mesh,
    become 0 and are left out of the means), and the mask of the pixels with data."""
    values = np.asarray(data, dtype=np.float64)
    valid = np.isfinite(values)
    counts = valid.sum(axis=1, keepdims=True)
    means = np.where(valid, values, 0.0).sum(axis=1, keepdims=True) / np.maximum(counts, 1)
    return np.where(valid, values - means, 0.0), valid


#: the part of the bed window (fractions of its height) whose lateral profile shows the rows:
#: the upper half, where the bubbles of a row have formed (lower down the gas enters as layers)
ROW_BAND = (0.5, 1.0)


def row_band(grid: PixelGrid, band: tuple[float, float] = ROW_BAND) -> tuple[int, int]:
    """Rows [r0, r1) of ``grid`` in ``band`` (fractions of its height from the bottom)."""
    lo, hi = band
    if not 0.0 <= lo < hi <= 1.0:
        raise VibrobedError(f"row band {band}: needs 0 <= lower < upper <= 1 (fractions of the window height)")
    r0 = min(int(np.floor(lo * grid.ny)), grid.ny - 1)
    return r0, max(r0 + 1, int(np.ceil(hi * grid.ny)))


def lateral_profile(frame: Frame, band: tuple[float, float] = ROW_BAND) -> Frame:
    """The column means of ``frame`` over the rows in ``band`` (fractions of its height from
    the bottom), as a frame one pixel high.

    A row of bubbles is a lateral wave in it; in a triangular lattice the row one period on
    is shifted by half a spacing, so the profile changes sign one period on and comes back
    two periods on.  Chaotic bubbles leave noise, a bubble-free bed a flat profile.
    """
    grid = frame.grid
    r0, r1 = row_band(grid, band)
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns (outside the mesh)
        values = np.nanmean(frame.data[r0:r1], axis=0).astype(np.float64)
    y0 = grid.y0 + r0 * grid.pixel_size
    return Frame(values[None, :], frame.time, PixelGrid(grid.x0, grid.x1, y0, y0 + grid.pixel_size, grid.pixel_size),
                 frame.quantity, frame.source)


@dataclass(frozen=True)
class BedWindowSettings:
    """Margins [m] of the automatic bed window (None: the default number of pixels)."""

    distributor_margin: float | None = None  # above the bottom of the frame; default 2 pixels
    surface_margin: float | None = None  # below the lowest bed surface; default 2 pixels
    wall_margin: float = 0.0  # from each side wall
    min_rows: int = 3  # a shallower window is refused

    DEFAULT_MARGIN_PIXELS = 2


def bed_window(grid: PixelGrid, surfaces: np.ndarray, settings: BedWindowSettings, how: str = "") -> Window:
    """The bed window of frames on ``grid`` whose bed surfaces were ``surfaces`` [m].

    x: the full width less ``wall_margin`` on each side; y: from ``distributor_margin``
    above the bottom of the frame up to ``surface_margin`` below the LOWEST
    surface, both rounded inwards to whole pixels.
    """
    surfaces = np.asarray(surfaces, dtype=float)
    if surfaces.size == 0:
        raise VibrobedError("missing frames: no frame to find the bed surface in")
    p = grid.pixel_size
    default = BedWindowSettings.DEFAULT_MARGIN_PIXELS * p
    bottom = default if settings.distributor_margin is None else settings.distributor_margin
    top_margin = default if settings.surface_margin is None else settings.surface_margin
    if min(bottom, top_margin, settings.wall_margin) < 0:
        raise VibrobedError("the bed-window margins must not be negative")
    lowest = float(surfaces.min())
    r0 = int(np.ceil(bottom / p - 1e-9))
    r1 = min(grid.ny, int(np.floor((lowest - top_margin - grid.y0) / p + 1e-9)))
    c0 = int(np.ceil(settings.wall_margin / p - 1e-9))
    c1 = grid.nx - c0
    stats = {"min": lowest, "mean": float(surfaces.mean()), "max": float(surfaces.max()), "count": int(surfaces.size)}
    if r1 - r0 < settings.min_rows:
        raise VibrobedError(
            f"bed too shallow for a window: the lowest bed surface is at y={lowest:g} m, which leaves "
            f"{max(r1 - r0, 0)} pixel rows between the distributor margin ({bottom:g} m) and the surface margin "
            f"({top_margin:g} m); at least {settings.min_rows} are needed (smaller --pixel-size or margins, "
            "or --window-mode full)"
        )
    if c1 - c0 < 1:
        raise VibrobedError(f"empty window: a wall margin of {settings.wall_margin:g} m leaves no column")
    text = (f"bed window: y from {bottom:g} m above the bottom to {top_margin:g} m below the lowest bed surface "
            f"(y={lowest:.4g} m), wall margin {settings.wall_margin:g} m" + (f"; {how}" if how else ""))
    return Window(grid.crop((r0, r1), (c0, c1)), (r0, r1), (c0, c1), "bed", text, stats)
