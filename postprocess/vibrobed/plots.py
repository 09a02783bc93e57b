"""vibroBed: figures of the analyses (matplotlib, Agg canvas, no pyplot state).

- snapshot strip with detected bubbles outlined and the analysis window drawn
- bed surface and its sloshing modes against time
  (the paper's Fig. 2B);
- r(t) for lags 2T and T, and the fluctuation r beside it;
- r against a swept parameter (Fig. 3);
- r against the lag of several runs (how long a bed remembers its pattern: vibrated against free);
- frictional pressure curves P_f(alpha) from ``frictionalCurves`` CSV files (Fig. 6G);
- bubble-size histogram.

Each function writes a PNG; the callers write the matching JSON/CSV summary.

License: GPL-3.0-or-later
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .bubbles import Detections
from .errors import VibrobedError
from .frames import GREY_LEVEL, Frame, Window
from .pattern import search_reach

FRICTIONAL_COLUMNS = ("alpha", "Pc", "Pf", "PfPrime", "nuf", "muf")
LEGEND_INSIDE_MAX = 9  # legend entries drawn inside the axes of r(t); more go beside them
LEGEND_ROWS = 16  # entries per legend column beside the axes
LATERAL_MAX_LAGS = 4  # r(t) figures draw the lateral r up to this many lags


def _figure(width: float, height: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height), dpi=120)
    FigureCanvasAgg(figure)
    return figure


def _as_floats(values: Sequence[float | None]) -> np.ndarray:
    """Values as floats, NaN where undefined (None): matplotlib leaves gaps there."""
    return np.asarray([np.nan if value is None else value for value in values], dtype=float)


def _save(figure, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path)
    return path


def snapshot_strip(snapshots: Sequence[tuple[Frame, Detections]], path: Path, title: str = "",
                   window: Window | None = None) -> Path:
    """Frames side by side, bubbles outlined in red, times above (paper Fig. 2B).

    The frames are whole; the detections (their label images) are on ``window``'s
    grid when given, and the window is drawn as a dashed blue rectangle.
    """
    from matplotlib.patches import Rectangle

    if not snapshots:
        raise VibrobedError("no frames to draw in the snapshot strip")
    grid = snapshots[0][0].grid
    labels_grid = grid if window is None else window.grid
    aspect = (grid.y1 - grid.y0) / (grid.x1 - grid.x0)
    n = len(snapshots)
    figure = _figure(1.6 * n + 0.8, 1.6 * aspect + 0.9)
    axes = figure.subplots(1, n, squeeze=False)[0]
    extent = (grid.x0, grid.x1, grid.y0, grid.y1)
    for ax, (frame, found) in zip(axes, snapshots):
        is_grey = frame.quantity == GREY_LEVEL
        ax.imshow(frame.data, origin="lower", extent=extent, cmap="gray" if is_grey else "Greys",
                  vmin=None if is_grey else 0.0, vmax=None if is_grey else 0.65)
        if found.labels is not None and found.labels.shape != labels_grid.shape:
            raise VibrobedError(f"bubble labels of shape {found.labels.shape} do not match the window "
                                f"{labels_grid.shape} (pass the window the bubbles were detected in)")
        if found.labels is not None and found.labels.any():
            ax.contour(labels_grid.x_centres(), labels_grid.y_centres(), (found.labels > 0).astype(float),
                       levels=[0.5], colors="red", linewidths=0.8)
        if window is not None and not window.is_whole:
            w = window.grid
            ax.add_patch(Rectangle((w.x0, w.y0), w.x1 - w.x0, w.y1 - w.y0, fill=False, edgecolor="tab:blue",
                                   linestyle="--", linewidth=1.0))
        ax.set_title(f"t = {frame.time:.3f} s\n{len(found)} bubbles", fontsize=7)
        ax.set_xticks([])
        ax.set_yticks([])
    if title:
        figure.suptitle(title, fontsize=8)
    figure.tight_layout()
    return _save(figure, path)


def correlation_series(rows: Sequence[dict[str, float]], path: Path, spin_up: float = 0.0, title: str = "") -> Path:
    """r(t) for every lag column (r_2T, r_1T, ...), the fluctuation r (rf_2T, ..., dashed in
    the same colour) and, for up to LATERAL_MAX_LAGS lags, the lateral r (rl_2T, ..., dotted),
    spin-up shaded; undefined pairs leave gaps."""
    if not rows:
        raise VibrobedError("no correlation pairs to plot (is the run shorter than the lag?)")
    figure = _figure(6.0, 3.2)
    ax = figure.subplots()
    t = np.array([row["t"] for row in rows])
    colours: dict[str, str] = {}
    for index, label in enumerate(key for key in rows[0] if key.startswith("r_")):
        colours[label[2:]] = f"C{index}"
        ax.plot(t, [row[label] for row in rows], lw=1, color=f"C{index}", label=f"r({label[2:]})")
    for label in [key for key in rows[0] if key.startswith("rf_")]:
        ax.plot(t, [row[label] for row in rows], lw=1, ls="--", color=colours.get(label[3:], "k"),
                label=f"fluctuation r({label[3:]})")
    lateral = [key for key in rows[0] if key.startswith("rl_")]
    for label in lateral if len(lateral) <= LATERAL_MAX_LAGS else []:  # a many-lag scan: in the CSV only
        ax.plot(t, [row[label] for row in rows], lw=1, ls=":", color=colours.get(label[3:], "k"),
                label=f"lateral r({label[3:]})")
    if spin_up > t.min():
        ax.axvspan(t.min(), spin_up, color="0.9", label="spin-up")
    ax.set_xlabel("t [s] (earlier frame)")
    ax.set_ylabel("Pearson r")
    values = np.array([[v for k, v in row.items() if k != "t"] for row in rows], dtype=float)
    lowest = float(np.nanmin(values)) if np.isfinite(values).any() else 0.0
    ax.set_ylim(min(-0.2, lowest - 0.05), 1.05)
    entries = len(ax.get_legend_handles_labels()[0])
    if entries > LEGEND_INSIDE_MAX:
        # A scan over many lags: the legend goes beside the axes, in columns, the figure widened.
        columns = -(-entries // LEGEND_ROWS)
        figure.set_size_inches(6.0 + 1.7 * columns, 3.2)
        ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0), ncol=columns)
    else:
        ax.legend(fontsize=7)
    ax.set_title(title, fontsize=8)
    figure.tight_layout()
    return _save(figure, path)


def surface_series(times: Sequence[float], surfaces: Sequence[float], modes: dict[str, Sequence[float]],
                   path: Path, spin_up: float = 0.0, window_top: float | None = None, title: str = "") -> Path:
    """Bed surface height and the amplitudes of the surface's sloshing modes (``modes``: label ->
    series, a_n of cos(n pi x / W)) against time, in mm; the bed window's top dashed, the spin-up
    shaded.  A sloshing bed shows a mode whose amplitude changes sign every period."""
    t = np.asarray(times, dtype=float)
    figure = _figure(6.0, 3.2)
    ax = figure.subplots()
    ax.plot(t, 1e3 * np.asarray(surfaces, dtype=float), lw=1, color="C0", label="bed surface")
    for index, (label, series) in enumerate(modes.items()):
        ax.plot(t, 1e3 * np.asarray(series, dtype=float), lw=1, color=f"C{index + 3}",
                label=f"{label}, mode cos({label[1:]} pi x/W)")
    if window_top is not None:
        ax.axhline(1e3 * window_top, color="C0", ls="--", lw=0.8, label="bed window top")
    ax.axhline(0.0, color="0.5", lw=0.5)
    if t.size and spin_up > t.min():
        ax.axvspan(t.min(), spin_up, color="0.9", label="spin-up")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("height [mm]")
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=8)
    figure.tight_layout()
    return _save(figure, path)


def sweep(parameter: Sequence[float], series: dict[str, tuple[Sequence[float], Sequence[float | None]]],
          path: Path, parameter_label: str) -> Path:
    """Mean r (± sd) of each lag against a swept parameter (paper Fig. 3); ``series``
    maps a label such as ``r(2T)`` to its (means, sds) in the order of ``parameter``."""
    order = np.argsort(parameter)
    x = np.asarray(parameter, dtype=float)[order]
    figure = _figure(4.5, 3.2)
    ax = figure.subplots()
    low = 0.0
    for label, (r_mean, r_sd) in series.items():
        y = np.asarray(r_mean, dtype=float)[order]
        err = _as_floats(r_sd)[order]
        ax.errorbar(x, y, yerr=np.nan_to_num(err), marker="o", capsize=3, label=label)
        low = min(low, float(np.nanmin(y - np.nan_to_num(err))))
    ax.axhline(0.0, color="0.6", linewidth=0.6)
    ax.set_xlabel(parameter_label)
    ax.set_ylabel("correlation coefficient r")
    ax.set_ylim(min(0.0, np.floor(low * 10) / 10), 1.05)
    ax.legend(fontsize=7)
    figure.tight_layout()
    return _save(figure, path)


def lag_scan(runs: dict[str, dict[str, Sequence[float]]], path: Path) -> Path:
    """Mean r (± sd, shaded) and the fluctuation r (dashed) against the lag in periods, one
    colour per run; ``runs`` maps a label to its ``lags`` [T], ``r_mean``, ``r_sd`` and
    ``rf_mean`` (None where a lag had no defined pair)."""
    figure = _figure(5.5, 3.4)
    ax = figure.subplots()
    for index, (label, run) in enumerate(runs.items()):
        lags, mean, sd, fluctuation = (_as_floats(run[key]) for key in ("lags", "r_mean", "r_sd", "rf_mean"))
        colour = f"C{index}"
        ax.plot(lags, mean, marker="o", ms=3, color=colour, label=f"{label}: r")
        ax.fill_between(lags, mean - np.nan_to_num(sd), mean + np.nan_to_num(sd), color=colour, alpha=0.15)
        ax.plot(lags, fluctuation, ls="--", color=colour, label=f"{label}: fluctuation r")
    ax.axhline(0.0, color="0.6", linewidth=0.6)
    ax.set_xlabel("lag [periods T = 1/f of each run's forcing or frame clock]")
    ax.set_ylabel("Pearson r")
    ax.set_ylim(-0.5, 1.05)
    ax.legend(fontsize=7)
    figure.tight_layout()
    return _save(figure, path)


def read_frictional_csv(path: Path) -> tuple[dict[str, str], dict[str, np.ndarray]]:
    """Metadata (``# key: value`` lines) and columns of a ``frictionalCurves`` CSV file."""
    path = Path(path)
    metadata: dict[str, str] = {}
    try:
        lines = path.read_text().splitlines()
    except OSError as error:
        raise VibrobedError(f"cannot read {path}: {error.strerror}") from None
    body = []
    for line in lines:
        if line.startswith("#"):
            key, _, value = line[1:].partition(":")
            if value:
                metadata[key.strip()] = value.strip()
        elif line.strip():
            body.append(line)
    if not body:
        raise VibrobedError(f"{path} has no header row")
    header = [name.strip() for name in body[0].split(",")]
    missing = [name for name in FRICTIONAL_COLUMNS if name not in header]
    if missing:
        raise VibrobedError(f"{path}: header lacks column(s) {', '.join(missing)} (expected {','.join(FRICTIONAL_COLUMNS)})")
    try:
        values = np.array([[float(v) for v in line.split(",")] for line in body[1:]], dtype=float)
    except ValueError as error:
        raise VibrobedError(f"{path}: non-numeric value ({error})") from None
    if values.size == 0 or values.shape[1] != len(header):
        raise VibrobedError(f"{path}: no data rows, or rows with a column count different from the header")
    return metadata, {name: values[:, i] for i, name in enumerate(header)}


def frictional_curves(paths: Sequence[Path], path: Path) -> tuple[Path, list[dict]]:
    """P_f against alpha for each CSV (log y-axis, as the paper's Fig. 6G)."""
    figure = _figure(5.0, 3.6)
    ax = figure.subplots()
    described = []
    for csv_path in paths:
        metadata, columns = read_frictional_csv(csv_path)
        positive = columns["Pf"] > 0
        label = metadata.get("model", Path(csv_path).stem)
        if "gammaDot" in metadata:
            label += f" (gammaDot {metadata['gammaDot']})"
        if positive.any():
            ax.semilogy(columns["alpha"][positive], columns["Pf"][positive], lw=1.2, label=label)
        described.append({
            "file": str(csv_path),
            "metadata": metadata,
            "alpha_range": [float(columns["alpha"].min()), float(columns["alpha"].max())],
            "Pf_max": float(columns["Pf"].max()),
            "alpha_where_Pf_exceeds_1Pa": (float(columns["alpha"][columns["Pf"] > 1.0].min())
                                          if (columns["Pf"] > 1.0).any() else None),
        })
    ax.set_xlabel(r"solids fraction $\alpha_s$")
    ax.set_ylabel(r"frictional pressure $P_f$ [Pa]")
    ax.legend(fontsize=7)
    figure.tight_layout()
    return _save(figure, path), described


def bubble_size_histogram(edges: Sequence[float], counts: Sequence[int], path: Path, title: str = "") -> Path:
    edges = np.asarray(edges, dtype=float)
    counts = np.asarray(counts, dtype=float)
    used = np.flatnonzero(counts)
    figure = _figure(4.5, 3.2)
    ax = figure.subplots()
    if used.size:
        last = used[-1] + 2
        ax.bar(1000 * edges[:-1][:last], counts[:last], width=1000 * np.diff(edges)[:last], align="edge")
    ax.set_xlabel(r"$D_b$ [mm]")
    ax.set_ylabel("bubbles (all frames)")
    ax.set_title(title, fontsize=8)
    figure.tight_layout()
    return _save(figure, path)


def pattern_map(mean: np.ndarray, pixel_size: float, spacing: dict, path: Path, title: str = "") -> Path:
    """The mean autocorrelation map of the frames (vibrobed.pattern) over lateral offset dx and
    height offset dy, both signs (the map is point-symmetric), with the same-row and nearest-row
    peaks marked: a triangular lattice shows its neighbours at (+-lambda_H, 0) and
    (+-lambda_H / 2, +-lambda_V), chaos only the central peak.  Drawn over the offsets the
    measure searches (pattern.search_reach): the noise of the far offsets would pass for peaks."""
    centre = (mean.shape[1] - 1) // 2
    reach_x, reach_y = search_reach(mean.shape)
    mean = mean[:reach_y, centre - reach_x:centre + reach_x + 1]
    full = np.concatenate([mean[:0:-1, ::-1], mean], axis=0)  # dy from -(reach_y-1) to reach_y-1
    half_x, half_y = 1000 * reach_x * pixel_size, 1000 * (reach_y - 1) * pixel_size
    figure = _figure(5.6, 4.0)
    ax = figure.subplots()
    image = ax.imshow(full, origin="lower", cmap="RdBu_r", vmin=-1.0, vmax=1.0, interpolation="nearest",
                      extent=(-half_x, half_x, -half_y, half_y))
    figure.colorbar(image, ax=ax, label="autocorrelation of the row deviation")
    marks = []
    if spacing.get("lambda_h") is not None:
        h = 1000 * spacing["lambda_h"]
        marks.append(([-h, h], [0.0, 0.0], f"same row: $\\lambda_H$ = {h:.0f} mm"))
    if spacing.get("lambda_v") is not None:
        v = 1000 * spacing["lambda_v"]
        dx = (spacing.get("row_shift") or 0.0) * (1000 * spacing["lambda_h"] if spacing.get("lambda_h") else 0.0)
        shift = "" if spacing.get("row_shift") is None else f", shift {spacing['row_shift']:.2f} $\\lambda_H$"
        marks.append(([-dx, dx, -dx, dx], [v, v, -v, -v], f"nearest row: $\\lambda_V$ = {v:.0f} mm{shift}"))
    for (xs, ys, label), marker in zip(marks, ("o", "s")):
        ax.plot(xs, ys, marker, mfc="none", mec="k", ms=9, mew=1.4, ls="none", label=label)
    if marks:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=7, frameon=False)
    else:
        ax.text(0.02, 0.97, "no side peak: no lattice", transform=ax.transAxes, va="top", fontsize=8)
    ax.set_xlabel("lateral offset dx [mm]")
    ax.set_ylabel("height offset dy [mm]")
    ax.set_title(title, fontsize=8)
    figure.tight_layout()
    return _save(figure, path)


def row_birth(summary: dict, path: Path, title: str = "") -> Path:
    """The base packing against the gas above it (vibrobed.rowbirth): pooled r against height
    over all frames (left), and against height and the phase of the vibration period (right);
    r > 0 where the base is denser below the bubbles at that height than between them."""
    height = 1000 * np.asarray(summary["height"], dtype=float)
    figure = _figure(7.2, 4.2)
    left, right = figure.subplots(1, 2, sharey=True, gridspec_kw={"width_ratios": [1, 2]})
    left.plot(_as_floats(summary["r"]), height, "k-")
    left.axvline(0.0, color="0.5", lw=0.8)
    for ax in (left, right):
        ax.axhspan(1000 * summary["base_band"][0], 1000 * summary["base_band"][1], color="tab:orange", alpha=0.25,
                   lw=0)
    left.set_xlim(-1.05, 1.05)
    left.set_xlabel("r(base solids, gas at y)")
    left.set_ylabel("height y in the window [mm]")
    left.text(0.03, 0.99, "base band shaded", transform=left.transAxes, va="top", fontsize=7)
    phases = summary["by_phase"]
    bins = len(phases["phase"])
    grid = np.array([_as_floats(column) for column in phases["r"]]).T  # (heights, phases)
    image = right.imshow(grid, origin="lower", aspect="auto", cmap="RdBu_r", vmin=-1.0, vmax=1.0,
                         interpolation="nearest", extent=(0.0, 1.0, height[0] - 0.5 * (height[1] - height[0]),
                                                          height[-1] + 0.5 * (height[1] - height[0])))
    figure.colorbar(image, ax=right, label="pooled r: > 0 denser below the bubbles at y")
    right.set_xlabel(f"phase of the vibration period, t mod T over T ({bins} bins)")
    said = ", ".join(f"{n}" for n in phases["frames"])
    right.set_title(f"frames per bin: {said}", fontsize=7)
    figure.suptitle(f"{title}: base packing against the bubbles above".strip(": "), fontsize=8)
    figure.tight_layout()
    return _save(figure, path)


#: the row-passage figure shows at most this many periods (from the first frame after the spin-up)
PASSAGE_PERIODS_SHOWN = 6


def row_passage(times: np.ndarray, heights: np.ndarray, shares: np.ndarray, summary: dict, path: Path,
                period: float | None = None, title: str = "") -> Path:
    """The void share of every pixel row against time and height (vibrobed.rowpassage): each
    passing row is a stripe rising with the rows' phase speed; the band the measure uses and,
    when there is a spacing, a line of that phase speed once every passage period."""
    times, heights, shares = np.asarray(times), 1000 * np.asarray(heights), np.asarray(shares)
    if period:
        shown = times <= times[0] + PASSAGE_PERIODS_SHOWN * period + 1e-9
        times, shares = times[shown], shares[shown]
    figure = _figure(7.2, 3.6)
    ax = figure.subplots()
    image = ax.pcolormesh(times, heights, shares.T, shading="nearest", cmap="magma", vmin=0.0,
                          vmax=max(float(shares.max()), 1e-9))
    figure.colorbar(image, ax=ax, label=f"void share (gas fraction > {summary['gas_threshold']:g})")
    if summary.get("band"):
        for y in summary["band"]:
            ax.axhline(1000 * y, color="c", lw=0.8, ls="--")
    if period:
        for k in np.arange(np.ceil(times[0] / period), times[-1] / period + 1e-9):
            ax.axvline(k * period, color="0.6", lw=0.5)
    if summary.get("lambda_v") is not None:
        low, high = summary["band"]
        rise = (high - low) / summary["phase_speed"]
        # a line of the fitted phase speed through the band once every passage period, laid on the
        # stripes: the offset whose lines cross the most void share
        along = np.linspace(0.0, 1.0, 20)

        def crossed(offset: float) -> float:
            starts = np.arange(times[0] + offset, times[-1] - rise, summary["period"])
            t = (starts[:, None] + rise * along[None, :]).ravel()
            y = np.broadcast_to(1000 * (low + (high - low) * along), (starts.size, along.size)).ravel()
            frame = np.clip(np.searchsorted(times, t), 0, times.size - 1)
            row = np.clip(np.searchsorted(heights, y), 0, heights.size - 1)
            return float(shares[frame, row].sum())

        offsets = np.linspace(0.0, summary["period"], 40, endpoint=False)
        best = offsets[int(np.argmax([crossed(offset) for offset in offsets]))]
        for start in np.arange(times[0] + best, times[-1] - rise, summary["period"]):
            ax.plot([start, start + rise], [1000 * low, 1000 * high], color="w", lw=0.8, ls=":")
        said = (f"a row every {summary['period']:.3f} s, rising at {summary['phase_speed']:.2f} m/s: "
                f"lambda_V = {summary['lambda_v'] * 1000:.0f} mm (dotted: that speed)")
    else:
        said = f"no spacing: {summary.get('why')}"
    ax.set_title(said, fontsize=7)
    ax.set_xlabel("t [s]" + (" (grey lines: periods)" if period else ""))
    ax.set_ylabel("height y in the window [mm]")
    figure.suptitle(f"{title}: rows' passage (band dashed)".strip(": "), fontsize=8)
    figure.tight_layout()
    return _save(figure, path)
