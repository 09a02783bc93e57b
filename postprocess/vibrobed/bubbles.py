"""vibroBed: bubble detection, tracking and spacing statistics.

Per frame
- gas mask: gas fraction 1 - alpha_s above a threshold (0.7/0.8/0.85 are all in
  the literature), or for camera images a grey level (given, or Otsu's);
- connected regions (8-connectivity, opencv); regions touching the distributor
  (starting in the bottom rows of the window) or the top edge of the window are
  dropped, and so are tiny ones.  With a window reaching into the freeboard, the
  gas touching the top edge is the freeboard and the bubbles erupting into it;
  with the bed window (top below the lowest bed surface) it is the bubbles the
  window cuts, whose size is unknown, exactly as at the distributor edge.  The
  distributor edge is a band, not one row: in a vibrated bed the gas gap the
  distributor feeds under the lifted bed is often one interpolated row above the
  bottom of the window;
- gas layers: regions far wider than high (the gaps and the horizontal gas
  layers a vibrated bed holds low down, where bubbles have not yet formed) are
  not bubbles; they are dropped and counted apart;
- D_b = sqrt(4 A_b / pi) from the region area A_b, centroid (x, y);
- rows: bubbles sorted by height, a new row where the height gap exceeds the
  median diameter (bubbles whose vertical extents overlap share a row: the rows
  of a real lattice are ragged, and a tighter gap splits them); lambda_H =
  centre distance of horizontal neighbours in a row, lambda_V = height
  difference of neighbouring rows.
Across frames
- tracking by nearest predicted position; a match is refused for a large jump,
  a large size change or a downward move; u_b = slope of a least-squares line
  of centroid height against time per track, and the track's rise coefficient
  u_b / sqrt(g D_b) (D_b averaged over the track) to set against C1 of the
  rise law u_b = C1 sqrt(g D_b): 0.71 for three-dimensional bubbles, about 0.5
  for planar ones that span a slab.
Statistics are accumulated on the fly (running mean/sd, fixed-bin histogram),
so memory does not grow with the number of frames.

License: GPL-3.0-or-later
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import VibrobedError
from .frames import GREY_LEVEL, Frame
from .theory import GRAVITY, bubble_rise_velocity

DEFAULT_THRESHOLDS = (0.7, 0.8, 0.85)


@dataclass(frozen=True)
class DetectionSettings:
    """How a frame is turned into bubbles."""

    gas_threshold: float = 0.8  # gas fraction above which a pixel is bubble
    grey_level: float | None = None  # camera frames: bubble above this level; None = Otsu
    dark_bubbles: bool = False  # camera frames: bubbles darker than the bed
    min_diameter_pixels: float = 3.0  # smaller regions are noise, not bubbles
    drop_touching_distributor: bool = True
    drop_touching_free_surface: bool = True
    # a region whose lowest pixel lies in this many rows at the bottom of the window touches the distributor
    distributor_band_pixels: int = 2
    # a region at least this many times wider than high is a gas layer, not a bubble (None: keep them)
    layer_aspect: float | None = 3.0

    def __post_init__(self) -> None:
        if self.distributor_band_pixels < 1:
            raise VibrobedError(f"distributor band of {self.distributor_band_pixels} pixel rows: at least 1 is needed")
        if self.layer_aspect is not None and self.layer_aspect <= 1.0:
            raise VibrobedError(f"gas-layer aspect ratio {self.layer_aspect:g}: must exceed 1 (a round bubble is 1)")


@dataclass(frozen=True)
class Detections:
    """Bubbles found in one frame (arrays of equal length, SI units)."""

    time: float
    x: np.ndarray
    y: np.ndarray
    area: np.ndarray
    diameter: np.ndarray
    labels: np.ndarray | None  # label image of the kept bubbles (0 = none), if asked
    free_surface_height: float | None  # median height of the freeboard's lower edge
    layers: int = 0  # gas layers dropped (regions far wider than high)

    def __len__(self) -> int:
        return int(self.x.size)


def gas_mask(frame: Frame, settings: DetectionSettings) -> np.ndarray:
    """Boolean bubble mask of a frame (NaN pixels are never bubble)."""
    import cv2

    if frame.quantity == GREY_LEVEL:
        grey = np.nan_to_num(frame.data, nan=0.0)
        if settings.grey_level is None:
            grey8 = np.clip(grey, 0, 255).astype(np.uint8)
            level, _ = cv2.threshold(grey8, 0, 255, cv2.THRESH_BINARY | cv2.THRESH_OTSU)
        else:
            level = settings.grey_level
        return grey < level if settings.dark_bubbles else grey > level
    with np.errstate(invalid="ignore"):
        return (1.0 - frame.data) > settings.gas_threshold


def detect_bubbles(frame: Frame, settings: DetectionSettings, keep_labels: bool = False) -> Detections:
    import cv2

    mask = gas_mask(frame, settings).astype(np.uint8)
    count, labels, stats, centroids = cv2.connectedComponentsWithStats(mask, connectivity=8, ltype=cv2.CV_32S)
    ny, nx = labels.shape
    bottom, height, area = stats[:, cv2.CC_STAT_TOP], stats[:, cv2.CC_STAT_HEIGHT], stats[:, cv2.CC_STAT_AREA]
    width = stats[:, cv2.CC_STAT_WIDTH]
    touches_top = bottom + height >= ny  # our row ny-1 is the top of the window
    touches_top[0] = False  # label 0 is the particles
    free_surface = None
    if touches_top.any():
        # The freeboard is the gas connected to the top of the window; its lower
        # edge, column by column, is the free surface of this frame.  Only the
        # rows the freeboard spans are looked at.
        first_row = int(bottom[touches_top].min())
        in_freeboard = touches_top[labels[first_row:]]
        has_freeboard = in_freeboard.any(axis=0)
        lowest_row = first_row + np.argmax(in_freeboard, axis=0)
        free_surface = float(np.median(frame.grid.to_y(lowest_row[has_freeboard])) - 0.5 * frame.grid.pixel_size)
    keep = area >= np.pi / 4.0 * settings.min_diameter_pixels**2
    keep[0] = False
    if settings.drop_touching_free_surface:
        keep &= ~touches_top
    if settings.drop_touching_distributor:
        keep &= bottom >= settings.distributor_band_pixels
    layers = 0
    if settings.layer_aspect is not None:
        flat = keep & (width >= settings.layer_aspect * height)
        layers = int(flat.sum())
        keep &= ~flat
    kept = np.flatnonzero(keep)
    areas = area[kept] * frame.grid.pixel_area
    kept_labels = None
    if keep_labels:
        relabel = np.zeros(count, dtype=np.int32)
        relabel[kept] = np.arange(1, kept.size + 1)
        kept_labels = relabel[labels]
    return Detections(
        time=frame.time,
        x=np.asarray(frame.grid.to_x(centroids[kept, 0]), dtype=float),
        y=np.asarray(frame.grid.to_y(centroids[kept, 1]), dtype=float),
        area=areas,
        diameter=np.sqrt(4.0 * areas / np.pi),
        labels=kept_labels,
        free_surface_height=free_surface,
        layers=layers,
    )


# --------------------------------------------------------------------------- #
# Rows and spacings
# --------------------------------------------------------------------------- #

#: a new row where the height step to the next bubble exceeds this many median diameters: equal
#: bubbles closer in height than one diameter overlap vertically and so sit in one row.  Half a
#: diameter split the rows of a lattice whose bubbles scatter in height by half a diameter and
#: read its lambda_V about a third low (tests/postprocess/test_analysis.py, test_pattern.py)
ROW_GAP_DIAMETERS = 1.0


@dataclass(frozen=True)
class RowSpacings:
    horizontal: np.ndarray  # lambda_H samples
    vertical: np.ndarray  # lambda_V samples
    bubbles_per_row: np.ndarray


def row_spacings(detections: Detections, row_gap: float | None = None) -> RowSpacings:
    """Group one frame's bubbles into rows and measure neighbour distances.

    ``row_gap``: the height step between consecutive bubbles (sorted by height) that starts a
    new row; by default ROW_GAP_DIAMETERS median diameters."""
    empty = np.empty(0)
    if len(detections) == 0:
        return RowSpacings(empty, empty, empty)
    if row_gap is None:
        row_gap = ROW_GAP_DIAMETERS * float(np.median(detections.diameter))
    order = np.argsort(detections.y)
    heights, xs = detections.y[order], detections.x[order]
    row_of = np.concatenate([[0], np.cumsum(np.diff(heights) > row_gap)])
    horizontal, row_heights, per_row = [], [], []
    for row in range(int(row_of[-1]) + 1):
        members = row_of == row
        row_heights.append(heights[members].mean())
        per_row.append(int(members.sum()))
        horizontal.append(np.diff(np.sort(xs[members])))
    return RowSpacings(
        np.concatenate(horizontal) if horizontal else empty,
        np.diff(np.asarray(row_heights)),
        np.asarray(per_row, dtype=float),
    )


# --------------------------------------------------------------------------- #
# Tracking
# --------------------------------------------------------------------------- #

@dataclass
class Track:
    times: list[float] = field(default_factory=list)
    x: list[float] = field(default_factory=list)
    y: list[float] = field(default_factory=list)
    diameter: list[float] = field(default_factory=list)
    missed: int = 0

    def predicted(self, time: float) -> tuple[float, float]:
        """Position expected at ``time``: the last velocity, or u_b* for a new track."""
        if len(self.times) >= 2:
            dt = self.times[-1] - self.times[-2]
            vx = (self.x[-1] - self.x[-2]) / dt
            vy = (self.y[-1] - self.y[-2]) / dt
        else:
            vx, vy = 0.0, float(bubble_rise_velocity(self.diameter[-1]))
        step = time - self.times[-1]
        return self.x[-1] + vx * step, self.y[-1] + vy * step

    def rise_velocity(self) -> float:
        """u_b: slope of the least-squares line y(t)."""
        return float(np.polyfit(np.asarray(self.times), np.asarray(self.y), 1)[0])


@dataclass(frozen=True)
class TrackingSettings:
    max_jump_diameters: float = 0.5  # allowed distance from the prediction, in bubble diameters
    max_jump_pixels: float = 2.0  # ... but at least this many pixels
    max_size_change: float = 0.3  # relative change of D_b between matches
    max_downward_pixels: float = 1.0  # tolerated downward move (noise)
    max_missed_frames: int = 1
    min_track_points: int = 5


class BubbleTracker:
    """Greedy nearest-prediction tracker; finished tracks reduce to their u_b."""

    def __init__(self, settings: TrackingSettings, pixel_size: float) -> None:
        self.settings = settings
        self.pixel_size = pixel_size
        self.active: list[Track] = []
        self.rise_velocities: list[float] = []
        self.track_diameters: list[float] = []

    def _finish(self, track: Track) -> None:
        if len(track.times) >= self.settings.min_track_points:
            self.rise_velocities.append(track.rise_velocity())
            self.track_diameters.append(float(np.mean(track.diameter)))

    def update(self, detections: Detections) -> None:
        s = self.settings
        n_tracks, n_found = len(self.active), len(detections)
        matched_track = np.zeros(n_tracks, dtype=bool)
        matched_found = np.zeros(n_found, dtype=bool)
        if n_tracks and n_found:
            predicted = np.array([t.predicted(detections.time) for t in self.active])
            last_y = np.array([t.y[-1] for t in self.active])
            last_d = np.array([t.diameter[-1] for t in self.active])
            distance = np.hypot(predicted[:, 0:1] - detections.x[None, :], predicted[:, 1:2] - detections.y[None, :])
            allowed = np.maximum(s.max_jump_diameters * last_d, s.max_jump_pixels * self.pixel_size)
            size_change = np.abs(detections.diameter[None, :] / last_d[:, None] - 1.0)
            downward = (last_y[:, None] - detections.y[None, :]) > s.max_downward_pixels * self.pixel_size
            acceptable = (distance <= allowed[:, None]) & (size_change <= s.max_size_change) & ~downward
            candidates = np.argwhere(acceptable)
            for ti, di in candidates[np.argsort(distance[acceptable], kind="stable")]:
                if matched_track[ti] or matched_found[di]:
                    continue
                matched_track[ti] = matched_found[di] = True
                track = self.active[ti]
                track.times.append(detections.time)
                track.x.append(float(detections.x[di]))
                track.y.append(float(detections.y[di]))
                track.diameter.append(float(detections.diameter[di]))
                track.missed = 0
        survivors = []
        for track, matched in zip(self.active, matched_track):
            if not matched:
                track.missed += 1
            if track.missed > s.max_missed_frames:
                self._finish(track)
            else:
                survivors.append(track)
        for di in np.flatnonzero(~matched_found):
            survivors.append(
                Track([detections.time], [float(detections.x[di])], [float(detections.y[di])], [float(detections.diameter[di])])
            )
        self.active = survivors

    def close(self) -> None:
        for track in self.active:
            self._finish(track)
        self.active = []


# --------------------------------------------------------------------------- #
# Statistics
# --------------------------------------------------------------------------- #

class RunningStats:
    """Count, mean and standard deviation without storing samples (Welford)."""

    def __init__(self) -> None:
        self.count = 0
        self.mean = 0.0
        self._m2 = 0.0

    def add(self, values: np.ndarray) -> None:
        values = np.asarray(values, dtype=float).ravel()
        n = values.size
        if n == 0:
            return
        batch_mean = float(values.mean())
        batch_m2 = float(((values - batch_mean) ** 2).sum())
        total = self.count + n
        delta = batch_mean - self.mean
        self.mean += delta * n / total
        self._m2 += batch_m2 + delta * delta * self.count * n / total
        self.count = total

    @property
    def sd(self) -> float | None:
        return float(np.sqrt(self._m2 / (self.count - 1))) if self.count > 1 else None

    def as_dict(self) -> dict[str, float | int | None]:
        return {"mean": self.mean if self.count else None, "sd": self.sd, "count": self.count}


class BubbleStatistics:
    """Detection + tracking + spacing statistics for one threshold, fed frame by frame."""

    def __init__(
        self,
        detection: DetectionSettings,
        tracking: TrackingSettings,
        pixel_size: float,
        spin_up: float = 0.0,
        histogram_max_diameter: float = 0.1,
    ) -> None:
        self.detection = detection
        self.spin_up = spin_up
        self.tracker = BubbleTracker(tracking, pixel_size)
        self.diameter = RunningStats()
        self.lambda_h = RunningStats()
        self.lambda_v = RunningStats()
        self.per_row = RunningStats()
        self.per_frame = RunningStats()
        self.layers_per_frame = RunningStats()
        self.free_surface = RunningStats()
        self.histogram_edges = np.arange(0.0, histogram_max_diameter + pixel_size, pixel_size)
        self.histogram = np.zeros(self.histogram_edges.size - 1, dtype=np.int64)
        self.frames = 0

    def push(self, frame: Frame, keep_labels: bool = False, surface_height: float | None = None) -> Detections:
        """Detect and accumulate one frame.  ``surface_height``: the frame's bed surface
        found elsewhere (the bed window holds no freeboard), used instead of the
        freeboard edge the detection sees."""
        found = detect_bubbles(frame, self.detection, keep_labels)
        if frame.time < self.spin_up:
            return found
        self.frames += 1
        self.tracker.update(found)
        self.diameter.add(found.diameter)
        self.per_frame.add(np.array([len(found)]))
        self.layers_per_frame.add(np.array([found.layers]))
        surface = found.free_surface_height if surface_height is None else surface_height
        if surface is not None:
            self.free_surface.add(np.array([surface]))
        self.histogram += np.histogram(found.diameter, self.histogram_edges)[0]
        spacings = row_spacings(found)
        self.lambda_h.add(spacings.horizontal)
        self.lambda_v.add(spacings.vertical)
        self.per_row.add(spacings.bubbles_per_row)
        return found

    def summary(self) -> dict:
        self.tracker.close()
        rise = RunningStats()
        rise.add(np.asarray(self.tracker.rise_velocities))
        coefficient = RunningStats()
        coefficient.add(rise_coefficients(self.tracker.rise_velocities, self.tracker.track_diameters))
        return {
            "gas_threshold": self.detection.gas_threshold,
            "frames": self.frames,
            "D_b": self.diameter.as_dict(),
            "u_b": rise.as_dict(),
            "rise_coefficient": coefficient.as_dict(),
            "lambda_H": self.lambda_h.as_dict(),
            "lambda_V": self.lambda_v.as_dict(),
            "bubbles_per_row": self.per_row.as_dict(),
            "bubbles_per_frame": self.per_frame.as_dict(),
            "gas_layers_per_frame": self.layers_per_frame.as_dict(),
            "free_surface_height": self.free_surface.as_dict(),
            "tracks": len(self.tracker.rise_velocities),
            "histogram": {
                "edges": self.histogram_edges.tolist(),
                "counts": self.histogram.tolist(),
            },
        }


def rise_coefficients(rise_velocities, diameters, g: float = GRAVITY) -> np.ndarray:
    """u_b / sqrt(g D_b) per track: the C1 of the rise law the bubbles follow."""
    u = np.asarray(rise_velocities, dtype=float)
    d = np.asarray(diameters, dtype=float)
    keep = d > 0.0
    return u[keep] / np.sqrt(g * d[keep])


def table1_row(summary: dict, eps_s: float = 0.63, g: float = GRAVITY) -> dict[str, float | None]:
    """One row in the form of the paper's Table 1 from a bubble summary.

    Measured: D_b, u_b, h_1,c = lambda_V - D_b.  Model: u_b* (Eq. 4, measured
    D_b), f_r,c* (Eq. 2 with the measured h_1,c), h_1,c* (Eq. 6).
    """
    from . import theory

    d_b = summary["D_b"]["mean"]
    lambda_v = summary["lambda_V"]["mean"]
    h1c = (lambda_v - d_b) if (d_b is not None and lambda_v is not None) else None
    return {
        "D_b": d_b,
        "D_b_sd": summary["D_b"]["sd"],
        "u_b": summary["u_b"]["mean"],
        "u_b_sd": summary["u_b"]["sd"],
        "rise_coefficient": (summary.get("rise_coefficient") or {}).get("mean"),
        "u_b_star": None if d_b is None else float(theory.bubble_rise_velocity(d_b, g=g)),
        "f_rc_star": None if not h1c or h1c <= 0 else float(theory.resonant_frequency(h1c, eps_s, g)),
        "h_1c": h1c,
        "lambda_V_sd": summary["lambda_V"]["sd"],
        "h_1c_star": None if d_b is None else float(theory.critical_height(d_b, eps_s)),
        "lambda_H": summary["lambda_H"]["mean"],
        "lambda_V": lambda_v,
    }


def check_threshold(value: float) -> float:
    if not 0.0 < value < 1.0:
        raise VibrobedError(f"gas-fraction threshold must lie in (0, 1), got {value}")
    return value
