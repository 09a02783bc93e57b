"""vibroBed: the lattice's spacings from the spatial autocorrelation of the frames.

The bubble rows of ``bubbles.row_spacings`` are groups of bubbles at nearly the
same height.  Real rows are not level: when the bubbles of a row scatter in
height by more than about half a diameter while the rows are only two or three
diameters apart, the grouping splits or merges rows, and lambda_V (the height
step between neighbouring rows) and the count per row are off.
This measure needs no bubble and no row.  Per frame, the deviation of the field
from its own mean over each pixel row (the bed's vertical profile, the layers
and the heave are horizontal, so they go) is autocorrelated in two dimensions;
the maps are averaged over the frames after the spin-up.  In a lattice of rows
the mean map has, besides the central peak of the bubbles themselves,
- a peak at (lambda_H, 0): the neighbour in the same row;
- a peak at (dx, lambda_V): the nearest row above, with dx = lambda_H / 2 in a
  triangular lattice (each row halfway between the bubbles of the last) and
  dx = 0 in an aligned one;
and scatter in height only widens the peaks.  Chaotic bubbles leave the central
peak and noise.  A peak counts if it reaches PEAK_FLOOR; for the nearest row
the lowest peak above the central one that reaches half of the highest.

License: GPL-3.0-or-later
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .frames import Frame, row_deviation

#: a side peak weaker than this (autocorrelation coefficient) is not a lattice
PEAK_FLOOR = 0.1
#: the nearest row: the lowest peak reaching this fraction of the highest one above the centre
ROW_PEAK_FRACTION = 0.5
#: lateral and vertical reach of the map, as fractions of the window's width and height
REACH = (0.5, 2.0 / 3.0)


@dataclass(frozen=True)
class PatternSpacing:
    """The lattice read off the mean autocorrelation map (lengths in m)."""

    frames: int
    lambda_h: float | None  # the same-row peak (dx, 0)
    lambda_h_peak: float | None
    lambda_v: float | None  # height of the nearest-row peak
    row_shift: float | None  # its lateral offset over lambda_H, folded into [0, 0.5]: 0.5 triangular
    row_peak: float | None

    def as_dict(self) -> dict:
        return asdict(self)


def autocorrelation(data: np.ndarray) -> np.ndarray | None:
    """The normalised autocorrelation of one frame's row deviation, offsets dy = 0..ny-1 (rows)
    and dx = -(nx-1)..nx-1 (columns, centre at nx-1); None for a frame without deviation.

    Each offset is divided by the number of pixel pairs it has, so large offsets are not
    damped by the shrinking overlap (they are noisier instead, hence REACH)."""
    deviation, valid = row_deviation(data)
    ny, nx = deviation.shape
    shape = (2 * ny, 2 * nx)  # zero padding: no wrap-around
    spectrum = np.fft.rfft2(deviation, shape)
    overlap_spectrum = np.fft.rfft2(valid.astype(np.float64), shape)
    product = np.fft.irfft2(spectrum * np.conj(spectrum), shape)
    pairs = np.fft.irfft2(overlap_spectrum * np.conj(overlap_spectrum), shape)
    # offsets (dy, dx): dy >= 0 only (the map is point-symmetric), dx both signs
    product = np.concatenate([product[:ny, -(nx - 1):], product[:ny, :nx]], axis=1)
    pairs = np.concatenate([pairs[:ny, -(nx - 1):], pairs[:ny, :nx]], axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        covariance = np.where(pairs > 0.5, product / np.maximum(pairs, 1.0), 0.0)
    zero = covariance[0, nx - 1]
    if not zero > 1e-12:
        return None
    return covariance / zero


class PatternAutocorrelation:
    """Mean autocorrelation map of the frames after ``spin_up``, fed frame by frame."""

    def __init__(self, spin_up: float = 0.0) -> None:
        self.spin_up = spin_up
        self.total: np.ndarray | None = None
        self.frames = 0
        self.pixel_size: float | None = None

    def push(self, frame: Frame) -> None:
        if frame.time < self.spin_up:
            return
        correlation = autocorrelation(frame.data)
        if correlation is None:
            return
        if self.total is None:
            self.total = np.zeros_like(correlation)
            self.pixel_size = frame.grid.pixel_size
        elif correlation.shape != self.total.shape:
            return  # a frame on another grid: not part of this window
        self.total += correlation
        self.frames += 1

    def mean(self) -> np.ndarray | None:
        return None if self.total is None else self.total / self.frames

    def spacing(self) -> PatternSpacing:
        mean = self.mean()
        if mean is None:
            return PatternSpacing(0, None, None, None, None, None)
        return lattice_spacing(mean, self.pixel_size, self.frames)


def search_reach(shape: tuple[int, int]) -> tuple[int, int]:
    """The offsets searched for neighbours in a map of ``autocorrelation``'s shape: up to
    reach_x columns either side of dx = 0 and reach_y - 1 rows up.  Beyond them the pixel pairs
    are few and the map is noise (a few pairs of wall pixels can correlate at 0.5)."""
    ny, width = shape
    centre = (width - 1) // 2
    return min(centre, max(2, int(REACH[0] * (centre + 1)))), min(ny, max(3, int(REACH[1] * ny)))


def first_peak(values: np.ndarray) -> int | None:
    """Index of the first local maximum of ``values`` (a profile against offset) after its
    first trough that reaches PEAK_FLOOR and ROW_PEAK_FRACTION of the highest value
    after that trough; None if there is none."""
    values = np.asarray(values, dtype=float)
    if values.size < 3:
        return None
    falling = np.flatnonzero((values[1:-1] <= values[:-2]) & (values[1:-1] < values[2:]))
    if falling.size == 0:
        return None
    trough = int(falling[0]) + 1
    after = values[trough:]
    level = max(PEAK_FLOOR, ROW_PEAK_FRACTION * float(after.max()))
    inner = np.arange(trough + 1, values.size - 1)  # the last offset has no right-hand neighbour
    peaks = inner[(values[inner] >= values[inner - 1]) & (values[inner] >= values[inner + 1])
                  & (values[inner] >= level)]
    return int(peaks[0]) if peaks.size else None


def lattice_spacing(mean: np.ndarray, pixel_size: float, frames: int = 0) -> PatternSpacing:
    """lambda_H, lambda_V and the row shift from a mean map of ``autocorrelation``.

    lambda_H: the first peak after the first trough of the map along dy = 0.  lambda_V: the same
    along dy of the row profile, the largest value of the map across dx at each dy outside the
    central peak (whose half-widths are the first zero crossings along the two axes), from the
    central peak's height up, so that the nearest row counts wherever its peak sits laterally;
    the row shift is that peak's dx over lambda_H."""
    ny, width = mean.shape
    centre = (width - 1) // 2  # column of dx = 0
    reach_x, reach_y = search_reach(mean.shape)
    if reach_x < 2 or reach_y < 3:  # a window a few pixels across cannot show a neighbour
        return PatternSpacing(frames, None, None, None, None, None)
    part = mean[:reach_y, centre:centre + reach_x + 1]
    # the map is point-symmetric and, for a bed symmetric about its axis, mirror-symmetric:
    # the side dx >= 0 holds it all; dx < 0 is averaged in to halve the noise
    mirrored = mean[:reach_y, centre - reach_x:centre + 1][:, ::-1]
    part = 0.5 * (part + mirrored)
    along_x, along_y = part[0], part[:, 0]
    half_x = int(np.argmax(along_x <= 0)) if (along_x <= 0).any() else along_x.size
    half_y = int(np.argmax(along_y <= 0)) if (along_y <= 0).any() else along_y.size
    lambda_h = lambda_h_peak = None
    k = first_peak(along_x)
    if k is not None:
        lambda_h, lambda_h_peak = float(k * pixel_size), float(along_x[k])
    dy, dx = np.mgrid[0:part.shape[0], 0:part.shape[1]]
    central = (dx / max(half_x, 1)) ** 2 + (dy / max(half_y, 1)) ** 2 < 1.0
    outside = np.where(central, -np.inf, part)
    # from the central peak's height on: a neighbouring row is at least a bubble higher, and below
    # that the profile is the flank of the same-row peak, whose noise would pass for a trough
    # (the zero offset's 1 put first: a profile that rises from there has its trough at the start)
    row_profile = outside.max(axis=1)
    tail = np.where(np.isfinite(row_profile[half_y:]), row_profile[half_y:], -1.0)
    lambda_v = row_shift = row_peak = None
    k = first_peak(np.concatenate([[1.0], tail]))
    if k is not None:
        k += half_y - 1
        lambda_v, row_peak = float(k * pixel_size), float(row_profile[k])
        if lambda_h is not None:
            fraction = (int(np.argmax(outside[k])) * pixel_size / lambda_h) % 1.0
            row_shift = float(min(fraction, 1.0 - fraction))
    return PatternSpacing(frames, lambda_h, lambda_h_peak, lambda_v, row_shift, row_peak)
