"""vibroBed: the ``vibrobed`` command line.

    vibrobed analyse   <case|source> [--frequency F] --output DIR   correlation + bubbles + figures
    vibrobed correlate <source> --frequency F --output DIR          r(2T), r(T) in the bed window
    vibrobed bubbles   <source> --output DIR                        D_b, u_b, lambda_H, lambda_V
    vibrobed theory    --Db 0.02 [--eps 0.63] [--h1c H] [--table1]  docs/physics.md §4 model
    vibrobed plot      frictional|sweep|lags|rt|histogram ...       figures from files
    vibrobed report    DIR... --output report.md                    Markdown summary

Exit codes: 0 success, 1 bad input data (one-line message, no traceback),
2 bad command-line usage.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from . import __version__, plots, theory
from .analysis import AnalysisSettings, run_analysis
from .correlation import DEFAULT_VARIANCE_FLOOR
from .frames import BedWindowSettings
from .bubbles import DEFAULT_THRESHOLDS, DetectionSettings, check_threshold
from .errors import VibrobedError
from .readers import frame_motion_frequency, frame_motion_start
from .report import load_summary, markdown_report, prepare_output_dir, refuse_existing_file, write_csv, write_json
from .rowbirth import describe as describe_row_birth
from .rowpassage import describe as describe_row_passage
from .sources import KINDS, SourceOptions, open_source

EXIT_INPUT_ERROR = 1


# --------------------------------------------------------------------------- #
# Argument groups shared by analyse / correlate / bubbles
# --------------------------------------------------------------------------- #

def _add_source_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("frames")
    group.add_argument("source", type=Path,
                       help="case folder, .series file, VTK file/folder, LIGGGHTS dump folder, images or video")
    group.add_argument("--kind", choices=KINDS, default="auto", help="kind of source (default: guessed)")
    group.add_argument("--field", default="alpha.particles",
                       help="field of VTK data (default alpha.particles); 'voidfraction*' fields are gas "
                            "fractions and are turned into 1 - value")
    group.add_argument("--field-is-gas-fraction", action="store_true", default=None,
                       help="treat --field as a gas fraction (frames hold 1 - value)")
    group.add_argument("--series", type=Path, help="the .series file to use when a case has several")
    group.add_argument("--window", type=float, nargs=4, metavar=("X0", "X1", "Y0", "Y1"),
                       help="analysis window [m] (default: the bed window found in the mesh or image extent; "
                            "particle dumps: the binning window)")
    group.add_argument("--pixel-size", type=float, help="analysis pixel size [m] (default 1e-3 for VTK)")
    group.add_argument("--start", type=float, default=-math.inf, help="first frame time to read [s]")
    group.add_argument("--end", type=float, default=math.inf, help="last frame time to read [s]")
    group.add_argument("--dem-timestep", type=float, help="LIGGGHTS: DEM time step [s] (dump times = step x this)")
    group.add_argument("--slab-thickness", type=float, default=0.01,
                       help="LIGGGHTS: thickness of the quasi-2D bed [m] (default 0.01)")
    group.add_argument("--radius-field", default="radius", help="LIGGGHTS: per-particle radius field")
    group.add_argument("--camera-pixel-size", type=float, help="images/video: metres per camera pixel")
    group.add_argument("--origin", type=float, nargs=2, default=(0.0, 0.0), metavar=("X", "Y"),
                       help="images/video: position [m] of the image's bottom-left corner")
    group.add_argument("--fps", type=float, help="images: frame rate [1/s] (video: overrides the file's)")


def _add_window_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("bed window")
    group.add_argument("--window-mode", choices=("bed", "full"), default=None,
                       help="bed: the full width from a margin above the distributor to a margin below the lowest "
                            "bed surface after the spin-up (default without --window; with --window: searched "
                            "inside it); full: the whole frame or the --window (the default with --window)")
    group.add_argument("--distributor-margin", type=float, default=None, metavar="M",
                       help="bed window: metres above the bottom of the frames (default 2 pixels)")
    group.add_argument("--surface-margin", type=float, default=None, metavar="M",
                       help="bed window: metres below the lowest bed surface (default 2 pixels)")
    group.add_argument("--wall-margin", type=float, default=0.0, metavar="M",
                       help="bed window: metres from each side wall (default 0)")


def _add_output_arguments(parser: argparse.ArgumentParser, required: bool = True) -> None:
    group = parser.add_argument_group("output")
    group.add_argument("--output", "-o", type=Path, required=required, help="output folder")
    group.add_argument("--overwrite", action="store_true", help="allow writing into a folder that holds results")
    group.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    group.add_argument("--name", default="", help="run name used in titles and reports (default: folder name)")
    group.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                       help="record a run parameter in summary.json (e.g. amplitude=4.5e-3) for 'plot sweep'; "
                            "repeatable")


def _add_correlation_arguments(parser: argparse.ArgumentParser, frequency_required: bool) -> None:
    group = parser.add_argument_group("correlation")
    group.add_argument("--frequency", type=float, required=frequency_required,
                       help="vibration frequency f [Hz]; lags are multiples of T = 1/f")
    group.add_argument("--spin-up", type=float, default=None,
                       help="ignore pairs whose earlier frame is before this time [s] (default 5 periods "
                            "after the case's motion reached full amplitude)")
    group.add_argument("--lags", type=float, nargs="+", default=[2.0, 1.0], metavar="N",
                       help="lags in periods (default 2 1)")
    group.add_argument("--interpolate", action="store_true",
                       help="interpolate linearly when a lag falls between frames (default: refuse)")
    group.add_argument("--time-tolerance", type=float,
                       help="how close [s] a frame must be to t + lag (default 5%% of the frame interval)")
    group.add_argument("--variance-floor", type=float, default=DEFAULT_VARIANCE_FLOOR,
                       help="r is undefined for a frame whose pixel standard deviation in the window is below this "
                            f"fraction of its mean (default {DEFAULT_VARIANCE_FLOOR:g})")


def _add_bubble_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("bubbles")
    group.add_argument("--threshold", type=float, default=0.8, help="gas fraction of a bubble pixel (default 0.8)")
    group.add_argument("--sensitivity", type=float, nargs="*", default=list(DEFAULT_THRESHOLDS),
                       help="further thresholds reported for sensitivity (default 0.7 0.8 0.85)")
    group.add_argument("--min-diameter-pixels", type=float, default=3.0,
                       help="drop regions with a smaller equivalent diameter (default 3 pixels)")
    group.add_argument("--distributor-band-pixels", type=int, default=2,
                       help="regions starting in this many bottom rows of the window touch the distributor and "
                            "are dropped (default 2)")
    group.add_argument("--layer-aspect", type=float, default=3.0,
                       help="regions at least this many times wider than high are gas layers, dropped and "
                            "counted apart (default 3; 0 keeps them as bubbles)")
    group.add_argument("--grey-level", type=float, help="camera: grey level of bubbles (default: Otsu per frame)")
    group.add_argument("--dark-bubbles", action="store_true", help="camera: bubbles are darker than the bed")
    group.add_argument("--eps", type=float, default=0.63, help="bed solids fraction for the model columns")
    group.add_argument("--snapshots", type=int, default=6, help="frames in the snapshot strip (default 6)")


def _source_options(args: argparse.Namespace) -> SourceOptions:
    return SourceOptions(
        kind=args.kind, field=args.field, window=tuple(args.window) if args.window else None,
        pixel_size=args.pixel_size, start_time=args.start, end_time=args.end, series=args.series,
        field_is_gas_fraction=args.field_is_gas_fraction,
        dem_timestep=args.dem_timestep, slab_thickness=args.slab_thickness, radius_field=args.radius_field,
        camera_pixel_size=args.camera_pixel_size, origin=tuple(args.origin), fps=args.fps,
    )


def _settings(args: argparse.Namespace, correlate: bool, bubbles: bool, frequency: float | None) -> AnalysisSettings:
    settings = AnalysisSettings(frequency=frequency, correlate=correlate, bubbles=bubbles,
                                progress=not args.quiet, start_time=args.start, end_time=args.end,
                                window_mode=args.window_mode or "auto",
                                bed_window=BedWindowSettings(args.distributor_margin, args.surface_margin,
                                                             args.wall_margin))
    if frequency:
        settings.spin_up = 5.0 / frequency if getattr(args, "spin_up", None) is None else args.spin_up
        if correlate:
            settings.lags_in_periods = tuple(args.lags)
            settings.interpolate = args.interpolate
            settings.time_tolerance = args.time_tolerance
            settings.variance_floor = args.variance_floor
    elif getattr(args, "spin_up", None) is not None:
        settings.spin_up = args.spin_up
    if bubbles:
        primary = check_threshold(args.threshold)
        others = [check_threshold(t) for t in args.sensitivity if abs(t - primary) > 1e-12]
        settings.thresholds = (primary, *others)
        settings.detection = DetectionSettings(gas_threshold=primary, grey_level=args.grey_level,
                                               dark_bubbles=args.dark_bubbles,
                                               min_diameter_pixels=args.min_diameter_pixels,
                                               distributor_band_pixels=args.distributor_band_pixels,
                                               layer_aspect=args.layer_aspect or None)
        settings.eps_s = args.eps
        settings.snapshots = args.snapshots
    return settings


def _run(args: argparse.Namespace, correlate: bool, bubbles: bool) -> int:
    if not Path(args.source).exists():
        raise VibrobedError(f"missing frames: {args.source} does not exist")
    frequency = getattr(args, "frequency", None)
    motion_start = 0.0
    is_case = Path(args.source).is_dir() and (Path(args.source) / "constant").is_dir()
    if is_case:
        # The case's own dictionary: the frequency if not given, and when the
        # motion reached full amplitude (startTime + rampPeriods/f) for the spin-up.
        case_frequency = frame_motion_frequency(args.source)
        frequency = frequency if frequency is not None else case_frequency
        if case_frequency is not None and frequency == case_frequency:
            motion_start = frame_motion_start(args.source)
    if correlate and frequency is None:
        where = f"{args.source}/constant/frameMotionProperties has no sinusoidal frequency" if is_case else \
            "the source is not a case folder"
        raise VibrobedError(f"no --frequency given and {where}")
    if frequency is not None and not frequency > 0:
        raise VibrobedError(f"--frequency must be positive, got {frequency}")
    extra_parameters = _parse_parameters(args.param)
    source = open_source(args.source, _source_options(args))
    output = prepare_output_dir(args.output, args.overwrite)
    name = args.name or Path(args.source).resolve().name
    settings = _settings(args, correlate, bubbles, frequency)
    if frequency and getattr(args, "spin_up", None) is None:
        settings.spin_up = motion_start + 5.0 / frequency
    settings.extra_parameters = extra_parameters
    summary = run_analysis(source, settings, output, name)
    _print_summary(summary)
    print(f"results in {output}")
    return 0


def _parse_parameters(items: list[str]) -> dict[str, float | str]:
    parameters: dict[str, float | str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise VibrobedError(f"--param expects NAME=VALUE, got '{item}'")
        try:
            parameters[key.strip()] = float(value)
        except ValueError:
            parameters[key.strip()] = value.strip()
    return parameters


def _fmt(stat: dict | None, scale: float = 1.0, unit: str = "", digits: int = 3) -> str:
    if not stat or stat.get("mean") is None:
        return "n/a"
    sd = "" if stat.get("sd") is None else f" ± {stat['sd'] * scale:.{digits}g}"
    return f"{stat['mean'] * scale:.{digits}g}{sd}{unit} (n={stat['count']})"


def _print_summary(summary: dict) -> None:
    print(f"{summary['name']}: {summary['frames']} frames from {summary['source']}")
    w = summary["window"]
    print(f"  window ({w['mode']}) x {w['x0']:.4g}..{w['x1']:.4g} m, y {w['y0']:.4g}..{w['y1']:.4g} m "
          f"({w['nx']} x {w['ny']} pixels): {w['how']}")
    if w.get("surface"):
        surface = w["surface"]
        print(f"  bed surface y = {surface['min']:.4g} / {surface['mean']:.4g} / {surface['max']:.4g} m "
              f"(min/mean/max over {surface['count']} frames)")
    sloshing = summary.get("sloshing")
    if sloshing:
        fmt = lambda r: "n/a" if r is None else f"{r:.2f}"
        modes = "; ".join(f"a{m['n']} rms {m['rms'] * 1000:.3g} mm, r(1T) {fmt((m['r'].get('1T') or {}).get('mean'))}"
                          for m in sloshing["modes"] if m["rms"] is not None)
        print(f"  surface modes: {modes}" + (
            f": the surface sloshes at f/2 (mode {sloshing['mode']}) - r(2T) > r(T) then measures the sloshing, "
            "not a bubble lattice" if sloshing["detected"] else ""))
    correlation = summary.get("correlation", {})
    rows = summary.get("lateral_rows")
    if rows:
        fmt = lambda r: "undefined" if r is None else f"{r:.2f}"
        line = (f"  upper-bed rows (y {rows['band']['y0']:.4g}..{rows['band']['y1']:.4g} m): lateral profile "
                f"r(2T) {fmt(rows['r']['2T']['mean'])}, r(1T) {fmt(rows['r']['1T']['mean'])}")
        if rows["wavelength"] is not None and rows["shift_1T"] is not None:
            line += (f"; spacing {rows['wavelength'] * 1000:.3g} mm, shifted {rows['shift_1T'] * 1000:.3g} mm one "
                     f"period on ({rows['shift_over_wavelength']:.2f} spacing; a lattice: 0.5)")
        print(line)
    pattern = summary.get("pattern")
    if pattern and pattern.get("frames"):
        mm = lambda v: "none" if v is None else f"{v * 1000:.3g} mm"
        line = (f"  pattern (autocorrelation of {pattern['frames']} frames): same-row peak {mm(pattern['lambda_h'])}, "
                f"nearest row {mm(pattern['lambda_v'])}")
        if pattern["row_peak"] is not None:
            line += f" (peak {pattern['row_peak']:.2f}"
            line += ")" if pattern["row_shift"] is None else (
                f", shifted {pattern['row_shift']:.2f} lambda_H; triangular 0.5, aligned 0)")
        print(line)
    if summary.get("row_birth"):
        print(f"  {describe_row_birth(summary['row_birth'])}")
    if summary.get("row_passage"):
        print(f"  {describe_row_passage(summary['row_passage'])}")
    for key, text in (("r", "r"), ("r_fluctuation", "fluctuation r"), ("r_lateral", "lateral r")):
        for label, stat in correlation.get(key, {}).items():
            undefined = stat.get("undefined_after_spin_up", 0)
            if stat.get("mean") is None and undefined:
                print(f"  {text}({label}) undefined: all {undefined} pairs after the spin-up have a (nearly) "
                      "uniform window (below the variance floor)")
            else:
                print(f"  {text}({label}) = {_fmt(stat)}" + (f", {undefined} pairs undefined" if undefined else ""))
    b = summary.get("bubbles")
    if b:
        line = f"  D_b = {_fmt(b['D_b'], 1000, ' mm')}, u_b = {_fmt(b['u_b'], 1, ' m/s')}"
        c1 = b.get("rise_coefficient") or {}
        if c1.get("mean") is not None:
            line += (f"; u_b/sqrt(g D_b) = {_fmt(c1)} per track (rise law: 0.71 for 3D bubbles, "
                     "about 0.5 for planar ones spanning a slab)")
        print(line)
        print(f"  lambda_H = {_fmt(b['lambda_H'], 1000, ' mm')}, lambda_V = {_fmt(b['lambda_V'], 1000, ' mm')}, "
              f"bubbles/row = {_fmt(b['bubbles_per_row'])}")
        layers = b.get("gas_layers_per_frame") or {}
        print(f"  bubbles/frame = {_fmt(b['bubbles_per_frame'])}; gas layers/frame (not counted as bubbles) = "
              f"{_fmt(layers)}")
        for s in summary.get("sensitivity", []):
            print(f"  threshold {s['gas_threshold']:g}: D_b = {_fmt(s['D_b'], 1000, ' mm')}")


# --------------------------------------------------------------------------- #
# Sub-commands
# --------------------------------------------------------------------------- #

def cmd_analyse(args: argparse.Namespace) -> int:
    return _run(args, correlate=True, bubbles=True)


def cmd_correlate(args: argparse.Namespace) -> int:
    return _run(args, correlate=True, bubbles=False)


def cmd_bubbles(args: argparse.Namespace) -> int:
    return _run(args, correlate=False, bubbles=True)


def cmd_theory(args: argparse.Namespace) -> int:
    if args.table1:
        rows = theory.table1_model_rows(args.eps, rounded_inputs=args.rounded_inputs)
        print(f"Table 1 model columns (docs/physics.md §4), eps_s = {args.eps:g}")
        print(f"{'particles':32s} {'D_b mm':>7s} {'h1c mm':>7s} {'u_b*':>6s} {'(paper)':>7s} "
              f"{'f_rc*':>6s} {'(paper)':>7s} {'h1c* mm':>8s} {'(paper)':>7s}")
        for r in rows:
            print(f"{r['particles']:32s} {r['D_b_mm']:7.2f} {r['h_1c_mm']:7.1f} {r['u_b_star']:6.2f} "
                  f"{r['printed_u_b_star']:7.2f} {r['f_rc_star']:6.2f} {r['printed_f_rc_star']:7.2f} "
                  f"{r['h_1c_star_mm']:8.0f} {r['printed_h_1c_star_mm']:7d}")
        content: dict | list = rows
    else:
        if args.Db is None:
            raise VibrobedError("give --Db (bubble diameter [m]) or --table1")
        content = theory.model_summary(args.Db, args.eps, args.h1c, args.h, args.C1, args.g)
        units = {"D_b": "m", "u_b_star": "m/s", "h_1c_star": "m", "f_rc_star_model": "Hz", "lambda_V_star": "m",
                 "h_1c": "m", "f_rc_star": "Hz", "bed_height": "m", "f_r_star_bed": "Hz"}
        print("docs/physics.md §4 model (paper Eqs. 1-8)")
        for key, value in content.items():
            if value is not None:
                print(f"  {key:16s} {value:10.4g} {units.get(key, '')}")
    if args.umf_dp is not None:
        umf = theory.wen_yu_umf(args.umf_dp, args.umf_rhop)
        print(f"  Wen-Yu U_mf      {umf:10.4g} m/s (d_p {args.umf_dp:g} m, rho_p {args.umf_rhop:g} kg/m3)")
        if isinstance(content, dict):
            content["U_mf_wen_yu"] = umf
    if args.json == "-":
        print(json.dumps(content, indent=2))
    elif args.json:
        write_json(refuse_existing_file(Path(args.json), args.overwrite), {"model": content})
        print(f"JSON in {args.json}")
    return 0


SWEEP_AXIS_LABELS = {"frequency": "frequency f [Hz]", "amplitude": "amplitude A [m]", "U_Umf": "U/U_mf"}


def sweep_points(path: Path, parameter: str, lags: list[str]) -> list[dict[str, Any]]:
    """The sweep points of one input: an analysis folder (one point) or the JSON an earlier
    'plot sweep' wrote (its points), so a sweep can grow by a run after the earlier runs' frames
    are gone."""
    summary = load_summary(path)
    if "points" in summary and "lags" in summary:
        if summary.get("parameter") != parameter:
            raise VibrobedError(f"{path}: a sweep over '{summary.get('parameter')}', not '{parameter}'")
        missing = [lag for lag in lags if lag not in summary["lags"]]
        if missing:
            raise VibrobedError(f"{path}: the sweep has no r({missing[0]}); it has "
                                + ", ".join(f"r({lag})" for lag in summary["lags"]))
        return [{"parameter": p["parameter"], "run": p["run"],
                 **{f"r_{lag}_{stat}": p[f"r_{lag}_{stat}"] for lag in lags for stat in ("mean", "sd")}}
                for p in summary["points"]]
    value = (summary.get("parameters") or {}).get(parameter)
    if value is None:
        raise VibrobedError(f"{path}: summary has no parameter '{parameter}'")
    point: dict[str, Any] = {"parameter": value, "run": str(path)}
    for lag in lags:
        stat = summary.get("correlation", {}).get("r", {}).get(lag)
        if not stat or stat.get("mean") is None:
            raise VibrobedError(f"{path}: summary has no r({lag})")
        point[f"r_{lag}_mean"], point[f"r_{lag}_sd"] = stat["mean"], stat["sd"]
    return [point]


REPEAT_FLOOR = 0.1


def lag_points(path: Path) -> dict[str, Any]:
    """r and fluctuation r of one analysis folder at each of its lags, in periods, ordered."""
    summary = load_summary(path)
    correlation = summary.get("correlation") or {}
    period = correlation.get("period")
    stats = correlation.get("r") or {}
    if not period or len(stats) < 2:
        raise VibrobedError(f"{path}: r at {len(stats)} lag(s); a lag scan needs several, e.g. "
                            "'vibrobed correlate ... --lags 0.5 1 1.5 2 3 4'")
    fluctuation = correlation.get("r_fluctuation") or {}
    keys = sorted(stats, key=lambda key: stats[key]["lag"])
    return {"label": summary.get("name") or Path(path).name, "source": str(path),
            "period": period, "lags": [stats[key]["lag"] / period for key in keys],
            "r_mean": [stats[key].get("mean") for key in keys], "r_sd": [stats[key].get("sd") for key in keys],
            "rf_mean": [(fluctuation.get(key) or {}).get("mean") for key in keys],
            "rf_sd": [(fluctuation.get(key) or {}).get("sd") for key in keys]}


def repeat_lag(lags: list[float], values: list[float | None], tolerance: float = 0.02,
               floor: float = REPEAT_FLOOR) -> int | None:
    """Index of the lag after which a pattern repeats best: the largest value after the first
    trough of the (auto)correlation against lag (short lags always correlate, the same voids
    barely moved), the shortest such lag when several are within ``tolerance`` of it (a lattice
    repeating every 2T also repeats every 4T). None without a trough, or when the value after
    it stays below ``floor`` (about the scatter of r between the pairs of a chaotic bed)."""
    defined = [k for k, value in enumerate(values) if value is not None]
    # r = 1 at lag 0 comes first: a bed that decorrelates before the first lag scanned has its trough there.
    series = [1.0] + [values[k] for k in defined]
    trough = next((defined[i - 1] for i in range(1, len(series) - 1)
                   if series[i] <= series[i - 1] and series[i] < series[i + 1]), None)
    if trough is None:
        return None
    after = [k for k in defined if lags[k] > lags[trough]]
    best = max(values[k] for k in after)
    if best < floor:
        return None
    return min((k for k in after if values[k] >= best - tolerance), key=lambda k: lags[k])


def cmd_plot(args: argparse.Namespace) -> int:
    output = refuse_existing_file(args.output, args.overwrite)
    data_path = output.with_suffix(".json")
    refuse_existing_file(data_path, args.overwrite)
    if args.figure == "frictional":
        _, described = plots.frictional_curves(args.inputs, output)
        write_json(data_path, {"curves": described})
    elif args.figure == "sweep":
        if not args.parameter:
            raise VibrobedError("sweep plots need --parameter NAME (a key of the summaries' 'parameters')")
        lags = args.lag or ["2T"]
        points = [point for path in args.inputs for point in sweep_points(path, args.parameter, lags)]
        points.sort(key=lambda p: p["parameter"])
        plots.sweep([p["parameter"] for p in points],
                    {f"r({lag})": ([p[f"r_{lag}_mean"] for p in points], [p[f"r_{lag}_sd"] for p in points])
                     for lag in lags},
                    output, SWEEP_AXIS_LABELS.get(args.parameter, args.parameter))
        # Where the first lag peaks, and whether the peak is inside the sweep or at its edge.
        best = max(range(len(points)), key=lambda k: points[k][f"r_{lags[0]}_mean"])
        peak = {"lag": lags[0], "parameter": points[best]["parameter"], "r": points[best][f"r_{lags[0]}_mean"],
                "interior": 0 < best < len(points) - 1}
        edge = "" if peak["interior"] else " (at the edge of the sweep: the maximum may lie beyond it)"
        print(f"r({lags[0]}) peaks at {args.parameter} = {peak['parameter']:g} (r = {peak['r']:.3g}){edge}")
        write_csv(output.with_suffix(".csv"), points)
        write_json(data_path, {"parameter": args.parameter, "lags": lags, "peak": peak, "points": points})
    elif args.figure == "lags":
        runs = [lag_points(path) for path in args.inputs]
        labels = [run["label"] for run in runs]
        for run in runs:
            if labels.count(run["label"]) > 1:
                run["label"] = run["source"]
        rows = []
        for run in runs:
            k = repeat_lag(run["lags"], run["rf_mean"])
            run["repeat"] = None if k is None else {
                "lag": run["lags"][k], "seconds": run["lags"][k] * run["period"],
                "frequency": 1.0 / (run["lags"][k] * run["period"]), "r_fluctuation": run["rf_mean"][k]}
            repeat = run["repeat"]
            said = (("no repeat found over the lags scanned (the fluctuation r does not rise above "
                     f"{REPEAT_FLOOR:g} after its first trough)") if repeat is None else
                    f"repeats best after {repeat['lag']:.4g} T = {repeat['seconds']:.4g} s "
                    f"({repeat['frequency']:.3g} Hz, fluctuation r {repeat['r_fluctuation']:.3g})")
            print(f"{run['label']}: {said}")
            rows += [{"run": run["label"], "lag_T": lag, "r_mean": m, "r_sd": sd, "rf_mean": fm, "rf_sd": fsd}
                     for lag, m, sd, fm, fsd in zip(run["lags"], run["r_mean"], run["r_sd"], run["rf_mean"],
                                                    run["rf_sd"])]
        plots.lag_scan({run["label"]: run for run in runs}, output)
        write_csv(output.with_suffix(".csv"), rows)
        write_json(data_path, {"runs": runs})
    elif args.figure == "rt":
        summary = load_summary(args.inputs[0])
        csv_path = Path(summary["_path"]).parent / "correlation.csv"
        import csv as _csv
        with open(csv_path) as handle:
            rows = [{k: float(v) if v else float("nan") for k, v in row.items()} for row in _csv.DictReader(handle)]
        plots.correlation_series(rows, output, summary["parameters"].get("spin_up", 0.0), summary.get("name", ""))
        write_json(data_path, summary.get("correlation", {}))
    elif args.figure == "histogram":
        content = load_summary(Path(args.inputs[0]) / "bubbles.json" if Path(args.inputs[0]).is_dir()
                               else args.inputs[0])
        first = content["thresholds"][0]
        plots.bubble_size_histogram(first["histogram"]["edges"], first["histogram"]["counts"], output)
        write_json(data_path, {"gas_threshold": first["gas_threshold"], "histogram": first["histogram"]})
    print(f"wrote {output} and {data_path}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    output = refuse_existing_file(args.output, args.overwrite)
    summaries = [load_summary(path) for path in args.analyses]
    output.write_text(markdown_report(summaries, output, args.title))
    print(f"wrote {output} ({len(summaries)} runs)")
    return 0


# --------------------------------------------------------------------------- #
# Parser and entry point
# --------------------------------------------------------------------------- #

class _Parser(argparse.ArgumentParser):
    """argparse with our one-line error style."""

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="vibrobed", description="vibroBed post-processing: frames -> r, bubbles, theory, figures")
    parser.add_argument("--version", action="version", version=f"vibrobed {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")

    p = sub.add_parser("analyse", aliases=["analyze"], help="correlation + bubbles + figures for one run",
                       description="Correlation r and fluctuation r, bubble statistics and figures of one case or "
                                   "source, in the bed window by default. For a case folder the vtkWrite output "
                                   "under postProcessing/ is found and the frequency read from "
                                   "constant/frameMotionProperties unless given.")
    _add_source_arguments(p)
    _add_window_arguments(p)
    _add_correlation_arguments(p, frequency_required=False)
    _add_bubble_arguments(p)
    _add_output_arguments(p)
    p.set_defaults(handler=cmd_analyse)

    p = sub.add_parser("correlate", help="Pearson r between frames 2T (and T) apart",
                       description="Pearson r(t) and fluctuation r(t) at lags of whole periods, in the bed window "
                                   "by default.")
    _add_source_arguments(p)
    _add_window_arguments(p)
    _add_correlation_arguments(p, frequency_required=False)
    _add_output_arguments(p)
    p.set_defaults(handler=cmd_correlate)

    p = sub.add_parser("bubbles", help="bubble sizes, rise velocity, spacing",
                       description="Bubble detection, tracking, D_b, u_b, lambda_H, lambda_V, in the bed window "
                                   "by default.")
    _add_source_arguments(p)
    _add_window_arguments(p)
    _add_bubble_arguments(p)
    p.add_argument("--frequency", type=float, help="vibration frequency [Hz] (spin-up default, snapshot spacing)")
    p.add_argument("--spin-up", type=float, default=None, help="ignore frames before this time [s]")
    _add_output_arguments(p)
    p.set_defaults(handler=cmd_bubbles)

    p = sub.add_parser("theory", help="the analytical resonance model (docs/physics.md §4)",
                       description="u_b*, f_r*, lambda_V, h_1,c*, C2, C3 of the paper's Eqs. 1-8.")
    p.add_argument("--Db", type=float, help="bubble diameter D_b [m]")
    p.add_argument("--eps", type=float, default=theory.EPS_S_MEASURED, help="bed solids fraction (default 0.63)")
    p.add_argument("--h1c", type=float, help="measured h_1,c [m]: f_r,c* from Eq. 2 with it")
    p.add_argument("--h", type=float, help="bed height h [m]: f_r* from Eq. 1")
    p.add_argument("--C1", type=float, default=theory.C1_BUBBLE_RISE, help="Eq. 4 constant (default 0.71)")
    p.add_argument("--g", type=float, default=theory.GRAVITY, help="gravity [m/s2] (default 9.81)")
    p.add_argument("--table1", action="store_true", help="recompute the model columns of the paper's Table 1")
    p.add_argument("--rounded-inputs", action="store_true", help="with --table1: use the printed (rounded) inputs")
    p.add_argument("--umf-dp", type=float, help="also print the Wen-Yu U_mf for this particle diameter [m]")
    p.add_argument("--umf-rhop", type=float, default=2500.0, help="particle density for --umf-dp [kg/m3]")
    p.add_argument("--json", help="write the result as JSON to this file ('-' = stdout)")
    p.add_argument("--overwrite", action="store_true", help="allow replacing an existing --json file")
    p.set_defaults(handler=cmd_theory)

    p = sub.add_parser("plot", help="figures from files (frictional curves, sweeps, lag scans, r(t), histogram)",
                       description="frictional: frictionalCurves CSV files (Fig. 6G); sweep: analysis folders "
                                   "and earlier sweep JSON files (Fig. 3); lags: analysis folders correlated at "
                                   "several lags (r against the lag, and after which lag each bed repeats); "
                                   "rt: one analysis folder; histogram: one analysis folder.")
    p.add_argument("figure", choices=["frictional", "sweep", "lags", "rt", "histogram"])
    p.add_argument("inputs", nargs="+", type=Path, help="CSV files, analysis folders or (sweep) earlier sweep JSON")
    p.add_argument("--output", "-o", type=Path, required=True, help="PNG to write (JSON beside it)")
    p.add_argument("--parameter", help="sweep: parameter name in the summaries (e.g. frequency)")
    p.add_argument("--lag", nargs="+", choices=["2T", "1T"], default=None,
                   help="sweep: which r to draw (2T, 1T or both; default 2T); the first one locates the peak")
    p.add_argument("--overwrite", action="store_true")
    p.set_defaults(handler=cmd_plot)

    p = sub.add_parser("report", help="Markdown report of several analyses",
                       description="Collect summary.json files of analysis folders into one Markdown table.")
    p.add_argument("analyses", nargs="+", type=Path, help="analysis folders (or summary.json files)")
    p.add_argument("--output", "-o", type=Path, required=True, help="Markdown file to write")
    p.add_argument("--title", default="vibroBed analysis")
    p.add_argument("--overwrite", action="store_true")
    p.set_defaults(handler=cmd_report)

    from . import design, gasbudget, homogeneous, mechanism, structuremap  # sub-commands with their own parser
    design.add_parser(sub)
    gasbudget.add_parser(sub)
    mechanism.add_parser(sub)
    structuremap.add_parser(sub)
    homogeneous.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except VibrobedError as error:
        print(f"vibrobed {args.command}: error: {error}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except KeyboardInterrupt:
        print(f"vibrobed {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
