"""vibroBed: the predicted CPU time of ``vibrobed-case check`` against a measured run.

The prediction's coefficients come from the tutorial at 4 mm (1 period, 1 rank). That run is
repeated here to measure this machine's speed against the fit's; then the tutorial runs at 6 mm
for 2 periods on 1 rank (about 10 s CPU), and its solver CPU time (ExecutionTime) must be within
a factor 1.5 of the prediction scaled by that speed.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from vibrobed_cases import cost, slurm
from vibrobed_cases.params import load

TUTORIAL = (Path(__file__).resolve().parents[2] / "tutorials" / "vibratedTwoPhaseEulerFoam"
            / "vibratedBed2D" / "params.toml")


def test_the_fit_reproduces_its_own_run():
    # the tutorial, 1 period on 1 rank: the run the coefficients were measured on
    p = cost.predict(load(TUTORIAL, ["run.ranks=1", "time.end_periods=1"]))
    assert p.cells == 4350
    assert p.steps == pytest.approx(742)
    assert p.cpu_seconds == pytest.approx(25.9)
    # longer runs add dt_max steps; 2 ranks (2175 cells each) at the efficiency measured there
    q = cost.predict(load(TUTORIAL, ["time.end_periods=3"]))
    assert q.steps == pytest.approx(742 + 2 * 200) and q.efficiency == pytest.approx(0.70)
    assert q.wall_seconds == pytest.approx(q.cpu_seconds / (2 * 0.70))
    assert p.efficiency == 1 and p.wall_seconds == p.cpu_seconds
    assert cost.predict(load(TUTORIAL, ['case.solver="cfd-dem"', "vibration.start=0.1"])) is None


def test_parallel_efficiency_of_the_measured_scaling():
    # the measured points (cells per rank) are reproduced, the ends are held
    for per_rank, e in zip(cost.EFFICIENCY_CELLS_PER_RANK, cost.EFFICIENCY):
        assert cost.parallel_efficiency(int(2 * per_rank), 2) == pytest.approx(e)
    assert cost.parallel_efficiency(200, 2) == pytest.approx(cost.EFFICIENCY[0])
    assert cost.parallel_efficiency(10**7, 8) == pytest.approx(cost.EFFICIENCY[-1])
    assert cost.parallel_efficiency(10**7, 1) == 1.0
    # between 3920 and 8750 cells per rank it lies between their efficiencies, at the
    # log-midpoint halfway
    mid = (3920 * 8750) ** 0.5
    assert cost.parallel_efficiency(int(round(2 * mid)), 2) == pytest.approx(
        (cost.EFFICIENCY[1] + cost.EFFICIENCY[2]) / 2, abs=1e-4)
    # the 2 mm tutorial bed (17 500 cells) on 2 ranks: wall = CPU / (2 x 0.77)
    p = cost.predict(load(TUTORIAL, ['mesh.cell_size="2 mm"']))
    assert p.cells == 17500 and p.wall_seconds == pytest.approx(p.cpu_seconds / (2 * 0.77))
    assert "77% parallel efficiency" in cost.summary_line(load(TUTORIAL, ['mesh.cell_size="2 mm"']))


def test_time_limit_warning():
    params = load(TUTORIAL, ["time.end_periods=40"])
    wall = cost.predict(params).wall_seconds
    assert cost.time_limit_warning(params, wall * 2) is None
    warning = cost.time_limit_warning(params, slurm.time_limit_seconds("00:01:00"))
    assert warning.startswith("slurm.time: the job's limit (60 s) is below the predicted")
    assert slurm.time_limit_seconds("1-02:03:04") == 86400 + 2 * 3600 + 3 * 60 + 4
    assert slurm.time_limit_seconds(90) == slurm.time_limit_seconds("90") == 5400
    assert slurm.time_limit_seconds("2-6") == 2 * 86400 + 6 * 3600
    assert slurm.time_limit_seconds("10:30") == 630


def _solver_cpu(run_foam, tmp_path, name, sets):
    """Solver CPU time (last ExecutionTime) and time steps of the tutorial run with ``sets``."""
    case = tmp_path / name
    run_foam(["vibrobed-case", "new", str(TUTORIAL), "-o", str(case), "-q",
              *[a for s in sets for a in ("--set", s)]], cwd=tmp_path)
    run_foam("nice -n 10 ./Allrun", cwd=case, timeout=600)
    log = (case / "log.vibratedTwoPhaseEulerFoam").read_text()
    return (float(re.findall(r"ExecutionTime = (\S+) s", log)[-1]),
            len(re.findall(r"^Time = ", log, re.M)))


@pytest.mark.foam
def test_prediction_within_a_factor_of_1_5(run_foam, tmp_path):
    # The coefficient c is a CPU time of the machine it was measured on; another machine (or
    # this 2-vCPU guest on another day) runs 0.8-1.8 times as long. So the fit's own run is
    # repeated here first, and the prediction is scaled by this machine's speed.
    fit_sets = ["run.ranks=1", "run.analyse=false", "time.end_periods=1"]
    fit_cpu, fit_steps = _solver_cpu(run_foam, tmp_path, "fit4mm", fit_sets)
    fit = cost.predict(load(TUTORIAL, fit_sets))
    speed = fit_cpu / fit.cpu_seconds
    sets = ["run.ranks=1", "run.analyse=false", 'mesh.cell_size="6 mm"', "time.end_periods=2"]
    cpu, steps = _solver_cpu(run_foam, tmp_path, "bed6mm", sets)
    p = cost.predict(load(TUTORIAL, sets))
    print(f"fit run, 4 mm, 1 period: {fit_cpu:.2f} s CPU in {fit_steps} steps (the fit: "
          f"{fit.cpu_seconds:.1f} s in {fit.steps:.0f}; this machine x{speed:.2f}); 6 mm, "
          f"2 periods: {cpu:.2f} s CPU in {steps} steps, predicted {p.cpu_seconds * speed:.2f} s "
          f"in {p.steps:.0f} steps (ratio {p.cpu_seconds * speed / cpu:.2f})")
    # the step counts do not depend on the machine
    assert 1 / 1.1 <= fit.steps / fit_steps <= 1.1
    assert 1 / 1.5 <= p.steps / steps <= 1.5
    assert 1 / 1.5 <= p.cpu_seconds * speed / cpu <= 1.5
