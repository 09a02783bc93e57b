"""vibroBed: the local-solidification mechanism -- solids pressure just below bubbles.

Guo, Boyce et al. (PNAS 2021, Figs. 5 and 6D-F) explain structured bubbling by a
densely packed, solid-like region of high particle pressure directly below each
bubble.  This module measures it on frames of solids fraction and of a pressure
field on the same pixel grid:

- bubbles are detected on the solids-fraction frame (``bubbles.detect_bubbles``);
- for each bubble with diameter D_b (in pixels) the *band* is the pixels in the
  bubble's column extent, from its lowest pixel down ``depth`` x D_b (default one
  diameter), excluding bubble pixels; a bubble whose band would leave the
  window is skipped;
- the *control* is every other pixel with data: not in a band and not gas (no
  bubble, no void the detection dropped, no freeboard); its mean pressure is taken row by row, so each band pixel is compared with
  pixels at its own height (a hydrostatic gradient cancels);
- the frame's ratio is sum(p over band pixels) / sum(control row mean over the
  same pixels): 1 when the pressure below bubbles is that of the bed around
  them at the same heights, > 1 for a high-pressure cap.

Per run: the ratio of every frame with at least one band, its mean, sd and
range; a figure of one frame (solids fraction and pressure side by side, same
window, colour scales stated on the colour bars) in the form of Fig. 6D-F.

For particle dumps, a figure in the form of Fig. 5 (``--zoom``): one row per
chosen dump time; the particles of the whole bed with the zoom region marked
in red, the zoomed solids fraction with arrows of the mean particle velocity
per arrow cell, and the zoomed particles coloured by their summed normal
contact force over their weight (``demfields.contact_force_over_weight``).

License: GPL-3.0-or-later
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .bubbles import DetectionSettings, check_threshold, detect_bubbles, gas_mask
from .errors import VibrobedError
from .frames import Frame, PixelGrid, check_same_grid
from .readers import TimedFile

#: Colour scale of the solids-fraction panel (as the snapshot strip).
ALPHA_RANGE = (0.0, 0.65)
#: The pressure panel runs from 0 to this percentile of the drawn frame.
PRESSURE_PERCENTILE = 99.0


@dataclass(frozen=True)
class MechanismSettings:
    detection: DetectionSettings = field(default_factory=DetectionSettings)
    depth_diameters: float = 1.0  # band depth below each bubble, in bubble diameters
    spin_up: float = 0.0  # frames before this time are not counted
    figure_time: float | None = None  # draw the frame nearest this time (default: the one with the most bands)


@dataclass(frozen=True)
class BandRatio:
    """Result of one frame; ``ratio`` is NaN when no bubble had a complete band."""

    time: float
    bubbles: int  # bubbles detected
    bands: int  # bubbles with a complete band below them
    ratio: float
    band_pressure: float  # mean pressure over band pixels
    control_pressure: float  # mean of the height-matched control over the same pixels

    def as_dict(self) -> dict[str, float | int]:
        return {"t": self.time, "bubbles": self.bubbles, "bands": self.bands, "ratio": self.ratio,
                "band_pressure": self.band_pressure, "control_pressure": self.control_pressure}


def bubble_bands(labels: np.ndarray, diameters_pixels: np.ndarray, depth_diameters: float = 1.0
                 ) -> tuple[np.ndarray, int]:
    """Mask of the bands below labelled bubbles (labels 1..n, row 0 = bottom) and how many fit.

    Band of bubble k: columns from its leftmost to its rightmost pixel, rows from
    its lowest row - round(depth x D_k) to its lowest row - 1, bubble pixels excluded.
    """
    if depth_diameters <= 0:
        raise VibrobedError(f"band depth must be positive, got {depth_diameters} bubble diameters")
    count = int(diameters_pixels.size)
    band = np.zeros(labels.shape, dtype=bool)
    if count == 0:
        return band, 0
    rows, cols = np.nonzero(labels)
    index = labels[rows, cols] - 1
    big = np.iinfo(np.int64).max
    bottom = np.full(count, big, dtype=np.int64)
    left = np.full(count, big, dtype=np.int64)
    right = np.full(count, -1, dtype=np.int64)
    np.minimum.at(bottom, index, rows)
    np.minimum.at(left, index, cols)
    np.maximum.at(right, index, cols)
    depth = np.maximum(1, np.rint(depth_diameters * np.asarray(diameters_pixels))).astype(np.int64)
    top_of_band = bottom  # exclusive
    low_of_band = bottom - depth
    fits = low_of_band >= 0
    for k in np.flatnonzero(fits):
        band[low_of_band[k]:top_of_band[k], left[k]:right[k] + 1] = True
    band &= labels == 0
    return band, int(np.count_nonzero(fits))


def band_ratio(labels: np.ndarray, diameters_pixels: np.ndarray, pressure: np.ndarray, time: float = 0.0,
               depth_diameters: float = 1.0, voids: np.ndarray | None = None) -> BandRatio:
    """The below-bubble pressure ratio of one frame (see the module description).

    ``voids``: every gas pixel of the frame (kept bubbles, and the regions the
    detection dropped: too small, at the distributor, the freeboard); they are in
    neither the bands nor the control.
    """
    if pressure.shape != labels.shape:
        raise VibrobedError(f"pressure frame shape {pressure.shape} differs from the bubble labels {labels.shape}")
    band, fitting = bubble_bands(labels, diameters_pixels, depth_diameters)
    valid = np.isfinite(pressure) & (labels == 0)
    if voids is not None:
        valid &= ~voids
    band &= valid
    control = valid & ~band
    # the control's mean per row, and which rows have any control pixel
    control_sum = np.where(control, pressure, 0.0).sum(axis=1)
    control_count = control.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        row_mean = control_sum / control_count
    band &= (control_count > 0)[:, None]
    n = int(np.count_nonzero(band))
    if n == 0:
        return BandRatio(time, int(diameters_pixels.size), fitting, math.nan, math.nan, math.nan)
    rows = np.nonzero(band)[0]
    band_sum = float(pressure[band].sum())
    expected = float(row_mean[rows].sum())
    ratio = band_sum / expected if expected != 0 else math.nan
    return BandRatio(time, int(diameters_pixels.size), fitting, ratio, band_sum / n, expected / n)


def frame_ratio(alpha: Frame, pressure: Frame, settings: MechanismSettings) -> tuple[BandRatio, object]:
    """Detect the bubbles of ``alpha`` and measure the ratio on ``pressure``; also returns the detections."""
    check_same_grid(alpha.grid, pressure)
    found = detect_bubbles(alpha, settings.detection, keep_labels=True)
    diameters = found.diameter / alpha.grid.pixel_size
    voids = gas_mask(alpha, settings.detection)
    return band_ratio(found.labels, diameters, pressure.data, alpha.time, settings.depth_diameters, voids), found


def paired(alpha_frames: Iterable[Frame], pressure_frames: Iterable[Frame], tolerance: float = 1e-9
           ) -> Iterator[tuple[Frame, Frame]]:
    """Pairs of frames at the same time (both streams in time order); unmatched frames are skipped."""
    pressures = iter(pressure_frames)
    current = next(pressures, None)
    for alpha in alpha_frames:
        while current is not None and current.time < alpha.time - tolerance:
            current = next(pressures, None)
        if current is None:
            return
        if abs(current.time - alpha.time) <= tolerance:
            yield alpha, current


@dataclass
class MechanismResult:
    ratios: list[BandRatio]
    shown: tuple[Frame, Frame, object, BandRatio] | None  # the frame pair drawn (None: no frames)

    def summary(self) -> dict:
        values = np.array([r.ratio for r in self.ratios if np.isfinite(r.ratio)])
        return {
            "frames": len(self.ratios),
            "frames_with_bands": int(values.size),
            "ratio": {
                "mean": float(values.mean()) if values.size else None,
                "sd": float(values.std(ddof=1)) if values.size > 1 else None,
                "min": float(values.min()) if values.size else None,
                "max": float(values.max()) if values.size else None,
                "count": int(values.size),
            },
            "bands_per_frame": float(np.mean([r.bands for r in self.ratios])) if self.ratios else None,
        }


def measure(pairs: Iterable[tuple[Frame, Frame]], settings: MechanismSettings) -> MechanismResult:
    """The ratio of every frame pair after spin-up; keeps the pair with the most bands for the figure
    (the last pair when no frame has a band: the figure then shows the fields without a ratio), or
    the pair nearest ``settings.figure_time`` when that is set."""
    ratios: list[BandRatio] = []
    shown = last = None
    for alpha, pressure in pairs:
        if alpha.time < settings.spin_up:
            continue
        result, found = frame_ratio(alpha, pressure, settings)
        ratios.append(result)
        last = (alpha, pressure, found, result)
        if settings.figure_time is not None:
            if shown is None or abs(alpha.time - settings.figure_time) < abs(shown[0].time - settings.figure_time):
                shown = last
        elif np.isfinite(result.ratio) and (shown is None or result.bands > shown[3].bands):
            shown = last
    if not ratios:
        raise VibrobedError("missing frames: no pair of solids-fraction and pressure frames after the spin-up")
    return MechanismResult(ratios, shown if shown is not None else last)


# --------------------------------------------------------------------------- #
# Figure (Fig. 6D-F form)
# --------------------------------------------------------------------------- #

def draw(alpha: Frame, pressure: Frame, found, result: BandRatio, path: Path, pressure_label: str,
         depth_diameters: float = 1.0, unit: str = "Pa") -> dict:
    """Solids fraction and pressure side by side over the same window; returns the colour scales used."""
    from .plots import _figure, _save

    grid = alpha.grid
    extent = (grid.x0, grid.x1, grid.y0, grid.y1)
    finite = pressure.data[np.isfinite(pressure.data)]
    p_max = float(np.percentile(finite, PRESSURE_PERCENTILE)) if finite.size else 1.0
    p_min = min(0.0, float(finite.min())) if finite.size else 0.0
    aspect = (grid.y1 - grid.y0) / (grid.x1 - grid.x0)
    figure = _figure(8.0, 3.0 * aspect + 1.2)
    axes = figure.subplots(1, 2)
    shown_alpha = axes[0].imshow(alpha.data, origin="lower", extent=extent, cmap="Greys",
                                 vmin=ALPHA_RANGE[0], vmax=ALPHA_RANGE[1])
    shown_p = axes[1].imshow(pressure.data, origin="lower", extent=extent, cmap="viridis", vmin=p_min, vmax=p_max)
    band, _ = bubble_bands(found.labels, found.diameter / grid.pixel_size, depth_diameters)
    for ax in axes:
        if found.labels is not None and found.labels.any():
            ax.contour(grid.x_centres(), grid.y_centres(), (found.labels > 0).astype(float), levels=[0.5],
                       colors="red", linewidths=0.8)
        if band.any():
            ax.contour(grid.x_centres(), grid.y_centres(), band.astype(float), levels=[0.5], colors="white",
                       linewidths=0.7, linestyles="dashed")
        ax.set_xlabel("x [m]")
    axes[0].set_ylabel("y [m]")
    figure.colorbar(shown_alpha, ax=axes[0], label=f"solids fraction (scale {ALPHA_RANGE[0]:g}-{ALPHA_RANGE[1]:g})")
    figure.colorbar(shown_p, ax=axes[1], label=f"{pressure_label} [{unit}], scale {p_min:.3g}-{p_max:.3g}")
    axes[0].set_title(f"t = {alpha.time:.3f} s, {found.x.size} bubbles", fontsize=8)
    axes[1].set_title(f"band / same-height value = {result.ratio:.2f}" if np.isfinite(result.ratio)
                      else "no bubble with a complete band below it", fontsize=8)
    figure.tight_layout()
    _save(figure, path)
    return {"solids_fraction": list(ALPHA_RANGE), "pressure": [p_min, p_max],
            "pressure_scale": f"0 (or the minimum) to the {PRESSURE_PERCENTILE:g}th percentile of the frame"}


# --------------------------------------------------------------------------- #
# Figure (Fig. 5 form): particle snapshot, zoomed solids fraction + velocity, contact force
# --------------------------------------------------------------------------- #

#: Arrow cells across the zoom region's width in the velocity panel.
ZOOM_ARROWS = 10


@dataclass(frozen=True)
class ZoomPanel:
    """What one row of the Fig. 5-form figure shows (all from one dump)."""

    time: float
    positions: np.ndarray  # N x 3, every particle
    radii: np.ndarray  # N
    zoom: PixelGrid  # the zoom region's binning grid
    alpha: np.ndarray  # solids fraction on ``zoom``
    arrows: PixelGrid  # the arrow cells
    velocity: np.ndarray  # (ny, nx, 2) mean particle velocity per arrow cell, NaN where empty
    inside: np.ndarray  # N, bool: particle centre in the zoom region
    contact_force: np.ndarray  # N, summed normal contact force / weight


def zoom_panel(item: TimedFile, zoom: PixelGrid, slab_thickness: float, rho_p: float,
               radius_field: str = "radius", stress_field: str = "c_stress", velocity_field: str = "v",
               arrows_across: int = ZOOM_ARROWS) -> ZoomPanel:
    """Read one dump and bin it for the Fig. 5-form row (see :class:`ZoomPanel`)."""
    from . import demfields
    from .readers import _read_vtk, bin_particles

    particles = _read_vtk(item.path)
    radii = demfields.read_per_atom(particles, radius_field, 1, item.path.name).ravel()
    positions = np.asarray(particles.points, dtype=float)
    stress = demfields.read_per_atom(particles, stress_field, 3, item.path.name)
    velocity = demfields.read_per_atom(particles, velocity_field, 3, item.path.name)
    alpha = bin_particles(positions, radii, zoom, slab_thickness)
    width = zoom.x1 - zoom.x0
    cell = width / max(1, int(arrows_across))
    rows = max(1, int(round((zoom.y1 - zoom.y0) / cell)))
    arrows = PixelGrid(zoom.x0, zoom.x1, zoom.y0, zoom.y0 + rows * cell, cell)
    mean_velocity = np.stack([demfields.binned_mean(positions, velocity[:, k], arrows) for k in (0, 1)], axis=-1)
    inside = ((positions[:, 0] >= zoom.x0) & (positions[:, 0] < zoom.x1)
              & (positions[:, 1] >= zoom.y0) & (positions[:, 1] < zoom.y1))
    force = demfields.contact_force_over_weight(stress, radii, rho_p)
    return ZoomPanel(item.time, positions, radii, zoom, alpha, arrows, mean_velocity, inside, force)


def draw_zoom_figure(panels: Sequence[ZoomPanel], bed: PixelGrid, path: Path) -> dict:
    """Rows of (bed snapshot with the zoom region, zoomed alpha + velocity arrows, zoomed contact force/weight).

    The contact-force colour scale runs from 0 to the 99th percentile of the zoomed particles of
    all rows (one scale for every row); returns the colour scales and the arrow scale.
    """
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle, Rectangle

    from .plots import _figure, _save

    if not panels:
        raise VibrobedError("no dumps for the zoom figure")
    zoom = panels[0].zoom
    shown = np.concatenate([p.contact_force[p.inside] for p in panels])
    f_max = float(np.percentile(shown, PRESSURE_PERCENTILE)) if shown.size else 1.0
    f_max = f_max if f_max > 0 else 1.0
    speeds = np.concatenate([np.hypot(p.velocity[..., 0], p.velocity[..., 1]).ravel() for p in panels])
    speeds = speeds[np.isfinite(speeds)]
    v_ref = float(speeds.max()) if speeds.size and speeds.max() > 0 else 1.0
    bed_aspect = (bed.y1 - bed.y0) / (bed.x1 - bed.x0)
    zoom_aspect = (zoom.y1 - zoom.y0) / (zoom.x1 - zoom.x0)
    row_height = max(2.2, 2.6 * max(bed_aspect, zoom_aspect) * 0.9)
    figure = _figure(11.0, row_height * len(panels) + 0.6)
    axes = np.atleast_2d(figure.subplots(len(panels), 3, squeeze=False))
    extent = (zoom.x0, zoom.x1, zoom.y0, zoom.y1)
    for row, panel in zip(axes, panels):
        snapshot, fraction, force = row
        circles = [Circle((x, y), r) for (x, y), r in zip(panel.positions[:, :2], panel.radii)]
        snapshot.add_collection(PatchCollection(circles, facecolor="0.55", edgecolor="none"))
        snapshot.add_patch(Rectangle((zoom.x0, zoom.y0), zoom.x1 - zoom.x0, zoom.y1 - zoom.y0, fill=False,
                                     edgecolor="red", linewidth=1.2))
        snapshot.set_xlim(bed.x0, bed.x1)
        snapshot.set_ylim(bed.y0, bed.y1)
        snapshot.set_aspect("equal")
        snapshot.set_ylabel("y [m]")
        snapshot.set_title(f"t = {panel.time:.3f} s, {panel.radii.size} particles", fontsize=8)
        image = fraction.imshow(panel.alpha, origin="lower", extent=extent, cmap="Greys",
                                vmin=ALPHA_RANGE[0], vmax=ALPHA_RANGE[1])
        gx, gy = np.meshgrid(panel.arrows.x_centres(), panel.arrows.y_centres())
        fraction.quiver(gx, gy, panel.velocity[..., 0], panel.velocity[..., 1], color="tab:blue",
                        angles="xy", scale_units="xy", scale=v_ref / panel.arrows.pixel_size, width=0.006)
        fraction.set_title(f"solids fraction, particle velocity (longest arrow {v_ref:.2g} m/s)", fontsize=7)
        figure.colorbar(image, ax=fraction, label=f"solids fraction ({ALPHA_RANGE[0]:g}-{ALPHA_RANGE[1]:g})")
        zoomed = [Circle((x, y), r) for (x, y), r in zip(panel.positions[panel.inside, :2],
                                                          panel.radii[panel.inside])]
        collection = PatchCollection(zoomed, cmap="inferno", edgecolor="none")
        collection.set_array(panel.contact_force[panel.inside])
        collection.set_clim(0.0, f_max)
        force.add_collection(collection)
        force.set_facecolor("0.85")
        force.set_title("contact force / weight", fontsize=8)
        figure.colorbar(collection, ax=force, label=f"sum F_n / (m g), scale 0-{f_max:.3g}")
        for ax in (fraction, force):
            ax.set_xlim(zoom.x0, zoom.x1)
            ax.set_ylim(zoom.y0, zoom.y1)
            ax.set_aspect("equal")
    for ax in axes[-1]:
        ax.set_xlabel("x [m]")
    figure.tight_layout()
    _save(figure, path)
    return {"solids_fraction": list(ALPHA_RANGE), "contact_force_over_weight": [0.0, f_max],
            "contact_force_scale": f"0 to the {PRESSURE_PERCENTILE:g}th percentile of the zoomed particles",
            "longest_arrow_m_s": v_ref}


def zoom_times(times: Sequence[float], requested: Sequence[float] | None, figure_time: float | None) -> list[int]:
    """Indices of the dumps to draw: those nearest the requested times, else the figure frame and the next."""
    if not times:
        raise VibrobedError("missing frames: no dumps for the zoom figure")
    values = np.asarray(times, dtype=float)
    if requested:
        return [int(np.argmin(np.abs(values - t))) for t in requested]
    first = int(np.argmin(np.abs(values - figure_time))) if figure_time is not None else 0
    return [first] + ([first + 1] if first + 1 < values.size else [])


# --------------------------------------------------------------------------- #
# Command line: vibrobed mechanism CASE --pressure-field NAME -o DIR
# --------------------------------------------------------------------------- #

def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("mechanism", help="solids pressure below bubbles against the bed at the same height",
                       description="Local solidification below bubbles (Guo, Boyce et al., PNAS 2021, Figs. 5, "
                                   "6D-F): for each bubble, the mean pressure in a band one bubble diameter deep "
                                   "directly below it over the mean at the same heights away from bubbles and "
                                   "their bands; a ratio per frame, its mean and spread, and a figure.")
    p.add_argument("source", type=Path, help="case folder, .series file or VTK folder (OpenFOAM), or LIGGGHTS dumps")
    p.add_argument("--pressure-field", required=True,
                   help="OpenFOAM: the pressure field of the VTK frames; LIGGGHTS: the per-atom stress array "
                        "(e.g. c_stress, or the prefix of c_stress[1..3])")
    p.add_argument("--field", default="alpha.particles",
                   help="solids-fraction field (default alpha.particles; 'voidfraction*' is a gas fraction)")
    p.add_argument("--field-is-gas-fraction", action="store_true", default=None,
                   help="treat --field as a gas fraction (frames hold 1 - value)")
    p.add_argument("--series", type=Path, help="the .series file of the solids fraction when a case has several")
    p.add_argument("--pressure-series", type=Path, help="the .series file of the pressure (default: as --series)")
    p.add_argument("--kind", choices=("auto", "openfoam", "liggghts"), default="auto")
    p.add_argument("--window", type=float, nargs=4, metavar=("X0", "X1", "Y0", "Y1"),
                   help="window [m] (default: the mesh; required for LIGGGHTS dumps)")
    p.add_argument("--pixel-size", type=float, help="pixel size [m] (default 1e-3; required for LIGGGHTS dumps)")
    p.add_argument("--dem-timestep", type=float, help="LIGGGHTS: DEM time step [s]")
    p.add_argument("--slab-thickness", type=float, default=0.01, help="LIGGGHTS: slab thickness [m] (default 0.01)")
    p.add_argument("--radius-field", default="radius", help="LIGGGHTS: per-particle radius field")
    p.add_argument("--contact-force", type=float, metavar="RHO_P",
                   help="LIGGGHTS: measure the mean contact force over weight per bin (paper Fig. 5, from the "
                        "stress array) instead of the pressure; RHO_P = particle density [kg/m3]")
    p.add_argument("--zoom", type=float, nargs=4, metavar=("X0", "X1", "Y0", "Y1"),
                   help="LIGGGHTS: also draw the Fig. 5-form figure (zoom.png) of this region [m]: bed snapshot, "
                        "zoomed solids fraction with particle-velocity arrows, zoomed contact force over weight")
    p.add_argument("--zoom-times", type=float, nargs="+", metavar="T",
                   help="dump times of the zoom figure's rows (default: the figure frame and the next dump)")
    p.add_argument("--zoom-pixel-size", type=float, help="binning cell of the zoomed solids fraction "
                   "(default --pixel-size)")
    p.add_argument("--rho-p", type=float, help="LIGGGHTS: particle density for the zoom figure's contact force "
                   "(default: the --contact-force value)")
    p.add_argument("--velocity-field", default="v", help="LIGGGHTS: per-particle velocity array (default v)")
    p.add_argument("--start", type=float, default=-math.inf, help="first frame time [s]")
    p.add_argument("--end", type=float, default=math.inf, help="last frame time [s]")
    p.add_argument("--spin-up", type=float, default=0.0, help="ignore frames before this time [s] (default 0)")
    p.add_argument("--threshold", type=float, default=0.8, help="gas fraction of a bubble pixel (default 0.8)")
    p.add_argument("--min-diameter-pixels", type=float, default=3.0, help="smallest bubble (default 3 pixels)")
    p.add_argument("--depth", type=float, default=1.0, help="band depth in bubble diameters (default 1)")
    p.add_argument("--unit", default="Pa", help="unit of the measured field in the figure (default Pa)")
    p.add_argument("--figure-time", type=float, metavar="T",
                   help="draw mechanism.png at the frame nearest T [s] (default: the frame with the most bands)")
    p.add_argument("--output", "-o", type=Path, required=True, help="output folder")
    p.add_argument("--overwrite", action="store_true", help="allow writing into a folder that holds results")
    p.set_defaults(handler=cmd_mechanism)
    return p


def _pairs(args: argparse.Namespace) -> tuple[Iterator[tuple[Frame, Frame]], str]:
    from .sources import SourceOptions, _guess_kind, open_source

    if not args.source.exists():
        raise VibrobedError(f"missing frames: {args.source} does not exist")
    kind = args.kind if args.kind != "auto" else _guess_kind(args.source)
    common = dict(window=tuple(args.window) if args.window else None, pixel_size=args.pixel_size,
                  start_time=args.start, end_time=args.end)
    if kind == "liggghts":
        from . import demfields, readers

        if args.window is None or args.pixel_size is None:
            raise VibrobedError("particle dumps need --window X0 X1 Y0 Y1 and --pixel-size (the binning cells)")
        grid = PixelGrid(*args.window, args.pixel_size)
        timed = [t for t in readers.liggghts_timed_files(args.series or args.source, args.dem_timestep)
                 if args.start <= t.time <= args.end]
        if not timed:
            raise VibrobedError(f"missing frames: no dumps of {args.source} in the chosen time range")
        return (demfields.dem_frame_pairs(timed, grid, args.slab_thickness, args.radius_field, args.pressure_field,
                                          args.contact_force),
                f"LIGGGHTS dumps in {args.source}")
    if args.contact_force is not None:
        raise VibrobedError("--contact-force needs LIGGGHTS dumps (--kind liggghts)")
    if kind != "openfoam":
        raise VibrobedError(f"mechanism needs simulation frames (OpenFOAM VTK or LIGGGHTS dumps), not {kind}")
    alpha = open_source(args.source, SourceOptions(kind="openfoam", field=args.field, series=args.series,
                                                   field_is_gas_fraction=args.field_is_gas_fraction, **common))
    pressure = open_source(args.source, SourceOptions(kind="openfoam", field=args.pressure_field,
                                                      series=args.pressure_series or args.series,
                                                      field_is_gas_fraction=False,
                                                      **{**common, "window": (alpha.grid.x0, alpha.grid.x1,
                                                                              alpha.grid.y0, alpha.grid.y1),
                                                         "pixel_size": alpha.grid.pixel_size}))
    return paired(alpha, pressure), f"{alpha.description}; {pressure.description}"


def _zoom_figure(args: argparse.Namespace, path: Path, figure_time: float | None) -> dict:
    from . import readers

    rho_p = args.rho_p if args.rho_p is not None else args.contact_force
    if rho_p is None or not rho_p > 0:
        raise VibrobedError("--zoom needs the particle density: --rho-p RHO_P (or --contact-force RHO_P)")
    x0, x1, y0, y1 = args.zoom
    zoom = PixelGrid(x0, x1, y0, y1, args.zoom_pixel_size or args.pixel_size)
    timed = [t for t in readers.liggghts_timed_files(args.series or args.source, args.dem_timestep)
             if args.start <= t.time <= args.end]
    chosen = [timed[k] for k in zoom_times([t.time for t in timed], args.zoom_times, figure_time)]
    panels = [zoom_panel(item, zoom, args.slab_thickness, rho_p, args.radius_field, args.pressure_field,
                         args.velocity_field) for item in chosen]
    scales = draw_zoom_figure(panels, PixelGrid(*args.window, args.pixel_size), path)
    return {"region": list(args.zoom), "times": [p.time for p in panels], "rho_p": rho_p,
            "zoom_mean_contact_force_over_weight": [float(p.contact_force[p.inside].mean()) if p.inside.any()
                                                    else None for p in panels],
            "colour_scales": scales}


def cmd_mechanism(args: argparse.Namespace) -> int:
    from .report import prepare_output_dir, write_csv, write_json

    settings = MechanismSettings(
        detection=DetectionSettings(gas_threshold=check_threshold(args.threshold),
                                    min_diameter_pixels=args.min_diameter_pixels),
        depth_diameters=args.depth, spin_up=args.spin_up, figure_time=args.figure_time)
    if not args.depth > 0:
        raise VibrobedError(f"--depth must be positive, got {args.depth}")
    if args.zoom is not None and (args.kind == "openfoam" or args.window is None or args.pixel_size is None):
        raise VibrobedError("--zoom draws particle dumps: it needs --kind liggghts, --window and --pixel-size")
    pairs, description = _pairs(args)
    output = prepare_output_dir(args.output, args.overwrite)
    result = measure(pairs, settings)
    summary = {"source": description, "pressure_field": args.pressure_field,
               "quantity": "pressure" if args.contact_force is None else "contact_force_over_weight",
               "settings": {"gas_threshold": args.threshold, "depth_diameters": args.depth,
                            "min_diameter_pixels": args.min_diameter_pixels, "spin_up": args.spin_up},
               **result.summary(), "figures": []}
    write_csv(output / "mechanism.csv", [r.as_dict() for r in result.ratios])
    if result.shown is not None:
        alpha, pressure, found, shown = result.shown
        unit = args.unit if args.contact_force is None else "-, contact force/weight"
        summary["colour_scales"] = draw(alpha, pressure, found, shown, output / "mechanism.png",
                                        args.pressure_field, args.depth, unit)
        summary["figure_time"] = alpha.time
        summary["figures"].append("mechanism.png")
    if args.zoom is not None:
        summary["zoom"] = _zoom_figure(args, output / "zoom.png", summary.get("figure_time"))
        summary["figures"].append("zoom.png")
    write_json(output / "mechanism.json", summary)
    ratio = summary["ratio"]
    if ratio["mean"] is None:
        print(f"mechanism: {summary['frames']} frames, no bubble with a complete band below it")
    else:
        sd = "" if ratio["sd"] is None else f" ± {ratio['sd']:.3g}"
        print(f"mechanism: below-bubble / height-matched {args.pressure_field} = {ratio['mean']:.3g}{sd} "
              f"over {ratio['count']} of {summary['frames']} frames ({summary['bands_per_frame']:.2g} bands/frame)")
    print(f"results in {output}")
    return 0
