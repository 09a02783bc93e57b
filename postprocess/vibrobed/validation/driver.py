"""vibroBed validation driver (the ``vibrobed-validate`` command): expands the scenes file
(``scenes.toml`` beside this module) into cases written by ``vibrobed-case new``, runs them
(resumable, a few at a time, under nice) and collects every run's wall time and ``vibrobed
analyse`` summary into runs.json for ``vibrobed.validation.report``.

Paths in the scenes file (``base``, a scene's ``tutorial``) are relative to the checkout.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import tomllib
from dataclasses import dataclass, field, asdict
from pathlib import Path

from .. import gasbudget
from ..errors import VibrobedError
from ..foamenv import repo_root
from ..provenance import head_commit, uncommitted_code
from . import report

REPO = repo_root()
SCENES = Path(__file__).resolve().parent / "scenes.toml"
REPORT_TESTS = REPO / "tests" / "validation" / "test_validation_report.py"
DONE = ".vibrobed-validate-done"
ALL_SCENES = ("ladder", "ss125", "ss_own", "free", "frequency", "flow", "fine", "explicit", "dem", "theory")
_print_lock = threading.Lock()


def say(msg: str) -> None:
    with _print_lock:
        print(msg, flush=True)


@dataclass
class Run:
    """One case: its overrides, the scenes that use it and, once run, its results."""
    name: str
    kind: str                       # "tfm" | "dem"
    overrides: dict[str, object]
    scenes: list[str] = field(default_factory=list)
    model: str = ""
    cell_mm: float = 0.0
    U_Umf: float = 0.0
    frequency: float = 5.0
    amplitude: float = 4.5e-3
    end_periods: float = 0.0

    def key(self) -> str:
        text = json.dumps({"kind": self.kind, "overrides": self.overrides}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _fmt(x: float) -> str:
    return f"{x:g}"


def profile_common(spec: dict, profile: str | None) -> dict[str, object]:
    """The --set overrides of every TFM run of a profile: [common], then the profile's ``set``
    table (a profile may change the bed itself, e.g. the thin-3D slab)."""
    common = dict(spec.get("common", {}))
    if profile is not None:
        common.update(spec["profile"][profile].get("set", {}))
    return common


def operating_point(spec: dict, profile: str | None = None) -> dict:
    """The model's U/Umf of the paper's structured (1.37) and SS-only (1.25) conditions; a
    profile's ``operating_point`` table overrides the file's."""
    common = profile_common(spec, profile)
    op = dict(spec.get("operating_point", {}))
    if profile is not None:
        op.update(spec["profile"][profile].get("operating_point", {}))
    ss = spec.get("scene", {}).get("ss125", {}).get("set", {})
    op.setdefault("paper_U_Umf", 1.37)
    op.setdefault("paper_U_Umf_ss", 1.25)
    op["U_Umf"] = float(common.get("flow.U_Umf", op["paper_U_Umf"]))
    op["U_Umf_ss"] = float(ss.get("flow.U_Umf", op["paper_U_Umf_ss"]))
    op["Umf"] = common.get("flow.Umf", "wen-yu")
    if profile is not None and spec["profile"][profile].get("Umf_ss") is not None:
        op["Umf_ss"] = float(spec["profile"][profile]["Umf_ss"])   # Srivastava-Sundaresan's own bed
    return op


def point_overrides(scene: dict, ov: dict[str, object]) -> dict[str, object]:
    """The scene's ``set_by`` entries that apply to one point: ``set_by = { "<key>" = { "<value>"
    = { ... } } }`` adds overrides to the points whose ``<key>`` has that value (e.g. a smaller
    Courant number at the stiffest frequency only)."""
    extra: dict[str, object] = {}
    for key, by_value in scene.get("set_by", {}).items():
        if key not in ov:
            continue
        for value, sets in by_value.items():
            try:
                match = float(value) == float(ov[key])      # "6" and 6.0 alike
            except (TypeError, ValueError):
                match = str(value) == str(ov[key])
            if match:
                extra.update(sets)
    return extra


def expand(scenes_file: Path, profile: str, wanted: list[str]) -> list[Run]:
    """The runs the chosen scenes need (shared runs appear once, listing every scene)."""
    spec = tomllib.loads(scenes_file.read_text())
    prof = spec["profile"][profile]
    common = profile_common(spec, profile)
    runs: dict[str, Run] = {}
    for sname in wanted:
        if sname == "theory":
            continue
        scene = spec["scene"][sname]
        if "tutorial" in scene:
            r = Run(name="dem-tutorial", kind="dem",
                    overrides={"tutorial": scene["tutorial"]}, model="CFD-DEM",
                    cell_mm=4.0, U_Umf=1.39, frequency=5.0, amplitude=8e-3, end_periods=4.0)
            runs.setdefault(r.name, r).scenes.append(sname)
            continue
        sel = scene.get("cells", "reference")
        named = {"ladder": prof["cell_sizes"], "finest": [prof["cell_sizes"][-1]],
                 "reference": [prof["reference_cell"]], "extra": prof.get("extra_cells", []),
                 "frequency": [prof.get("frequency_cell", prof["reference_cell"])]}
        cells: list[float] = []
        for item in (sel if isinstance(sel, list) else [sel]):
            for c in (named[item] if isinstance(item, str) else [float(item)]):
                if c not in cells:
                    cells.append(c)
        own_umf = None
        if "umf_from_profile" in scene:
            # the model's own U_mf, measured for its bed and given by the profile (none: no run)
            own_umf = prof.get(scene["umf_from_profile"])
            if own_umf is None:
                continue
        vary = scene.get("vary", {})
        points: list[dict[str, object]] = [{}]
        for k, vals in vary.items():
            if isinstance(vals, str) and vals.startswith("profile:"):
                vals = prof.get(vals.split(":", 1)[1], [])     # not in this profile: no runs
            points = [dict(p, **{k: v}) for p in points for v in vals]
        periods = scene.get("end_periods", prof["end_periods"])
        if isinstance(periods, str) and periods.startswith("profile:"):
            periods = prof[periods.split(":", 1)[1]]
        for model in scene["models"]:
            for cell in cells:
                for pt in points:
                    ov = dict(common)
                    ov.update(scene.get("set", {}))
                    ov.update(pt)
                    ov["friction.model"] = model
                    # the profile's per-model settings, then the scene's per-point ones
                    ov.update(prof.get("model_set", {}).get(model, {}))
                    ov.update(point_overrides(scene, ov))
                    if own_umf is not None:
                        ov["flow.Umf"] = float(own_umf)
                    ov["mesh.cell_size"] = f"{_fmt(cell)} mm"
                    ov["time.end_periods"] = periods
                    ov["analysis.spin_up_periods"] = prof["spin_up_periods"]
                    f = float(ov.get("vibration.frequency", 5.0))
                    a = float(ov.get("vibration.amplitude", 4.5e-3))
                    u = float(ov.get("flow.U_Umf", 1.4))
                    name = (f"{model}_{_fmt(cell)}mm_U{_fmt(u)}_f{_fmt(f)}_A{_fmt(a * 1e3)}"
                            f"_T{_fmt(periods)}")
                    if ov.get("friction.pressure_gradient", "implicit") != "implicit":
                        name += f"_gradPf{ov['friction.pressure_gradient']}"
                    if own_umf is not None:
                        name += f"_Umf{_fmt(float(own_umf))}"
                    r = Run(name=name, kind="tfm", overrides=ov, model=model, cell_mm=cell,
                            U_Umf=u, frequency=f, amplitude=a, end_periods=periods)
                    runs.setdefault(name, r).scenes.append(sname)
    # cheap, informative first: coarse before fine, DEM last (it takes both cores)
    coarsest_extra = max(prof.get("extra_cells", []) or [0.0])

    def prio(r: Run) -> int:
        if r.kind == "dem":
            return 4                   # two ranks for ~10 min: last
        if r.cell_mm > coarsest_extra and any(s in ("ladder", "ss125", "free") for s in r.scenes):
            return 0
        return 1 if r.cell_mm > coarsest_extra else 3

    rank = {"ladder": 0, "fine": 0, "free": 1, "frequency": 2, "ss125": 3, "ss_own": 3, "flow": 4}
    order = sorted(runs.values(), key=lambda r: (prio(r), -r.cell_mm,
                                                 min(rank.get(s, 4) for s in r.scenes), r.name))
    return order


_TIME_RE = re.compile(r"ExecutionTime\s*=\s*([0-9.eE+-]+)\s*s\s+ClockTime\s*=\s*([0-9.eE+-]+)\s*s")
_SIMT_RE = re.compile(r"^Time = ([0-9.eE+-]+)\s*$", re.M)


def solver_times(log: Path) -> dict[str, float | None]:
    """Last ExecutionTime / ClockTime and simulated time of an OpenFOAM solver log."""
    out: dict[str, float | None] = {"cpu_s": None, "clock_s": None, "sim_time_s": None}
    if not log.is_file():
        return out
    text = log.read_text(errors="replace")
    m = _TIME_RE.findall(text)
    if m:
        out["cpu_s"], out["clock_s"] = float(m[-1][0]), float(m[-1][1])
    t = _SIMT_RE.findall(text)
    if t:
        out["sim_time_s"] = float(t[-1])
        out["time_steps"] = len(t)
    return out


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env.setdefault("PYTHONUNBUFFERED", "1")
    return env


def prepare(run: Run, runs_dir: Path, scenes_file: Path) -> Path:
    case = runs_dir / run.name
    if run.kind == "dem":
        src = (REPO / str(run.overrides["tutorial"])).resolve()
        if case.exists():
            shutil.rmtree(case)
        shutil.copytree(src, case)
        return case
    spec = tomllib.loads(scenes_file.read_text())
    base = (REPO / spec["base"]).resolve()
    cmd = ["vibrobed-case", "new", str(base), "-o", str(case), "--force"]
    for k, v in run.overrides.items():
        cmd += ["--set", f"{k}={json.dumps(v)}"]
    subprocess.run(cmd, check=True, capture_output=True, text=True, env=_env())
    return case


def is_done(case: Path, run: Run) -> bool:
    marker = case / DONE
    if not marker.is_file():
        return False
    try:
        return json.loads(marker.read_text()).get("key") == run.key()
    except json.JSONDecodeError:
        return False


def solver_log(case: Path, run: Run) -> Path:
    if run.kind == "dem":
        return case / "log.vibratedCfdDemFoam"
    return case / f"log.{run.overrides.get('run.application', 'vibratedTwoPhaseEulerFoam')}"


def solver_build(run: Run) -> str | None:
    """mtime of the solver executable a run starts with (other sessions rebuild it)."""
    app = solver_log(Path("."), run).name[len("log."):]
    exe = shutil.which(app)
    if not exe:
        return None
    return time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(os.stat(exe).st_mtime))


def execute(run: Run, runs_dir: Path, scenes_file: Path, nice: int) -> dict:
    case = runs_dir / run.name
    t0 = time.time()
    build = solver_build(run)
    if case.exists():
        shutil.rmtree(case)            # interrupted or changed: start clean
    case = prepare(run, runs_dir, scenes_file)
    cmd = ["./Allrun"]
    if nice:
        cmd = ["nice", "-n", str(nice)] + cmd
    with open(case / "validate.log", "w") as fh:
        proc = subprocess.run(cmd, cwd=case, stdout=fh, stderr=subprocess.STDOUT, env=_env())
    wall = time.time() - t0
    logs = list(case.glob("log.*"))
    fatal = any("FOAM FATAL" in p.read_text(errors="replace") for p in logs)
    ok = proc.returncode == 0 and not fatal and (case / "analysis" / "summary.json").is_file()
    rec = {"key": run.key(), "ok": ok, "returncode": proc.returncode, "fatal": fatal,
           "allrun_wall_s": round(wall, 1), "finished": time.strftime("%Y-%m-%dT%H:%M:%S"),
           "solver_build": build, "commit": head_commit(REPO)}
    if ok:
        (case / DONE).write_text(json.dumps(rec, indent=1))
    return rec


#: resolved values of vibrobed-case.json that only describe the case (no analysis reads them)
RECORD_ONLY = ("solids_mass",)


def regenerated_at(run: Run, case: Path, scenes_file: Path) -> str | None:
    """HEAD when the finished run's case, written again now (clean tree), is the same case: every
    dictionary and script byte for byte, the same parameter values and the same resolved values
    an analysis reads.  None otherwise (or for the CFD-DEM tutorial, copied rather than written)."""
    if run.kind == "dem" or not is_done(case, run) or uncommitted_code(REPO):
        return None
    with tempfile.TemporaryDirectory() as tmp:
        fresh = prepare(run, Path(tmp), scenes_file)
        for path in fresh.rglob("*"):
            rel = path.relative_to(fresh).as_posix()
            if not path.is_file() or rel in ("params.toml", "vibrobed-case.json"):
                continue
            if not (case / rel).is_file() or (case / rel).read_bytes() != path.read_bytes():
                return None
        try:
            now = json.loads((fresh / "vibrobed-case.json").read_text())
            then = json.loads((case / "vibrobed-case.json").read_text())
        except (OSError, ValueError):
            return None
        strip = lambda res: {k: v for k, v in res.items() if k not in RECORD_ONLY}  # noqa: E731
        if not _same_parameters(then["parameters"], now["parameters"]) or \
                strip(now["resolved"]) != strip(then["resolved"]):
            return None
    return head_commit(REPO)


def _same_parameters(then: dict, now: dict) -> bool:
    """Every parameter the run recorded has the same value now; keys the generator added since
    are allowed (what they do shows in the case files, compared byte for byte)."""
    return all(isinstance(now.get(section), dict)
               and all(key in now[section] and now[section][key] == value
                       for key, value in values.items())
               for section, values in then.items())


def collect(run: Run, runs_dir: Path, alpha_mf: float | None = None,
            scenes_file: Path | None = None) -> dict:
    """The record of one run for runs.json (reads files only); with the packing at U_mf, the
    gas budget of a two-fluid run whose analysis has the emulsion's packing."""
    case = runs_dir / run.name
    rec = asdict(run)
    rec["case"] = str(case)
    rec["key"] = run.key()
    rec["done"] = is_done(case, run)
    rec.update(solver_times(solver_log(case, run)))
    rec["application"] = solver_log(case, run).name[len("log."):]
    marker = case / DONE
    if marker.is_file():
        mk = json.loads(marker.read_text())
        rec["allrun_wall_s"] = mk.get("allrun_wall_s")
        rec["finished"] = mk.get("finished")
        rec["solver_build"] = mk.get("solver_build")
        rec["commit"] = mk.get("commit")
    meta = case / "vibrobed-case.json"
    if meta.is_file():
        res = json.loads(meta.read_text()).get("resolved", {})
        rec["resolved"] = {k: res.get(k) for k in ("U", "Umf", "Umf_source", "Gamma",
                                                   "f_r_star", "period", "cells", "max_deltaT")}
    # provenance: a hash of the generated dictionaries (a template change shows as a new hash)
    h = hashlib.sha256()
    for sub in ("system", "constant", "0.orig"):
        for f in sorted((case / sub).glob("*")) if (case / sub).is_dir() else []:
            if f.is_file():
                h.update(f.name.encode())
                h.update(f.read_bytes())
    rec["case_hash"] = h.hexdigest()[:16]
    # a generator change after the run that leaves its case as it was does not date the run
    rec["regenerates_at"] = regenerated_at(run, case, scenes_file) if scenes_file else None
    summ = case / "analysis" / "summary.json"
    rec["summary"] = json.loads(summ.read_text()) if summ.is_file() else None
    # the analysis may be newer than the run (`vibrobed analyse` again on the same fields)
    rec["analysis"] = (rec["summary"] or {}).get("code")
    rec["analysis_dir"] = str(case / "analysis")
    rec["gas_budget"] = run_gas_budget(case, rec["summary"], alpha_mf) if run.kind == "tfm" else None
    return rec


def run_gas_budget(case: Path, summary: dict | None, alpha_mf: float | None) -> dict | None:
    """vibrobed.gasbudget of a finished run, or None (no packing at U_mf given, no phases in its
    analysis, or a flow not above U_mf)."""
    phases = (summary or {}).get("phases")
    if alpha_mf is None or not phases:
        return None
    u_b = ((summary.get("bubbles") or {}).get("u_b") or {}).get("mean")
    try:
        return gasbudget.gas_budget(phases, gasbudget.case_properties(case, float(alpha_mf)), u_b).as_dict()
    except VibrobedError as err:
        return {"error": str(err)}


def reuse_records(records: list[dict], earlier: Path) -> list[dict]:
    """Records of runs not finished here, taken from an earlier report's validation.json.

    A run is matched by its key (kind and overrides), so a record is reused only for the very
    case it was measured on; its metrics are the earlier analysis's (``m``), and it says where it
    came from (``reused_from``) and at which commit it ran (``commit``)."""
    try:
        old = json.loads(Path(earlier).read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise SystemExit(f"vibrobed-validate: --reuse {earlier}: cannot read it as a report's "
                         f"validation.json ({err})")
    by_key = {r.get("key"): r for r in old.get("runs", []) if r.get("done") and r.get("m")}
    where = os.path.relpath(Path(earlier).resolve(), REPO)
    out = []
    for rec in records:
        prior = by_key.get(rec["key"])
        if rec["done"] or prior is None:
            out.append(rec)
            continue
        m = dict(prior["m"])
        if m.get("per_row_by_threshold"):           # JSON keeps the threshold keys as text
            m["per_row_by_threshold"] = {float(k): v for k, v in m["per_row_by_threshold"].items()}
        kept = dict(prior, m=m, summary=None, reused_from=where, scenes=rec["scenes"])
        kept.pop("analysis_dir", None)       # its case is not on this machine
        out.append(kept)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="vibrobed-validate",
        description="Run the paper's validation scenes (frictional models, free bubbling, "
                    "frequency sweep, CFD-DEM, analytical model) and the error-against-"
                    "run-time ladder, then write docs/reports/validation.md and "
                    "error-vs-runtime.md. Resumable: finished runs are reused.")
    ap.add_argument("--scenes", nargs="+", default=list(ALL_SCENES), choices=ALL_SCENES,
                    help="scenes to run (default: all)")
    ap.add_argument("--quick", action="store_true",
                    help="the quick profile of the scenes file (4/3/2 mm ladder, 20 periods)")
    ap.add_argument("--profile", default=None,
                    help="profile of the scenes file: quick, full, slab (the thin-3D slab at "
                         "the paper's width, where the two-fluid lattice forms) or one of your "
                         "own (default: full, or quick with --quick)")
    ap.add_argument("--jobs", type=int, default=2, help="TFM runs at a time (1 rank each)")
    ap.add_argument("--nice", type=int, default=10, help="nice level of the runs (0 = off)")
    ap.add_argument("--runs-dir", type=Path, default=None,
                    help="where the cases live (default ~/.cache/vibrobed/validation/<profile>)")
    ap.add_argument("--scenes-file", type=Path, default=SCENES)
    ap.add_argument("--report-dir", type=Path, default=None,
                    help="where the reports go (default: the profile's report_dir, else "
                         "docs/reports)")
    ap.add_argument("--list", action="store_true", help="list the runs and their state, run none")
    ap.add_argument("--no-run", action="store_true", help="only (re)write the report")
    ap.add_argument("--reuse", type=Path, default=None, metavar="VALIDATION_JSON",
                    help="for runs not finished here, take the record of the same run (same "
                         "case settings) from an earlier report's validation.json: the report "
                         "can then be rewritten after rerunning only some runs on a machine "
                         "that lacks the others' cases; those rows are marked with the commit "
                         "they ran at")
    ap.add_argument("--no-report", action="store_true", help="run, but do not write the report")
    ap.add_argument("--no-tests", action="store_true",
                    help="do not run the report's validation tests afterwards")
    ap.add_argument("--finest-first", action="store_true",
                    help="run the finest cells first (the runs the report's model table needs "
                         "most), instead of the cheap, coarse ones")
    ap.add_argument("--deadline", type=float, default=None,
                    help="start no new run after this many minutes (report what finished)")
    args = ap.parse_args(argv)
    profile = args.profile or ("quick" if args.quick else "full")
    spec = tomllib.loads(args.scenes_file.read_text())
    if profile not in spec.get("profile", {}):
        print(f"vibrobed-validate: no profile '{profile}' in {args.scenes_file} (its profiles: "
              f"{', '.join(spec.get('profile', {}))})", file=sys.stderr)
        return 2
    if args.report_dir is None:
        args.report_dir = REPO / spec["profile"][profile].get("report_dir", "docs/reports")
    runs_dir = (args.runs_dir or Path.home() / ".cache" / "vibrobed" / "validation" / profile)
    runs_dir = runs_dir.resolve()
    runs_dir.mkdir(parents=True, exist_ok=True)
    if shutil.which("vibrobed-case") is None or shutil.which("vibrobed") is None:
        print("vibrobed-validate: vibrobed-case / vibrobed not on PATH: source etc/bashrc",
              file=sys.stderr)
        return 2
    runs = expand(args.scenes_file, profile, args.scenes)
    if args.finest_first:
        runs.sort(key=lambda r: (r.kind == "dem", r.cell_mm))     # stable: scene order kept
    todo = [r for r in runs if not is_done(runs_dir / r.name, r)]
    say(f"vibrobed-validate: profile {profile}, {len(runs)} runs "
        f"({len(runs) - len(todo)} finished, {len(todo)} to run) in {runs_dir}")
    if args.list:
        for r in runs:
            st = "done" if is_done(runs_dir / r.name, r) else "todo"
            say(f"  {st:4s}  {r.name:50s}  {','.join(r.scenes)}")
        return 0
    t_start = time.time()
    if not args.no_run and todo:
        n = len(todo)
        counter = iter(range(1, n + 1))

        def job(r: Run) -> None:
            if args.deadline and time.time() - t_start > args.deadline * 60:
                say(f"[-/{n}] {r.name}: skipped (deadline)")
                return
            i = next(counter)
            say(f"[{i}/{n}] {r.name}: start")
            rec = execute(r, runs_dir, args.scenes_file, args.nice)
            times = solver_times(solver_log(runs_dir / r.name, r))
            state = "done" if rec["ok"] else f"FAILED (rc {rec['returncode']}, see validate.log)"
            say(f"[{i}/{n}] {r.name}: {state} in {rec['allrun_wall_s']:.0f} s "
                f"(solver clock {times['clock_s']} s, cpu {times['cpu_s']} s)")

        # in order; a DEM run (two ranks) waits for the TFM runs before it and runs alone
        segment: list[Run] = []
        for r in todo + [None]:
            if r is None or r.kind == "dem":
                with cf.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
                    list(pool.map(job, segment))
                segment = []
                if r is not None:
                    job(r)
            else:
                segment.append(r)
    alpha_mf = operating_point(spec, profile).get("alpha_mf")
    records = [collect(r, runs_dir, alpha_mf, args.scenes_file) for r in runs]
    if args.reuse:
        records = reuse_records(records, args.reuse)
        say(f"vibrobed-validate: {sum('reused_from' in r for r in records)} records reused from "
            f"{args.reuse}")
    out = {"profile": profile, "profile_settings": spec["profile"][profile],
           "operating_point": operating_point(spec, profile),
           "scenes": args.scenes, "runs_dir": str(runs_dir), "runs": records}
    (runs_dir / "runs.json").write_text(json.dumps(out, indent=1))
    say(f"vibrobed-validate: {sum(r['done'] for r in records)}/{len(records)} runs finished; "
        f"records in {runs_dir / 'runs.json'}")
    if args.no_report:
        return 0
    report.write(out, args.report_dir, runs_dir)
    rc = 0 if all(r["done"] for r in records) else 1
    if not args.no_tests:
        # the report's invariants (tests/validation/test_validation_report.py of the checkout)
        env = dict(_env(), VIBROBED_VALIDATION_REPORT_DIR=str(Path(args.report_dir).resolve()))
        t = subprocess.run([sys.executable, "-m", "pytest", "-q", "-m", "validation",
                            "-p", "no:cacheprovider", str(REPORT_TESTS)],
                           cwd=REPO, env=env)
        rc = rc or t.returncode
    return rc


if __name__ == "__main__":
    sys.exit(main())
