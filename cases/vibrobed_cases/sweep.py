"""vibroBed: generate, run and tabulate a set of cases over one or more parameters.

A sweep file (TOML) names a base parameter file, the parameters to vary and
how to combine them; ``run_sweep`` writes one case per combination, runs them
(one multi-rank case at a time, or several serial ones side by side, within
the machine's cores), skips cases finished earlier (marker file
``.vibrobed-sweep-done`` holding the case's parameter hash) and collects every
case's ``analysis/summary.json`` into one CSV table.  On a SLURM cluster
(``vibrobed-case sweep --scheduler slurm``) the same cases, markers and table go
through ``slurm.submit_sweep`` instead: a job array and a dependent tabulation job.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import csv
import dataclasses
import hashlib
import itertools
import json
import os
import subprocess
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from . import generator
from .params import ParamError, Params, from_raw, read_toml

MARKER = ".vibrobed-sweep-done"
SWEEP_KEYS = {"base", "output", "combine", "command", "jobs", "nice", "table", "set", "vary"}
RESOLVED_COLUMNS = ("U", "Umf", "Umf_source", "Gamma", "f_r_star", "period", "n_cells", "variant")


@dataclass
class SweepCase:
    name: str
    path: Path
    point: dict[str, Any]                  # varied key -> value
    params: Params
    digest: str
    status: str = "pending"
    seconds: float = 0.0


@dataclass
class Sweep:
    source: Path
    base: Path
    output: Path
    command: str
    jobs: int | str
    nice: int
    table: Path
    cases: list[SweepCase] = field(default_factory=list)


def _labels(keys: list[str]) -> dict[str, str]:
    """Short case-name labels: the key's last part, the full key where two collide."""
    leaves = [k.split(".")[-1] for k in keys]
    return {k: (leaf if leaves.count(leaf) == 1 else k.replace(".", "-"))
            for k, leaf in zip(keys, leaves)}


def _label(label: str, value: Any) -> str:
    text = generator._num(value, 6) if isinstance(value, (int, float)) and not isinstance(
        value, bool) else str(value)
    return f"{label}-{text}".replace("/", "_").replace(" ", "")


def load_sweep(path: str | Path, overrides: list[str] | None = None) -> Sweep:
    path = Path(path)
    raw = read_toml(path)
    problems = [f"{k}: unknown sweep key (known: {', '.join(sorted(SWEEP_KEYS))})"
                for k in raw if k not in SWEEP_KEYS]
    if "base" not in raw or not isinstance(raw.get("base"), str):
        problems.append("base: the sweep needs base = \"<parameter file>\"")
    vary = raw.get("vary", {})
    if not isinstance(vary, dict) or not vary:
        problems.append("vary: the sweep needs a [vary] table of \"section.key\" = [values]")
        vary = {}
    for k, vals in vary.items():
        if not isinstance(vals, list) or not vals:
            problems.append(f"vary.{k}: expected a non-empty array of values")
    combine = raw.get("combine", "product")
    if combine not in ("product", "zip"):
        problems.append(f"combine: must be 'product' or 'zip' (got {combine!r})")
    elif combine == "zip" and len({len(v) for v in vary.values() if isinstance(v, list)}) > 1:
        problems.append("combine: 'zip' needs [vary] arrays of equal length")
    jobs = raw.get("jobs", "auto")
    if not (jobs == "auto" or (isinstance(jobs, int) and not isinstance(jobs, bool) and jobs > 0)):
        problems.append(f"jobs: must be 'auto' or a positive integer (got {jobs!r})")
    if problems:
        raise ParamError(problems, str(path))

    here = path.parent
    base = (here / raw["base"]).resolve()
    sweep = Sweep(source=path, base=base, output=(here / raw.get("output", path.stem)),
                  command=str(raw.get("command", "./Allrun")), jobs=jobs,
                  nice=int(raw.get("nice", 10)), table=here / raw.get("table", f"{path.stem}.csv"))
    base_raw = read_toml(base)
    fixed = [f"{k}={_tomlvalue(v)}" for k, v in raw.get("set", {}).items()] + list(overrides or [])
    keys = list(vary)
    labels = _labels(keys)
    combos = (zip(*vary.values()) if combine == "zip" else itertools.product(*vary.values()))
    problems = []
    for combo in combos:
        point = dict(zip(keys, combo))
        name = "_".join(_label(labels[k], v) for k, v in point.items())
        sets = fixed + [f"{k}={_tomlvalue(v)}" for k, v in point.items()]
        try:
            params = from_raw(base_raw, sets, f"{base} ({name})", base.parent)
        except ParamError as err:
            problems.extend(f"[{name}] {p}" for p in err.problems)
            continue
        digest = case_digest(params)
        sweep.cases.append(SweepCase(name, sweep.output / name, point, params, digest))
    if problems:
        raise ParamError(problems, str(path))
    return sweep


def case_digest(params: Params) -> str:
    """Hash of the case's files; the batch-job settings ([slurm]) do not change a case."""
    files = generator.case_files(dataclasses.replace(
        params, values={k: v for k, v in params.values.items() if k != "slurm"}))
    return hashlib.sha256("".join(f"{k}\n{t}" for k, t in sorted(files.items())).encode()
                          ).hexdigest()[:16]


def _tomlvalue(v: Any) -> str:
    return generator._toml(v)


def is_finished(case: SweepCase) -> bool:
    marker = case.path / MARKER
    if not marker.exists():
        return False
    try:
        return json.loads(marker.read_text()).get("digest") == case.digest
    except ValueError:
        return False


def _jobs(sweep: Sweep) -> int:
    if sweep.jobs != "auto":
        return int(sweep.jobs)
    cores = os.cpu_count() or 1
    ranks = max(c.params.values["run"]["ranks"] for c in sweep.cases) if sweep.cases else 1
    return max(1, cores // ranks)


def run_sweep(sweep: Sweep, dry_run: bool = False,
              say: Callable[[str], None] = lambda s: print(s, flush=True)) -> Path:
    """Generate and run every case not finished yet, then write the table."""
    total = len(sweep.cases)
    jobs = _jobs(sweep)
    todo = [c for c in sweep.cases if not is_finished(c)]
    for c in sweep.cases:
        if c not in todo:
            c.status = "done (earlier)"
    say(f"sweep {sweep.source.name}: {total} cases, {total - len(todo)} finished earlier, "
        f"{len(todo)} to run, {jobs} at a time ({sweep.output})")
    lock = threading.Lock()
    counter = itertools.count(total - len(todo) + 1)

    def one(case: SweepCase) -> None:
        generator.write_case(case.params, case.path, force=True)
        (case.path / MARKER).unlink(missing_ok=True)
        if dry_run:
            case.status = "generated"
            return
        ranks = case.params.values["run"]["ranks"]
        with lock:
            say(f"[start] {case.name} ({ranks} rank{'s' if ranks > 1 else ''})")
        log = case.path / "sweep.log"
        cmd = f"{'./Allclean > /dev/null 2>&1; ' if (case.path / 'Allclean').exists() else ''}" \
              f"{sweep.command}"
        rc, case.seconds = run_command(case.path, cmd, sweep.nice, log)
        ok = rc == 0 and not _failed_logs(case.path)
        case.status = "done" if ok else f"failed (exit {rc}, see {log})"
        if ok:
            (case.path / MARKER).write_text(json.dumps(
                {"digest": case.digest, "seconds": round(case.seconds, 1)}) + "\n")
        with lock:
            say(f"[{next(counter)}/{total}] {case.name}: {case.status} "
                f"in {case.seconds:.0f} s")

    try:
        if jobs == 1:
            for case in todo:
                one(case)
        else:
            with ThreadPoolExecutor(max_workers=jobs) as pool:
                list(pool.map(one, todo))
    finally:
        table = write_table(sweep)
    failed = [c.name for c in sweep.cases if c.status.startswith("failed")]
    say(f"table: {table} ({len(sweep.cases)} rows)" + (f"; failed: {', '.join(failed)}"
                                                        if failed else ""))
    return table


def run_command(path: Path, command: str, nice: int, log: Path) -> tuple[int, float]:
    """Run a shell command in a case folder (under ``nice`` unless 0), all output to ``log``;
    returns the exit status and the wall time in seconds."""
    if nice:
        command = f"nice -n {nice} sh -c {_shquote(command)}"
    t0 = time.monotonic()
    with open(log, "w") as fh:
        rc = subprocess.call(["bash", "-c", command], cwd=path, stdout=fh,
                             stderr=subprocess.STDOUT)
    return rc, time.monotonic() - t0


def _shquote(s: str) -> str:
    return "'" + s.replace("'", "'\\''") + "'"


def _failed_logs(path: Path) -> bool:
    """A RunFunctions log with a FOAM FATAL in it marks a failed run."""
    for log in path.glob("log.*"):
        if log.name == "sweep.log":
            continue
        try:
            if "FOAM FATAL" in log.read_text(errors="replace"):
                return True
        except OSError:
            pass
    return False


def _flatten(prefix: str, value: Any, out: dict[str, Any]) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _flatten(f"{prefix}.{k}" if prefix else str(k), v, out)
    elif isinstance(value, (list, tuple)):
        if all(isinstance(x, (int, float)) for x in value) and len(value) <= 4:
            out[prefix] = " ".join(str(x) for x in value)
    else:
        out[prefix] = value


def write_table(sweep: Sweep) -> Path:
    rows: list[dict[str, Any]] = []
    for c in sweep.cases:
        row: dict[str, Any] = {"case": c.name, "status": c.status if c.status != "pending"
                               else ("done (earlier)" if is_finished(c) else "not run")}
        row.update(c.point)
        for k in RESOLVED_COLUMNS:
            row[k] = c.params.resolved[k]
        summary = c.path / "analysis" / "summary.json"
        if summary.exists():
            try:
                _flatten("", json.loads(summary.read_text()), row)
            except ValueError:
                row["summary"] = "unreadable"
        rows.append(row)
    columns: list[str] = []
    for row in rows:
        columns.extend(k for k in row if k not in columns)
    sweep.table.parent.mkdir(parents=True, exist_ok=True)
    with open(sweep.table, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)
    return sweep.table

