"""vibroBed: the ``vibrobed-case`` command.

    vibrobed-case new params.toml -o <caseDir> [--set section.key=value ...]
    vibrobed-case check params.toml [--set ...]
    vibrobed-case new params.toml -o <caseDir> --scheduler slurm   (also writes job.slurm)
    vibrobed-case sweep sweep.toml [--dry-run] [--set ...] [--scheduler local|slurm]
    vibrobed-case status <sweepDir or caseDir>   (pending/running/done/failed/cancelled)
    vibrobed-case umf params.toml [--velocities ...] [-o dir] [--jobs 1|2]
    vibrobed-case schema            (the parameter reference, Markdown)
    vibrobed-case example           (a commented example parameter file)

Errors are reported as one line per problem naming the key, no traceback.
Exit codes: 0 success, 1 bad input data (parameter or sweep file, SLURM, the user's files),
2 bad command-line usage, 130 interrupted.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from . import cost, generator, slurm as slurmmod, sweep as sweepmod
from .params import ParamError, Params, load
from .schema import markdown_reference

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "vibratedBed.toml"
EXIT_INPUT_ERROR = 1
EXIT_INTERRUPTED = 130


def _summary(params: Params) -> str:
    r, v = params.resolved, params.values
    if "dem" in r:
        d = r["dem"]
        method = [f"  variant       {r['variant']}  (vibratedCfdDemFoam, {v['dem']['drag']}, "
                  f"{v['run']['ranks']} rank(s))",
                  f"  parcels       {d['n_parcels']} of {d['d_parcel'] * 1e3:.4g} mm "
                  f"(x{v['dem']['coarse_graining']:g}), DEM dt {d['dt']:.4g} s = "
                  f"{d['dt_rayleigh']:.3g} t_R, CFD dt {d['cfd_dt']:.4g} s"]
    else:
        method = [f"  variant       {r['variant']}  ({v['run']['application']}, "
                  f"{v['friction']['model']}, {v['run']['ranks']} rank(s))"]
        num, seed = v["numerics"], v["perturbation"]
        momentum = "on faces" if num["face_momentum"] else "cell-centred"
        limit = (f"where both phases > {num['ur_courant_min_alpha']:g}"
                 if num["ur_courant_min_alpha"] > 0 else "on every face")
        bed = (f"alpha_init +- {seed['alpha_amplitude']:g} (seed {seed['seed']})"
               if seed["alpha_amplitude"] > 0 else "uniform")
        method.append(f"  numerics      momentum {momentum}, relative-velocity Courant limit "
                      f"{limit}; initial bed {bed}")
    return "\n".join([
        *method,
        f"  Umf           {r['Umf']:.4g} m/s ({r['Umf_source']}), U = {r['U_Umf']:.4g} Umf "
        f"= {r['U']:.4g} m/s",
        f"  vibration     f = {v['vibration']['frequency']:g} Hz, "
        + (f"table {r['table']['quantity']} ({r['table']['samples']} samples)"
           if "table" in r else f"A = {v['vibration']['amplitude'] * 1e3:g} mm")
        + f", Gamma = {r['Gamma']:.3f}",
        f"  f_r* (Eq. 1)  {r['f_r_star']:.3f} Hz at h0 = {v['bed']['h0']:g} m",
        f"  mesh          {' x '.join(map(str, r['cells']))} = {r['n_cells']} cells of "
        f"{r['cell_size'] * 1e3:.3g} mm ({r['cell_size_d_p']:.3g} d_p)",
        f"  time          end {r['end_time']:.4g} s ({v['time']['end_periods']:g} T), frames every "
        f"{r['frame_interval']:.4g} s, deltaT <= {r['max_deltaT']:.3g} s",
    ])


def _print_warnings(params: Params) -> None:
    for w in params.warnings:
        print(f"warning: {w}", file=sys.stderr)


# --------------------------------------------------------------------------- #
# One handler per command: argparse namespace in, exit code out
# --------------------------------------------------------------------------- #

def cmd_new(args: argparse.Namespace) -> int:
    params = load(args.params, args.set)
    generator.write_case(params, args.output, force=args.force)
    if args.scheduler == "slurm":
        slurmmod.write_job(params, args.output)
    _print_warnings(params)
    if not args.quiet:
        print(f"case written: {args.output}")
        print(_summary(params))
        print(f"run it:  cd {args.output} && ./Allrun" if args.scheduler == "local"
              else f"submit it:  sbatch {Path(args.output) / slurmmod.JOB_FILE}")
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    params = load(args.params, args.set)
    if "slurm" in params.values:
        limit = slurmmod.time_limit_seconds(params.values["slurm"]["time"])
        late = cost.time_limit_warning(params, limit)
        if late:
            params.warnings.append(late)
    if args.json:
        print(json.dumps({"parameters": params.values, "resolved": params.resolved,
                          "cost": cost.as_dict(cost.predict(params))}, indent=2))
    else:
        print(f"{args.params}: valid")
        print(_summary(params))
        print(cost.summary_line(params))
    _print_warnings(params)
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    sw = sweepmod.load_sweep(args.sweep, args.set)
    if args.list and args.scheduler == "slurm":
        states = slurmmod.sweep_states(sw)
        for c in sw.cases:
            print(f"{c.name:40s} {states[c.name]}")
    elif args.list:
        for c in sw.cases:
            state = "finished" if sweepmod.is_finished(c) else "to run"
            print(f"{c.name:40s} {state}")
    elif args.scheduler == "slurm":
        slurmmod.submit_sweep(sw, args.set, dry_run=args.dry_run)
    else:
        sweepmod.run_sweep(sw, dry_run=args.dry_run)
    return 0


def cmd_status(args: argparse.Namespace) -> int:
    rows = slurmmod.status_rows(args.path)
    width = max(len(name) for name, _ in rows)
    for name, st in rows:
        print(f"{name:{width}s}  {str(st):48s} {st.job:12s} {st.progress}".rstrip())
    counts = {s: sum(st.state == s for _, st in rows) for s in slurmmod.STATES}
    print(", ".join(f"{n} {s}" for s, n in counts.items() if n))
    return 0


def cmd_umf(args: argparse.Namespace) -> int:
    from . import umf  # numpy and the post-processing readers: loaded for this command only
    return umf.command(args)


def cmd_schema(args: argparse.Namespace) -> int:
    print(markdown_reference())
    return 0


def cmd_example(args: argparse.Namespace) -> int:
    print(EXAMPLE.read_text(), end="")
    return 0


# --------------------------------------------------------------------------- #
# Parser
# --------------------------------------------------------------------------- #

def _add_set_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override one parameter (TOML value), repeatable")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="vibrobed-case",
        description="vibroBed: vibrated gas-fluidized bed cases from one TOML parameter file.",
        epilog="Reference of every key: 'vibrobed-case schema' or docs/cases/parameters.md.")
    sub = ap.add_subparsers(dest="cmd", required=True, metavar="command")

    p = sub.add_parser("new", help="write a runnable case from a parameter file")
    p.add_argument("params", help="parameter file (TOML)")
    p.add_argument("-o", "--output", required=True, help="case folder to write")
    _add_set_argument(p)
    p.add_argument("--force", action="store_true",
                   help="write into a folder that is not a vibrobed-case case")
    p.add_argument("-q", "--quiet", action="store_true")
    p.add_argument("--scheduler", choices=("local", "slurm"), default="local",
                   help="slurm: also write job.slurm (sbatch it; it restarts from the last "
                   "written time when requeued)")
    p.set_defaults(handler=cmd_new)

    p = sub.add_parser("check", help="validate a parameter file and print resolved values")
    p.add_argument("params")
    _add_set_argument(p)
    p.add_argument("--json", action="store_true", help="print the resolved values as JSON")
    p.set_defaults(handler=cmd_check)

    p = sub.add_parser("sweep", help="generate and run a set of cases, tabulate the results")
    p.add_argument("sweep", help="sweep file (TOML)")
    _add_set_argument(p)
    p.add_argument("--dry-run", action="store_true", help="generate the cases, run nothing")
    p.add_argument("--list", action="store_true", help="list the cases and their state")
    p.add_argument("--scheduler", choices=("local", "slurm"), default="local",
                   help="local: run here, one after another or side by side (default); "
                   "slurm: submit a job array of the cases not finished nor queued and a "
                   "dependent tabulation job")
    p.set_defaults(handler=cmd_sweep)

    p = sub.add_parser("status", help="where the cases of a sweep (or one case) stand")
    p.add_argument("path", help="sweep output folder (or a case folder)")
    p.set_defaults(handler=cmd_status)

    p = sub.add_parser("umf", help="measure Umf in the solver (narrow column, velocity ladder; "
                       "two-fluid or CFD-DEM, from case.solver)")
    p.add_argument("params", help="parameter file (TOML)")
    _add_set_argument(p)
    p.add_argument("--velocities", metavar="LIST", help="U/Umf of the parameter file, "
                   "'0.5,0.8,1.2', or velocities '0.02,0.04,0.08 m/s' (default: 0.2 .. 1.5 "
                   "x the Ergun Umf at voidage 1 - alpha_init)")
    p.add_argument("-o", "--output", help="output folder (default: <params>-umf)")
    p.add_argument("--jobs", type=int, default=1, choices=(1, 2), help="runs side by side")
    p.add_argument("--nice", type=int, default=10, help="niceness of the runs (default 10)")
    p.add_argument("--duration", type=float, default=3.0, help="simulated s per run")
    p.add_argument("--average", type=float, default=0.5,
                   help="fraction of each run (at its end) averaged (default 0.5)")
    p.add_argument("--cells-wide", type=int, default=6, help="column width in cells")
    p.add_argument("--branch", choices=("ergun", "linear"), default="ergun",
                   help="packed-bed branch: a U + b U^2 or a U through the origin")
    p.add_argument("--plateau-tolerance", type=float, default=0.15,
                   help="the plateau may fall this fraction below the bed weight (default 0.15)")
    p.add_argument("--plateau", choices=("weight", "measured"), default="weight",
                   help="Umf where the branch meets the bed weight (default) or the "
                   "measured plateau")
    p.set_defaults(handler=cmd_umf)

    sub.add_parser("schema", help="print the parameter reference (Markdown)").set_defaults(
        handler=cmd_schema)
    sub.add_parser("example", help="print a commented example parameter file").set_defaults(
        handler=cmd_example)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)        # usage errors: argparse exits with 2
    try:
        return args.handler(args)
    except (ParamError, slurmmod.SlurmError) as err:
        print(f"vibrobed-case: {err}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except OSError as err:                        # FileExistsError included
        print(f"vibrobed-case: error: {err}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except KeyboardInterrupt:
        print("vibrobed-case: interrupted (finished cases are kept; run again to resume)",
              file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
