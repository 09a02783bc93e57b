"""vibroBed: cases and sweeps as SLURM batch jobs.

``job_script`` renders a case's ``job.slurm`` (``#SBATCH`` lines from the
``[slurm]`` section, ``run.ranks`` tasks; the case's own Allrun on a first run,
a restart of the solver from the last written time when the job is requeued or
resubmitted).  ``submit_sweep`` sends the cases of a sweep that are neither
finished nor queued as one job array per distinct resource request, and a
tabulation job that depends on them (``--dependency=afterany``).  The state of a
case (``case_state``) comes from the queue (squeue, then sacct or scontrol for
jobs that have left it) and from the case's own markers:

``.vibrobed-sweep-done``    the sweep's record of a finished case (parameter digest)
``.vibrobed-job``           ``<state> <job id> <unix time> [exit]`` written by job.slurm
``.vibrobed-job-submitted`` JSON: job id, digest and time of the last submission
``.vibrobed-job-fresh``     ask job.slurm to clean the case first (failed or changed case)

The sweep folder keeps the generated scripts, the job logs and ``slurm/sweep.json``
(the sweep file, its overrides and every submission).  foamlib's ``FoamCase``
reads the case's progress (latest written time against endTime).

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import jinja2

from . import generator
from .params import Params
from .schema import SCHEMA
from .sweep import MARKER, Sweep, SweepCase, load_sweep, write_table

TEMPLATE_DIR = Path(__file__).parent / "templates" / "slurm"
JOB_FILE = "job.slurm"
STATE_FILE = ".vibrobed-job"
SUBMITTED_FILE = ".vibrobed-job-submitted"
FRESH_FILE = ".vibrobed-job-fresh"
MANIFEST = "sweep.json"
#: SLURM job states (squeue %T, sacct State, scontrol JobState) -> our states
QUEUED = {"PENDING": "pending", "CONFIGURING": "pending", "REQUEUED": "pending",
          "REQUEUE_HOLD": "pending", "REQUEUE_FED": "pending", "SUSPENDED": "pending",
          "RESV_DEL_HOLD": "pending", "RUNNING": "running", "COMPLETING": "running",
          "SIGNALING": "running", "STAGE_OUT": "running", "RESIZING": "running"}
ENDED = {"COMPLETED": "done", "FAILED": "failed", "OUT_OF_MEMORY": "failed",
         "BOOT_FAIL": "failed", "CANCELLED": "cancelled", "TIMEOUT": "cancelled",
         "PREEMPTED": "cancelled", "NODE_FAIL": "cancelled", "DEADLINE": "cancelled",
         "REVOKED": "cancelled"}
STATES = ("pending", "running", "done", "failed", "cancelled", "not submitted")


class SlurmError(RuntimeError):
    """A SLURM command failed or is missing; the message says which and why."""


# ---------------------------------------------------------------------------
# settings and scripts
# ---------------------------------------------------------------------------
def settings(values: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The [slurm] section with its defaults (the section is optional)."""
    out = {k: (list(key.default) if isinstance(key.default, list) else key.default)
           for k, key in SCHEMA["slurm"].keys.items()}
    out.update(values.get("slurm", {}))
    return out


def time_limit_seconds(value: str | int) -> float:
    """A SLURM time limit in seconds: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS."""
    if isinstance(value, int):
        return 60.0 * value
    days, _, rest = value.strip().rpartition("-")
    parts = [int(x) for x in rest.split(":")]
    if days:
        parts += [0] * (3 - len(parts))
        h, m, sec = parts
        return 86400.0 * int(days) + 3600.0 * h + 60.0 * m + sec
    if len(parts) == 1:
        return 60.0 * parts[0]
    if len(parts) == 2:
        return 60.0 * parts[0] + parts[1]
    return 3600.0 * parts[0] + 60.0 * parts[1] + parts[2]


def default_environment() -> str:
    """The shell line that loads OpenFOAM and vibroBed in a job: the etc/bashrc of this
    vibroBed (``$VIBROBED_DIR`` when it is set, else the checkout this package lives in)."""
    root = os.environ.get("VIBROBED_DIR") or str(Path(__file__).resolve().parents[2])
    return f". {_shquote(str(Path(root) / 'etc' / 'bashrc'))}"


def _shquote(s: str) -> str:
    return s if all(c.isalnum() or c in "/._-+" for c in s) else "'" + s.replace(
        "'", "'\\''") + "'"


def _environment(s: dict[str, Any]) -> str:
    return s["environment"] or default_environment()


def _jinja() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                             trim_blocks=True, lstrip_blocks=True, autoescape=False)
    env.filters["n"] = generator._num
    return env


def job_name(name: str) -> str:
    return "vb-" + "".join(c if c.isalnum() or c in "._-" else "_" for c in name)[:60]


def job_script(params: Params, case_dir: str | Path) -> str:
    """The text of the case's job.slurm."""
    case_dir = Path(case_dir).resolve()
    s = settings(params.values)
    return _jinja().get_template(JOB_FILE).render(
        p=params.values, r=params.resolved, s=s, case_dir=str(case_dir),
        job_name=job_name(case_dir.name), environment=_environment(s))


def write_job(params: Params, case_dir: str | Path) -> Path:
    target = Path(case_dir) / JOB_FILE
    target.write_text(job_script(params, case_dir))
    target.chmod(target.stat().st_mode | 0o111)
    return target


def header_key(params: Params) -> str:
    """Cases with the same key can share one job array (same resources, same #SBATCH lines)."""
    s = settings(params.values)
    return json.dumps({"ranks": params.values["run"]["ranks"], **s}, sort_keys=True)


# ---------------------------------------------------------------------------
# the queue
# ---------------------------------------------------------------------------
def available() -> bool:
    return all(shutil.which(c) for c in ("sbatch", "squeue"))


def _run(cmd: list[str], timeout: float = 60) -> subprocess.CompletedProcess:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                              stdin=subprocess.DEVNULL)
    except FileNotFoundError:
        raise SlurmError(f"{cmd[0]} not found: is this a SLURM login node? (Debian: "
                         "apt-get install slurm-client)") from None


def sbatch(script: Path) -> str:
    """Submit a batch script; returns the job id."""
    proc = _run(["sbatch", "--parsable", str(script)])
    if proc.returncode != 0:
        raise SlurmError(f"sbatch {script} failed: {(proc.stderr or proc.stdout).strip()}")
    return proc.stdout.strip().split(";")[0]


def queue() -> dict[str, str]:
    """Job id (array tasks as <array>_<task>) -> SLURM state of the jobs in the queue."""
    if shutil.which("squeue") is None:
        return {}
    proc = _run(["squeue", "-h", "-r", "-o", "%i|%T"])
    if proc.returncode != 0:
        raise SlurmError(f"squeue failed: {(proc.stderr or proc.stdout).strip()}")
    out: dict[str, str] = {}
    for line in proc.stdout.splitlines():
        if "|" in line:
            job, state = line.split("|", 1)
            out[job.strip()] = state.strip()
    return out


def queue_or_empty(say: Callable[[str], None] = lambda s: print(s, file=sys.stderr)
                  ) -> dict[str, str]:
    """The queue, or nothing (with a note) where SLURM is missing or does not answer:
    the states then come from the cases' markers alone."""
    if not available():
        return {}
    try:
        return queue()
    except SlurmError as err:
        say(f"note: {err}; states from the cases' markers only")
        return {}


def ended_state(job: str) -> str | None:
    """The final SLURM state of a job no longer queued: sacct, else scontrol (which knows
    jobs for MinJobAge after they end), else None."""
    if shutil.which("sacct"):
        proc = _run(["sacct", "-n", "-X", "-P", "-j", job, "-o", "JobID,State"])
        if proc.returncode == 0:
            for line in proc.stdout.splitlines():
                jid, _, state = line.partition("|")
                if jid.strip() == job and state.strip():
                    return state.split()[0]
    if shutil.which("scontrol"):
        proc = _run(["scontrol", "-o", "show", "job", job])
        if proc.returncode == 0:
            for word in proc.stdout.split():
                if word.startswith("JobState="):
                    return word.split("=", 1)[1]
    return None


# ---------------------------------------------------------------------------
# where a case stands
# ---------------------------------------------------------------------------
@dataclass
class CaseState:
    state: str                 # one of STATES
    job: str = ""
    detail: str = ""
    progress: str = ""

    def __str__(self) -> str:
        return self.state + (f" ({self.detail})" if self.detail else "")


def _read_json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text())
        return data if isinstance(data, dict) else {}
    except (OSError, ValueError):
        return {}


def _job_marker(case: Path) -> tuple[str, str, str]:
    """(state, job id, exit status) of job.slurm's marker, or empty strings."""
    try:
        words = (case / STATE_FILE).read_text().split()
    except OSError:
        return "", "", ""
    return (words[0] if words else "", words[1] if len(words) > 1 else "",
            words[3] if len(words) > 3 else "")


def progress(case: Path) -> str:
    """Latest written time / endTime of the case (decomposed or not), read with foamlib."""
    from foamlib import FoamCase
    try:
        fc = FoamCase(case)
        end = float(fc.control_dict["endTime"])
        times = FoamCase(case / "processor0") if (case / "processor0").is_dir() else fc
        latest = max((t.time for t in times), default=0.0)
    except Exception:  # an unreadable or half-written case: no progress to show
        return ""
    return f"t = {latest:g} / {end:g} s"


def case_state(case: Path, digest: str | None, jobs: dict[str, str]) -> CaseState:
    """Where a case stands: queue first, then the case's markers, then sacct/scontrol."""
    submitted = _read_json(case / SUBMITTED_FILE)
    marked, marked_job, rc = _job_marker(case)
    job = marked_job if marked_job and marked_job != "local" else str(submitted.get("job", ""))
    if digest is not None:
        record = _read_json(case / MARKER)
        if record.get("digest") == digest:
            return CaseState("done", str(record.get("job", job)), progress=progress(case))
    elif marked == "done" or (case / MARKER).exists():
        return CaseState("done", job, progress=progress(case))
    sub_job = str(submitted.get("job", ""))
    for candidate in dict.fromkeys(j for j in (sub_job, job) if j):
        if candidate in jobs:
            ours = QUEUED.get(jobs[candidate], "running")
            theirs = jobs[candidate].lower()
            return CaseState(ours, candidate, "" if theirs == ours else theirs, progress(case))
    if digest is not None and submitted and submitted.get("digest") != digest:
        return CaseState("not submitted", job, "parameters changed since the last submission")
    if marked == "failed":
        return CaseState("failed", job, f"exit {rc}" if rc else "", progress(case))
    if marked in ("running", "cancelled", "done") or submitted:
        final = ended_state(job) if job else None
        if final is not None and ENDED.get(final) in ("failed", "cancelled"):
            return CaseState(ENDED[final], job, "" if final.lower() == ENDED[final]
                             else final.lower(), progress(case))
        if marked == "cancelled":
            return CaseState("cancelled", job, "", progress(case))
        if marked == "running":
            return CaseState("cancelled", job, "the job ended before the case finished",
                             progress(case))
        if marked == "done":      # job.slurm finished, the array task did not record it
            return CaseState("failed", job, "not recorded as finished", progress(case))
        return CaseState("cancelled", job, "left the queue before it started")
    return CaseState("not submitted")


# ---------------------------------------------------------------------------
# sweeps
# ---------------------------------------------------------------------------
def _manifest_path(output: Path) -> Path:
    return output / "slurm" / MANIFEST


def submit_sweep(sweep: Sweep, overrides: list[str] | None = None, dry_run: bool = False,
                 say: Callable[[str], None] = lambda s: print(s, flush=True)) -> list[str]:
    """Generate and submit every case neither finished nor queued; returns the job ids
    (arrays, then the tabulation job).  A cancelled case whose parameters are unchanged
    restarts from its last written time; a failed or changed one starts afresh."""
    output = sweep.output.resolve()
    if not dry_run and not available():
        raise SlurmError("sbatch/squeue not found: --scheduler slurm needs a SLURM login node "
                         "(or use the default --scheduler local)")
    # a real submission must know the queue (or it would submit a queued case twice)
    jobs = queue_or_empty(say) if dry_run else queue()
    todo: list[SweepCase] = []
    states: dict[str, CaseState] = {}
    for c in sweep.cases:
        st = case_state(c.path, c.digest, jobs) if c.path.exists() else CaseState("not submitted")
        states[c.name] = st
        if st.state not in ("done", "pending", "running"):
            todo.append(c)
    queued = sum(states[c.name].state in ("pending", "running") for c in sweep.cases)
    done = sum(states[c.name].state == "done" for c in sweep.cases)
    say(f"sweep {sweep.source.name}: {len(sweep.cases)} cases, {done} finished, {queued} "
        f"queued, {len(todo)} to submit ({output})")
    for c in todo:
        st = states[c.name]
        previous = _read_json(c.path / SUBMITTED_FILE)
        restart = st.state == "cancelled" and previous.get("digest") == c.digest
        generator.write_case(c.params, c.path, force=True)
        write_job(c.params, c.path)
        (c.path / MARKER).unlink(missing_ok=True)
        if restart:
            (c.path / FRESH_FILE).unlink(missing_ok=True)
        else:
            (c.path / FRESH_FILE).write_text("")
        c.status = "generated" if dry_run else ("resubmitted" if restart else "submitted")
    if not todo:
        for c in sweep.cases:
            c.status = str(states[c.name])
        table = write_table(sweep)
        say(f"nothing to submit; table: {table}")
        return []
    logs = output / "slurm" / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    manifest = _read_json(_manifest_path(output)) or {"sweep": str(sweep.source.resolve()),
                                                      "submissions": []}
    manifest["sweep"] = str(sweep.source.resolve())
    manifest["overrides"] = list(overrides or [])
    rnd = len(manifest["submissions"]) + 1
    env = _jinja()
    groups: dict[str, list[SweepCase]] = {}
    for c in todo:
        groups.setdefault(header_key(c.params), []).append(c)
    arrays: list[str] = []
    scripts: list[tuple[Path, list[SweepCase]]] = []
    for g, cases in enumerate(groups.values(), start=1):
        s = settings(cases[0].params.values)
        script = output / "slurm" / f"run-{rnd}" f"{'-' + str(g) if len(groups) > 1 else ''}.sbatch"
        script.write_text(env.get_template("run-array.sbatch").render(
            sweep_name=sweep.source.stem, round=rnd, cases=[
                {"path": str(c.path.resolve()), "digest": c.digest} for c in cases],
            s=s, tasks=cases[0].params.values["run"]["ranks"], log_dir=str(logs),
            job_name=job_name(sweep.source.stem)))
        scripts.append((script, cases))
    if dry_run:
        for script, cases in scripts:
            say(f"[dry run] {script} ({len(cases)} case(s)) not submitted")
        return []
    for script, cases in scripts:
        array = sbatch(script)
        arrays.append(array)
        for i, c in enumerate(cases):
            (c.path / STATE_FILE).unlink(missing_ok=True)
            (c.path / SUBMITTED_FILE).write_text(json.dumps(
                {"job": f"{array}_{i}", "digest": c.digest, "time": round(time.time())}) + "\n")
            say(f"[{c.status}] {c.name}: job {array}_{i}")
    s = settings(todo[0].params.values)
    s = {**s, "time": s["table_time"]}
    table_script = output / "slurm" / f"tabulate-{rnd}.sbatch"
    table_script.write_text(env.get_template("tabulate.sbatch").render(
        sweep_name=sweep.source.stem, round=rnd, after=arrays, table=str(sweep.table.resolve()),
        s=s, log_dir=str(logs), job_name=job_name(sweep.source.stem) + "-table",
        environment=_environment(s), python=sys.executable, sweep_dir=str(output)))
    table_job = sbatch(table_script)
    say(f"table job {table_job} after {', '.join(arrays)}: writes {sweep.table}")
    manifest["submissions"].append({"round": rnd, "arrays": arrays, "table_job": table_job,
                                    "cases": [c.name for c in todo],
                                    "time": round(time.time())})
    _manifest_path(output).write_text(json.dumps(manifest, indent=2) + "\n")
    return [*arrays, table_job]


def load_manifest_sweep(sweep_dir: str | Path) -> Sweep:
    """The sweep a sweep folder was submitted from (its sweep.json)."""
    manifest = _read_json(_manifest_path(Path(sweep_dir)))
    if not manifest.get("sweep"):
        raise SlurmError(f"{_manifest_path(Path(sweep_dir))}: not found or unreadable (not a "
                         "sweep submitted with --scheduler slurm)")
    return load_sweep(manifest["sweep"], manifest.get("overrides", []))


def sweep_states(sweep: Sweep) -> dict[str, CaseState]:
    jobs = queue_or_empty()
    return {c.name: (case_state(c.path, c.digest, jobs) if c.path.exists()
                     else CaseState("not submitted")) for c in sweep.cases}


def tabulate(sweep_dir: str | Path) -> Path:
    """The table of a submitted sweep, each row with the case's state (the tabulation job)."""
    sweep = load_manifest_sweep(sweep_dir)
    states = sweep_states(sweep)
    for c in sweep.cases:
        c.status = str(states[c.name])
    return write_table(sweep)


def status_rows(path: str | Path) -> list[tuple[str, CaseState]]:
    """(case, state) of a sweep folder (submitted or local), or of one case folder."""
    path = Path(path)
    if _manifest_path(path).exists():
        sweep = load_manifest_sweep(path)
        states = sweep_states(sweep)
        return [(c.name, states[c.name]) for c in sweep.cases]
    jobs = queue_or_empty()
    if (path / "vibrobed-case.json").exists():
        return [(path.name, case_state(path, None, jobs))]
    cases = sorted(p for p in path.iterdir() if (p / "vibrobed-case.json").exists()) \
        if path.is_dir() else []
    if not cases:
        raise SlurmError(f"{path}: neither a sweep folder nor a vibrobed-case case")
    return [(c.name, case_state(c, None, jobs)) for c in cases]


def main(argv: list[str] | None = None) -> int:
    """``python -m vibrobed_cases.slurm tabulate SWEEP_DIR`` (the sweep's table job)."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2 or args[0] != "tabulate":
        print("usage: python -m vibrobed_cases.slurm tabulate SWEEP_DIR", file=sys.stderr)
        return 2
    table = tabulate(args[1])
    print(f"table: {table}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
