"""vibroBed: structure maps over (f, A) and structure against height (scale-up).

Map (the form of Fig. 3 of Guo, Boyce et al., PNAS 2021): every analysed case
of a sweep is a marker at its (f, A); colour = mean r(2T) after spin-up; shape
= rows or no rows by the criterion

    rows  <=>  r(2T) - r(T) >= 0.3  and  mean bubbles per row >= 2

(a triangular lattice repeats every 2T but not every T, and has several
bubbles side by side: r(2T) alone also reads high for a bed that barely moves
or pulses in horizontal bands); each marker is annotated with its bubbles per
row.  The resonance model is drawn as lines: f_r* (Eq. 1 with h = h0) and
f_r,c* (Eq. 2 with h_1 = h_1,c* = C2 D_b), D_b from ``--db`` or the Table 1
row nearest to the case's particles.

Scale-up (the form of Figs. 2D and 4B): r(2T) and r(T) in horizontal bands of
the bed window against height above the distributor, one line per case
(different widths and bed heights).  ``banded_correlation`` reuses the
analysis' bed window (first pass: bed surfaces, time-mean field) and one
``PeriodicCorrelator`` per band.

A sweep folder holds one folder per case (``vibrobed-case sweep``), each with
``vibrobed-case.json`` (parameters) and ``analysis/summary.json`` (``vibrobed
analyse``).  f, A, h0 and the width come from the former, or from the
summary's recorded parameters (``--param``) for folders not made by the
generator.  The CSV table of a sweep is accepted too (``read_table``): its rows
give f, A (or Gamma), the generator's f_r* and the flattened summary columns,
and a row's case folder, when it sits next to the table, is read instead.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from . import theory
from .errors import VibrobedError
from .frames import Frame
from .readers import read_json
from .report import SUMMARY_NAME, load_summary

#: The rows criterion.
MIN_CONTRAST = 0.3  # r(2T) - r(T)
MIN_BUBBLES_PER_ROW = 2.0


@dataclass(frozen=True)
class MapPoint:
    case: str
    path: Path
    frequency: float
    amplitude: float | None
    h0: float | None
    width: float | None
    d_p: float | None
    rho_p: float | None
    eps_s: float
    r_2T: float | None
    r_1T: float | None
    bubbles_per_row: float | None
    lambda_H: float | None
    D_b: float | None
    f_r_star: float | None = None  # Eq. 1 as the sweep table recorded it (when h0 is not known)
    sloshing: bool = False  # the surface sloshes at f/2 (the analysis's sloshing.detected): never rows

    @property
    def contrast(self) -> float | None:
        return None if self.r_2T is None or self.r_1T is None else self.r_2T - self.r_1T

    @property
    def rows(self) -> bool:
        return not self.sloshing and has_rows(self.r_2T, self.r_1T, self.bubbles_per_row)

    def as_dict(self) -> dict:
        return {"case": self.case, "path": str(self.path), "frequency": self.frequency, "amplitude": self.amplitude,
                "h0": self.h0, "width": self.width, "d_p": self.d_p, "rho_p": self.rho_p, "eps_s": self.eps_s,
                "r_2T": self.r_2T, "r_1T": self.r_1T, "contrast": self.contrast,
                "bubbles_per_row": self.bubbles_per_row, "lambda_H": self.lambda_H, "D_b": self.D_b,
                "rows": self.rows}


def has_rows(r_2t: float | None, r_1t: float | None, bubbles_per_row: float | None,
             min_contrast: float = MIN_CONTRAST, min_per_row: float = MIN_BUBBLES_PER_ROW) -> bool:
    """The rows criterion (see the module text); unknown values mean no rows."""
    if r_2t is None or r_1t is None or bubbles_per_row is None:
        return False
    return (r_2t - r_1t) >= min_contrast and bubbles_per_row >= min_per_row


def _mean(stat: dict | None) -> float | None:
    return None if not stat else stat.get("mean")


def _dig(content: dict, *keys):
    for key in keys:
        if not isinstance(content, dict):
            return None
        content = content.get(key)
    return content


def read_point(case_dir: Path) -> MapPoint:
    """One map point from a case folder (``vibrobed-case.json`` + ``analysis/summary.json``)."""
    case_dir = Path(case_dir)
    summary = load_summary(case_dir / "analysis" / SUMMARY_NAME)
    generated: dict = {}
    description = case_dir / "vibrobed-case.json"
    if description.exists():
        generated = read_json(description, "case description").get("parameters", {})
    recorded = summary.get("parameters") or {}

    def value(section: str, key: str, *aliases: str) -> float | None:
        found = _dig(generated, section, key)
        for name in (key, *aliases):
            if found is None:
                found = recorded.get(name)
        return None if found is None else float(found)

    frequency = value("vibration", "frequency")
    if frequency is None or not frequency > 0:
        raise VibrobedError(f"{case_dir}: no vibration frequency in vibrobed-case.json or the summary's parameters")
    r = _dig(summary, "correlation", "r") or {}
    bubbles = summary.get("bubbles") or {}
    eps = value("particles", "epsilon_s", "eps_s")
    return MapPoint(
        case=case_dir.name, path=case_dir, frequency=frequency, amplitude=value("vibration", "amplitude"),
        h0=value("bed", "h0"), width=value("bed", "width"), d_p=value("particles", "d_p"),
        rho_p=value("particles", "rho_p"), eps_s=theory.EPS_S_MEASURED if eps is None else eps,
        r_2T=_mean(r.get("2T")), r_1T=_mean(r.get("1T")), bubbles_per_row=_mean(bubbles.get("bubbles_per_row")),
        lambda_H=_mean(bubbles.get("lambda_H")), D_b=_mean(bubbles.get("D_b")),
        sloshing=bool(_dig(summary, "sloshing", "detected")))


def _number(text: str | None) -> float | None:
    if text is None or text.strip() == "":
        return None
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def read_table(table: Path) -> list[MapPoint]:
    """Map points from the CSV table of ``vibrobed-case sweep``.

    A row whose case folder (next to the table, or in the folder named like the
    table) holds ``analysis/summary.json`` is read from there (all parameters);
    otherwise from the row: f = ``vibration.frequency`` (or the analysis'
    ``parameters.frequency``), A = ``vibration.amplitude`` (or Gamma g/(2 pi f)^2),
    h0, width and particles if they were varied, the generator's ``f_r_star``,
    and the flattened summary columns ``correlation.r.2T.mean`` etc.
    """
    import csv

    table = Path(table)
    try:
        with open(table, newline="") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as error:
        raise VibrobedError(f"cannot read sweep table {table}: {error.strerror}") from None
    if not rows or "case" not in rows[0]:
        raise VibrobedError(f"{table} is not a sweep table (no 'case' column)")
    points = []
    for row in rows:
        folder = next((d for d in (table.parent / table.stem / row["case"], table.parent / row["case"])
                       if (d / "analysis" / SUMMARY_NAME).exists()), None)
        if folder is not None:
            points.append(read_point(folder))
            continue
        if _number(row.get("correlation.r.2T.mean")) is None:
            continue  # not analysed (failed or not run)

        def get(*names: str) -> float | None:
            return next((v for v in (_number(row.get(n)) for n in names) if v is not None), None)

        frequency = get("vibration.frequency", "parameters.frequency")
        if frequency is None or not frequency > 0:
            raise VibrobedError(f"{table}: case {row['case']} has no vibration frequency")
        amplitude = get("vibration.amplitude")
        gamma = get("Gamma")
        if amplitude is None and gamma is not None:
            amplitude = gamma * theory.GRAVITY / (2.0 * math.pi * frequency) ** 2
        eps = get("particles.epsilon_s", "parameters.eps_s")
        points.append(MapPoint(
            case=row["case"], path=table, frequency=frequency, amplitude=amplitude, h0=get("bed.h0"),
            width=get("bed.width"), d_p=get("particles.d_p"), rho_p=get("particles.rho_p"),
            eps_s=theory.EPS_S_MEASURED if eps is None else eps, r_2T=get("correlation.r.2T.mean"),
            r_1T=get("correlation.r.1T.mean"), bubbles_per_row=get("bubbles.bubbles_per_row.mean"),
            lambda_H=get("bubbles.lambda_H.mean"), D_b=get("bubbles.D_b.mean"), f_r_star=get("f_r_star"),
            sloshing=row.get("sloshing.detected") == "True"))
    if not points:
        raise VibrobedError(f"{table}: no analysed case")
    return points


def case_folders(paths: list[Path]) -> list[Path]:
    """Case folders (with analysis/summary.json) among ``paths`` and their sub-folders, sorted."""
    found: list[Path] = []
    for path in paths:
        path = Path(path)
        if not path.is_dir():
            raise VibrobedError(f"{path} is not a folder")
        if (path / "analysis" / SUMMARY_NAME).exists():
            found.append(path)
            continue
        found += sorted(p for p in path.iterdir() if (p / "analysis" / SUMMARY_NAME).exists())
    if not found:
        raise VibrobedError(f"no analysed case (<case>/analysis/{SUMMARY_NAME}) in {', '.join(map(str, paths))}")
    return found


def model_lines(points: list[MapPoint], d_b: float | None = None) -> list[dict]:
    """f_r* (Eq. 1, h0) and f_r,c* (Eq. 2, h_1,c*) for each distinct bed and particle set of the points.

    D_b: ``d_b``, else the Table 1 row of the particles, else the mean measured D_b of the runs.
    Without h0 (a sweep table that did not vary it) f_r* is the table's recorded value.
    """
    from .design import table1_bubble_diameter

    measured = [p.D_b for p in points if p.D_b is not None]
    lines, seen = [], set()
    for p in points:
        if p.h0 is None and p.f_r_star is None:
            continue
        key = (p.h0, p.f_r_star if p.h0 is None else None, p.d_p, p.rho_p, p.eps_s)
        if key in seen:
            continue
        seen.add(key)
        if d_b is not None:
            diameter, basis = d_b, "--db"
        elif p.d_p is not None and p.rho_p is not None:
            diameter, basis = table1_bubble_diameter(p.d_p, p.rho_p)
        elif measured:
            diameter, basis = float(np.mean(measured)), f"mean measured D_b of the {len(measured)} runs"
        else:
            diameter, basis = None, ""
        f_r = float(theory.resonant_frequency(p.h0, p.eps_s)) if p.h0 is not None else p.f_r_star
        entry = {"h0": p.h0, "eps_s": p.eps_s, "f_r_star": f_r,
                 "f_r_star_basis": "Eq. 1 with h0" if p.h0 is not None else "the sweep table's f_r_star",
                 "D_b": diameter, "D_b_basis": basis}
        if diameter is not None:
            h1c = float(theory.critical_height(diameter, p.eps_s))
            entry.update(h_1c_star=h1c, f_rc_star=float(theory.resonant_frequency(h1c, p.eps_s)))
        lines.append(entry)
    return lines


def draw_map(points: list[MapPoint], lines: list[dict], path: Path, title: str = "") -> Path:
    """Markers at (f, A): colour r(2T), circle = rows, cross = no rows, bubbles per row written beside."""
    from .plots import _as_floats, _figure, _save

    figure = _figure(6.0, 4.2)
    ax = figure.subplots()
    f = np.array([p.frequency for p in points])
    a = np.array([np.nan if p.amplitude is None else 1000 * p.amplitude for p in points])
    if np.isnan(a).all():
        a = np.zeros_like(f)
    r = _as_floats([p.r_2T for p in points])
    rows = np.array([p.rows for p in points])
    scatter = None
    for mask, marker, label in ((rows, "o", "rows"), (~rows, "X", "no rows")):
        if mask.any():
            scatter = ax.scatter(f[mask], a[mask], c=r[mask], cmap="viridis", vmin=0.0, vmax=1.0, marker=marker,
                                 s=90, edgecolors="k", linewidths=0.6, label=label, plotnonfinite=True)
    for p, x, y in zip(points, f, a):
        text = "-" if p.bubbles_per_row is None else f"{p.bubbles_per_row:.1f}"
        ax.annotate(text, (x, y), textcoords="offset points", xytext=(7, 6), fontsize=7)
    styles = iter(["-", "--", ":", "-."] * 4)
    for line in lines:
        style = next(styles)
        where = "sweep table" if line["h0"] is None else f"h0 = {1000 * line['h0']:g} mm"
        ax.axvline(line["f_r_star"], color="tab:red", ls=style, lw=1, label=f"f_r* Eq. 1, {where}")
        if line.get("f_rc_star") is not None:
            ax.axvline(line["f_rc_star"], color="tab:blue", ls=style, lw=1,
                       label=f"f_r,c* Eq. 2, h_1,c* = {1000 * line['h_1c_star']:.0f} mm")
    if scatter is not None:
        figure.colorbar(scatter, ax=ax, label="r(2T) (scale 0-1)")
    ax.set_xlabel("vibration frequency f [Hz]")
    ax.set_ylabel("vibration amplitude A [mm]")
    ax.legend(fontsize=6, loc="best")
    ax.set_title(title or f"rows: r(2T) - r(T) >= {MIN_CONTRAST:g} and >= {MIN_BUBBLES_PER_ROW:g} bubbles/row; "
                          "numbers: bubbles per row", fontsize=7)
    figure.tight_layout()
    return _save(figure, path)


# --------------------------------------------------------------------------- #
# Structure against height: r per horizontal band of the bed window
# --------------------------------------------------------------------------- #

def band_edges(rows: int, band_rows: int) -> list[tuple[int, int]]:
    """Consecutive bands of ``band_rows`` rows from the bottom of a window of ``rows`` rows (a shorter
    last band is merged into the one below it)."""
    if band_rows < 1 or rows < 1:
        raise VibrobedError(f"bands need at least one row (window {rows} rows, band {band_rows})")
    edges = [(k, min(k + band_rows, rows)) for k in range(0, rows, band_rows)]
    if len(edges) > 1 and edges[-1][1] - edges[-1][0] < band_rows:
        last = edges.pop()
        edges[-1] = (edges[-1][0], last[1])
    return edges


def banded_correlation(source, frequency: float, band_height: float, spin_up: float = 0.0,
                       lags_in_periods: tuple[float, ...] = (2.0, 1.0), settings=None) -> dict:
    """Mean r at each lag per horizontal band of the analysis' bed window.

    ``source`` is a FrameSource; ``settings`` an AnalysisSettings (window mode
    and margins; frequency and spin-up are set here).  Heights are band centres
    above the bottom of the frames (the distributor).
    """
    from .analysis import AnalysisSettings, choose_window, first_pass
    from .correlation import PeriodicCorrelator

    if not frequency > 0:
        raise VibrobedError(f"the vibration frequency must be positive, got {frequency}")
    if not band_height > 0:
        raise VibrobedError(f"the band height must be positive, got {band_height}")
    settings = replace(settings or AnalysisSettings(), frequency=frequency, spin_up=spin_up, correlate=True,
                       bubbles=False, progress=False, lags_in_periods=lags_in_periods)
    first = first_pass(source, settings)
    window = choose_window(source, settings, first)
    (r0, r1), (c0, c1) = window.rows, window.columns
    pixel = source.grid.pixel_size
    bands = band_edges(r1 - r0, max(1, int(round(band_height / pixel))))
    correlators = []
    for a, b in bands:
        mean = first.time_mean[r0 + a:r0 + b, c0:c1]
        correlators.append(PeriodicCorrelator(1.0 / frequency, lags_in_periods, settings.interpolate,
                                              settings.time_tolerance, mean, settings.variance_floor))
    for frame in source:
        if not settings.start_time <= frame.time <= settings.end_time:
            continue
        for (a, b), correlator in zip(bands, correlators):
            sub_grid = window.grid.crop((a, b), (0, c1 - c0))
            correlator.push(Frame(frame.data[r0 + a:r0 + b, c0:c1], frame.time, sub_grid, frame.quantity,
                                  frame.source))
    result = []
    for (a, b), correlator in zip(bands, correlators):
        summary = correlator.summary(spin_up)
        y0, y1 = window.grid.y0 + a * pixel, window.grid.y0 + b * pixel
        r = {label: stat["mean"] for label, stat in summary["r"].items()}
        contrast = None if r.get("2T") is None or r.get("1T") is None else r["2T"] - r["1T"]
        result.append({"y0": y0, "y1": y1, "height": 0.5 * (y0 + y1) - source.grid.y0,
                       "r_2T": r.get("2T"), "r_1T": r.get("1T"), "contrast": contrast,
                       "pairs": summary["r"][next(iter(summary["r"]))]["count"],
                       "r_fluctuation_2T": _dig(summary, "r_fluctuation", "2T", "mean")})
    return {"window": window.as_dict(), "band_height": band_height, "bands": result}


def draw_scaleup(profiles: list[dict], path: Path) -> Path:
    """r(2T) (solid) and r(T) (dotted) per band against height above the distributor, a line per case."""
    from .plots import _as_floats, _figure, _save

    figure = _figure(5.0, 4.2)
    ax = figure.subplots()
    colours = iter(["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink",
                    "tab:gray"] * 4)
    for profile in profiles:
        colour = next(colours)
        h = np.array([1000 * b["height"] for b in profile["bands"]])
        r2 = _as_floats([b["r_2T"] for b in profile["bands"]])
        r1 = _as_floats([b["r_1T"] for b in profile["bands"]])
        ax.plot(r2, h, "-o", color=colour, ms=3, label=f"{profile['label']} r(2T)")
        ax.plot(r1, h, ":", color=colour, label=f"{profile['label']} r(T)")
    ax.set_xlabel("correlation coefficient r in the band")
    ax.set_ylabel("height above the distributor [mm]")
    ax.set_xlim(-0.2, 1.05)
    ax.legend(fontsize=6)
    figure.tight_layout()
    return _save(figure, path)


def _case_source(case: Path, pixel_size: float | None):
    """The frames of a generated case: alpha.particles (two-fluid) or voidfraction (CFD-DEM)."""
    from .sources import SourceOptions, open_source

    field = "alpha.particles"
    description = case / "vibrobed-case.json"
    if description.exists():
        solver = _dig(json.loads(description.read_text()), "parameters", "case", "solver")
        if solver == "cfd-dem":
            field = "voidfraction"
    return open_source(case, SourceOptions(kind="openfoam", field=field, pixel_size=pixel_size))


# --------------------------------------------------------------------------- #
# Command line: vibrobed map SWEEP_DIR... -o DIR [--bands H]
# --------------------------------------------------------------------------- #

def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("map", help="structure map over (f, A) of a sweep; r against height (scale-up)",
                       description="Fig. 3-style map of the analysed cases of a sweep (marker colour r(2T), "
                                   f"shape rows / no rows: r(2T) - r(T) >= {MIN_CONTRAST:g} and >= "
                                   f"{MIN_BUBBLES_PER_ROW:g} bubbles per row) with the resonance model's f_r* and "
                                   "f_r,c* as lines; with --bands also r in horizontal bands of each case's bed "
                                   "window against height (Figs. 2D/4B form).")
    p.add_argument("sweeps", nargs="+", type=Path,
                   help="sweep folders (or case folders) with <case>/analysis/, or sweep tables (.csv)")
    p.add_argument("--output", "-o", type=Path, required=True, help="output folder (map.png, map.json, ...)")
    p.add_argument("--db", type=float, help="bubble diameter [m] for f_r,c* (default: Table 1 row of the particles)")
    p.add_argument("--bands", type=float, metavar="H",
                   help="also compute r per horizontal band of height H [m] for every case (reads the frames)")
    p.add_argument("--pixel-size", type=float, help="with --bands: pixel size [m] (default 1e-3)")
    p.add_argument("--overwrite", action="store_true", help="allow writing into a folder that holds results")
    p.set_defaults(handler=cmd_map)
    return p


def build_map(paths: list[Path], d_b: float | None = None) -> tuple[dict, list[MapPoint]]:
    """The map's JSON content (points, criterion, model lines, best point) and its points."""
    tables = [Path(p) for p in paths if Path(p).is_file() and Path(p).suffix == ".csv"]
    folders = [Path(p) for p in paths if Path(p) not in tables]
    points = [read_point(case) for case in case_folders(folders)] if folders else []
    for table in tables:
        points += read_table(table)
    lines = model_lines(points, d_b)
    analysed = [p for p in points if p.r_2T is not None]
    best = max(analysed, key=lambda p: p.r_2T) if analysed else None
    return {
        "criterion": {"min_contrast": MIN_CONTRAST, "min_bubbles_per_row": MIN_BUBBLES_PER_ROW,
                      "text": f"rows: r(2T) - r(T) >= {MIN_CONTRAST:g} and mean bubbles per row >= "
                              f"{MIN_BUBBLES_PER_ROW:g}"},
        "points": [p.as_dict() for p in points],
        "model_lines": lines,
        "best": None if best is None else best.as_dict(),
        "bands": [],
    }, points


def cmd_map(args: argparse.Namespace) -> int:
    from .report import prepare_output_dir, write_csv, write_json

    if args.db is not None and not args.db > 0:
        raise VibrobedError(f"--db must be positive, got {args.db}")
    content, points = build_map(args.sweeps, args.db)
    output = prepare_output_dir(args.output, args.overwrite)
    draw_map(points, content["model_lines"], output / "map.png")
    figures = ["map.png"]
    write_csv(output / "map.csv", content["points"])
    if args.bands is not None:
        for point in points:
            if not (point.path / "analysis" / SUMMARY_NAME).exists():
                raise VibrobedError(f"--bands needs the case folders; {point.case} came from the table {point.path} "
                                    "without its folder")
            summary = load_summary(point.path / "analysis" / SUMMARY_NAME)
            spin_up = float((summary.get("parameters") or {}).get("spin_up") or 0.0)
            profile = banded_correlation(_case_source(point.path, args.pixel_size), point.frequency, args.bands,
                                         spin_up)
            label = point.case
            if point.width is not None and point.h0 is not None:
                label = f"{point.case}: W {1000 * point.width:g} mm, h0 {1000 * point.h0:g} mm"
            content["bands"].append({"case": point.case, "label": label, "width": point.width, "h0": point.h0,
                                     **profile})
        draw_scaleup(content["bands"], output / "scaleup.png")
        figures.append("scaleup.png")
    content["figures"] = figures
    write_json(output / "map.json", content)
    best = content["best"]
    print(f"map: {len(points)} cases, {sum(p.rows for p in points)} with rows ({content['criterion']['text']})")
    if best is not None:
        print(f"  highest r(2T) = {best['r_2T']:.3f} at f = {best['frequency']:g} Hz"
              + ("" if best["amplitude"] is None else f", A = {1000 * best['amplitude']:g} mm")
              + f" ({best['case']})")
    for line in content["model_lines"]:
        where = "the sweep table's value" if line["h0"] is None else f"h0 = {line['h0']:g} m"
        text = f"  model: f_r* = {line['f_r_star']:.3g} Hz (Eq. 1, {where})"
        if line.get("f_rc_star") is not None:
            text += f", f_r,c* = {line['f_rc_star']:.3g} Hz (Eq. 2, h_1,c* = {line['h_1c_star']:.3g} m)"
        print(text)
    print(f"results in {output}")
    return 0
