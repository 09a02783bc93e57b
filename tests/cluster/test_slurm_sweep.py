"""vibroBed: a sweep through a real (local, one-node) SLURM: job array, dependent table job,
a case cancelled while the other finishes, resubmission of the cancelled case only (it restarts
from its last written time), final table with both.

Two 1-rank cases of the tiny bed tests/cluster/tiny.toml (8 x 16 cells): 3 periods (about 5 s
with the analysis) and 20 periods (long enough to cancel it once it has written a time).

License: GPL-3.0-or-later
"""
from __future__ import annotations

import csv
import json
import math
import os
import re
import subprocess
import time
from pathlib import Path

import pytest

pytestmark = [pytest.mark.foam, pytest.mark.slurm]

BASE = Path(__file__).resolve().parent / "tiny.toml"
SHORT, LONG = "end_periods-3", "end_periods-20"
PERIOD = 0.2                      # s, 5 Hz


def sweep(cluster, foam_env: dict[str, str], sweep_file: Path, *args: str) -> str:
    proc = subprocess.run(["vibrobed-case", "sweep", str(sweep_file), "--scheduler", "slurm",
                           *args], env={**foam_env, **cluster.env}, capture_output=True,
                          text=True, timeout=120, cwd=sweep_file.parent)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return proc.stdout


def status(cluster, foam_env: dict[str, str], folder: Path) -> dict[str, str]:
    proc = subprocess.run(["vibrobed-case", "status", str(folder)], capture_output=True,
                          env={**foam_env, **cluster.env}, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return {line.split()[0]: line.split()[1] for line in proc.stdout.splitlines()[:-1]}


def written_times(case: Path) -> list[float]:
    return sorted(float(p.name) for p in case.iterdir()
                  if re.fullmatch(r"[0-9.e+-]+", p.name) and float(p.name) > 0)


def table(path: Path) -> dict[str, dict[str, str]]:
    return {row["case"]: row for row in csv.DictReader(open(path))}


def test_sweep_on_slurm_cancel_and_resume(slurm_cluster, foam_env, tmp_path):
    sweep_file = tmp_path / "length.toml"
    sweep_file.write_text(f"""
base = "{BASE}"
output = "cases"
[set]
"run.ranks" = 1
"run.analyse" = true
"time.frames_per_period" = 4
"time.write_periods" = 0.5
"analysis.spin_up_periods" = 0
"slurm.time" = "00:10:00"
"slurm.extra" = ["--comment=vibrobed-test"]
[vary]
"time.end_periods" = [3, 20]
""")
    out = sweep(slurm_cluster, foam_env, sweep_file)
    assert "2 to submit" in out, out
    cases = tmp_path / "cases"
    short, long = cases / SHORT, cases / LONG
    script = (cases / "slurm" / "run-1.sbatch").read_text()
    assert "#SBATCH --array=0-1" in script and "#SBATCH --ntasks=1" in script
    assert "#SBATCH --time=00:10:00" in script and "#SBATCH --comment=vibrobed-test" in script
    assert "#SBATCH --dependency=afterany:" in (cases / "slurm" / "tabulate-1.sbatch").read_text()
    long_job = json.loads((long / ".vibrobed-job-submitted").read_text())["job"]

    # cancel the long case once it has written a time after 0 (a restart point)
    t0 = time.monotonic()
    while not written_times(long):
        assert time.monotonic() - t0 < 240, "the long case wrote nothing in 240 s"
        assert long_job in slurm_cluster.jobs(), "the long case left the queue unfinished"
        time.sleep(0.3)
    slurm_cluster.run("scancel", long_job)
    slurm_cluster.wait_empty()
    first = status(slurm_cluster, foam_env, cases)
    assert first == {SHORT: "done", LONG: "cancelled"}, first
    rows = table(tmp_path / "length.csv")
    assert rows[SHORT]["status"] == "done" and rows[LONG]["status"].startswith("cancelled")
    r_short = float(rows[SHORT]["correlation.r.2T.mean"])
    assert -1 <= r_short <= 1
    assert not rows[LONG].get("correlation.r.2T.mean")
    restart_from = written_times(long)[-1]
    assert restart_from < 20 * PERIOD
    short_log = short / "log.vibratedTwoPhaseEulerFoam"
    stamp = short_log.stat().st_mtime_ns

    # resubmit: only the cancelled case goes, and it restarts from its last written time
    out = sweep(slurm_cluster, foam_env, sweep_file)
    assert "1 finished" in out and "1 to submit" in out, out
    assert f"[resubmitted] {LONG}" in out and SHORT not in out.split("to submit")[1]
    assert f"'{cases}/{SHORT}'" not in (cases / "slurm" / "run-2.sbatch").read_text()
    assert str(long) in (cases / "slurm" / "run-2.sbatch").read_text()
    slurm_cluster.wait_empty()
    assert short_log.stat().st_mtime_ns == stamp, "the finished case ran again"
    log = (long / "log.vibratedTwoPhaseEulerFoam").read_text()
    assert log.count("Starting time loop") == 2          # first job + restart, appended
    steps = [float(t) for t in re.findall(r"^Time = (\S+)$", log, re.M)]
    assert steps[-1] == pytest.approx(20 * PERIOD, rel=1e-9)
    restarted = log.split("Starting time loop")[2]
    first_step = float(re.search(r"^Time = (\S+)$", restarted, re.M).group(1))
    assert restart_from < first_step < restart_from + 0.01
    assert any(f"restarting vibratedTwoPhaseEulerFoam from t = {restart_from:g}" in p.read_text()
               for p in (cases / "slurm" / "logs").glob("*.out"))
    assert status(slurm_cluster, foam_env, cases) == {SHORT: "done", LONG: "done"}
    rows = table(tmp_path / "length.csv")
    assert {r["status"] for r in rows.values()} == {"done"}
    for name in (SHORT, LONG):
        assert -1 <= float(rows[name]["correlation.r.2T.mean"]) <= 1
        assert int(rows[name]["frames"]) >= 4 * 3
    assert float(rows[SHORT]["correlation.r.2T.mean"]) == r_short

    # a third call submits nothing
    out = sweep(slurm_cluster, foam_env, sweep_file)
    assert "nothing to submit" in out and not (cases / "slurm" / "run-3.sbatch").exists()
