"""vibroBed: one case's job.slurm (``vibrobed-case new --scheduler slurm``) on the local SLURM:
requeued while it runs, the job restarts the solver from the last written time and finishes
the run; ``vibrobed-case status`` follows it.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
import subprocess
import time
from pathlib import Path

import pytest

pytestmark = [pytest.mark.foam, pytest.mark.slurm]

BASE = Path(__file__).resolve().parent / "tiny.toml"
PERIOD = 0.2


def written(case: Path) -> list[float]:
    return sorted(float(p.name) for p in case.iterdir()
                  if re.fullmatch(r"[0-9.e+-]+", p.name) and float(p.name) > 0)


def written_decomposed(case: Path) -> list[float]:
    return written(case / "processor0") if (case / "processor0").is_dir() else []


# 2 ranks on 128 cells are slower than 1 (communication): a shorter run leaves the same window
@pytest.mark.parametrize("ranks, periods", [(1, 20), pytest.param(2, 4, marks=pytest.mark.mpi)])
def test_requeued_job_restarts_from_the_last_written_time(slurm_cluster, foam_env, run_foam,
                                                          tmp_path, ranks, periods):
    case = tmp_path / "bed"
    run_foam(["vibrobed-case", "new", str(BASE), "-o", str(case), "--scheduler", "slurm",
              "--set", f"run.ranks={ranks}", "--set", f"time.end_periods={periods}",
              "--set", "time.write_periods=0.5", "--set", "slurm.time=10"], cwd=tmp_path)
    script = (case / "job.slurm").read_text()
    assert "#SBATCH --requeue" in script and f"#SBATCH --ntasks={ranks}" in script
    times = written if ranks == 1 else written_decomposed
    assert "#SBATCH --time=10\n" in script
    env = {**foam_env, **slurm_cluster.env}
    job = subprocess.run(["sbatch", "--parsable", "job.slurm"], cwd=case, env=env, text=True,
                         capture_output=True, check=True).stdout.strip()
    t0 = time.monotonic()
    while not times(case):
        assert time.monotonic() - t0 < 240, "nothing written in 240 s"
        time.sleep(0.3)
    stop = times(case)[-1]
    slurm_cluster.run("scontrol", "requeue", job)
    slurm_cluster.wait_empty()
    log = (case / "log.vibratedTwoPhaseEulerFoam").read_text()
    runs = log.split("Starting time loop")
    assert len(runs) == 3, "expected the first run and one restart in the solver log"
    restarted = [float(t) for t in re.findall(r"^Time = (\S+)$", runs[2], re.M)]
    first_run = [float(t) for t in re.findall(r"^Time = (\S+)$", runs[1], re.M)]
    # the restart starts after a written time the first run reached, and finishes the run
    assert times(case)[-1] == pytest.approx(periods * PERIOD)
    assert restarted[-1] == pytest.approx(periods * PERIOD, rel=1e-9)
    start = restarted[0]
    assert any(t < start for t in times(case)) and first_run[-1] >= stop
    if ranks > 1:       # the final state reconstructed, as Allrun does
        assert written(case)[-1] == pytest.approx(periods * PERIOD)
        assert f"Running vibratedTwoPhaseEulerFoam ({ranks} processes)" in (
            case / f"slurm-{job}.out").read_text()
    assert start < first_run[-1] + 0.01
    out = (case / f"slurm-{job}.out").read_text()
    assert "restarting vibratedTwoPhaseEulerFoam from t = " in out
    proc = subprocess.run(["vibrobed-case", "status", str(case)], env=env, text=True,
                          capture_output=True, check=True)
    assert proc.stdout.split()[1] == "done" and job in proc.stdout
