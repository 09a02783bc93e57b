"""vibroBed benchmarks of vibratedTwoPhaseEulerFoam (report figures, not
tests): run time against the stock twoPhaseEulerFoam on the fluidisedBed
tutorial, and time per simulated second of a vibrated bed at the paper's
operating point on 1 and 2 ranks.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
import shutil
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "solvers"))
from tfm_cases import (BedCase, prepare, sinusoidal,  # noqa: E402
                       tutorial_dir, write_case)

pytestmark = [pytest.mark.benchmark, pytest.mark.foam]


def _tutorial(dst: Path, env, end_time: float, solve_energy: bool | None):
    shutil.copytree(tutorial_dir(env), dst)
    cd = dst / "system" / "controlDict"
    text = cd.read_text()
    for key, val in [("endTime", end_time), ("writeInterval", end_time)]:
        text = re.sub(rf"^{key}\s+[^;]+;", f"{key} {val};", text, flags=re.M)
    cd.write_text(text)
    if solve_energy is not None:
        fv = dst / "system" / "fvSolution"
        fv.write_text(re.sub(r"(PIMPLE\s*\{)",
                             rf"\g<1>\n    solveEnergy {'yes' if solve_energy else 'no'};",
                             fv.read_text(), count=1))
    return dst


def _timed(run_foam, cmd: str, cwd: Path, log: str) -> float:
    t0 = time.perf_counter()
    run_foam(cmd, cwd=cwd, log=log, timeout=3600)
    return time.perf_counter() - t0


def _cpu_time(log: Path) -> float:
    """Last ExecutionTime (CPU seconds of the solver) in an OpenFOAM log."""
    times = re.findall(r"ExecutionTime = ([0-9.eE+-]+) s", log.read_text())
    return float(times[-1])


def test_runtime_ratio_against_stock(foam_env, run_foam, tmp_path):
    """fluidisedBed, 200 steps: stock, ours (energy), ours (solveEnergy no).
    The three runs alternate, best of `repeats` is kept (shared machine)."""
    steps, repeats = 200, 3
    end = steps * 2e-4
    cases = {
        "stock": (_tutorial(tmp_path / "stock", foam_env, end, None),
                  "twoPhaseEulerFoam"),
        "ours": (_tutorial(tmp_path / "ours", foam_env, end, None),
                 "vibratedTwoPhaseEulerFoam"),
        "ours_isothermal": (_tutorial(tmp_path / "iso", foam_env, end, False),
                            "vibratedTwoPhaseEulerFoam"),
    }
    for case, _ in cases.values():
        prepare(case, run_foam)
    best = {k: float("inf") for k in cases}
    cpu = {k: float("inf") for k in cases}
    for r in range(repeats):
        for name, (case, app) in cases.items():
            log = f"log.{app}.{r}"
            best[name] = min(best[name], _timed(
                run_foam, f"nice -n 10 {app}", case, log))
            cpu[name] = min(cpu[name], _cpu_time(case / log))
    for label, t in (("wall", best), ("cpu", cpu)):
        print(f"\nBENCHMARK fluidisedBed {steps} steps, best of {repeats} "
              f"({label}): stock {t['stock']:.2f} s, ours {t['ours']:.2f} s, "
              f"ours solveEnergy-no {t['ours_isothermal']:.2f} s; "
              f"ours/stock = {t['ours'] / t['stock']:.3f}, "
              f"stock/isothermal = {t['stock'] / t['ours_isothermal']:.2f}x")
    assert all(v < float("inf") for v in cpu.values())


def _operating_point(env, dst: Path, periods: float, model: str) -> Path:
    """The default bed: 0.2 x 0.35 m, h0 0.10 m, 238 um, 2500 kg/m3,
    U = 1.4 x 0.046 m/s, 5 Hz, 4.5 mm; 5 mm cells, isothermal."""
    libs = (["libvibroBedFrictionalStressModels.so"]
            if model == "GuoBoyce" else [])
    return write_case(dst, env, BedCase(
        width=0.2, height=0.35, nx=40, ny=70, bed_height=0.10,
        alpha_bed=0.58, inlet_velocity=1.4 * 0.046, d_p=238e-6, rho_p=2500,
        end_time=periods / 5.0, delta_t=2e-4, adjust_time_step=True,
        max_co=0.3, write_interval=0.1, frame=sinusoidal(4.5e-3, 5.0),
        min_steps_per_period=200, solve_energy=False, bed_monitor=True,
        kinetic_theory=model, alpha_max=0.63, extra_libs=libs))


@pytest.mark.slow
@pytest.mark.mpi
def test_operating_point_time_per_simulated_second(foam_env, run_foam,
                                                   tmp_path):
    # 3 periods serial (the bed runs several periods), 1 period on 2 ranks
    periods_of = {1: 3.0, 2: 1.0}
    lib = Path(foam_env["FOAM_USER_LIBBIN"]) / \
        "libvibroBedFrictionalStressModels.so"
    model = "GuoBoyce" if lib.exists() else "JohnsonJackson"
    out = []
    for n in (1, 2):
        periods = periods_of[n]
        case = _operating_point(foam_env, tmp_path / f"np{n}", periods, model)
        prepare(case, run_foam, np_ranks=n)
        cmd = ("nice -n 10 vibratedTwoPhaseEulerFoam" if n == 1 else
               f"nice -n 10 vibrobed-mpirun -np {n} vibratedTwoPhaseEulerFoam"
               " -parallel")
        wall = _timed(run_foam, cmd, case, "log.vibratedTwoPhaseEulerFoam")
        log = (case / "log.vibratedTwoPhaseEulerFoam").read_text()
        steps = len(re.findall(r"^Time = ", log, flags=re.M))
        assert re.search(r"^End", log, flags=re.M), "run did not finish"
        out.append(f"{n} rank(s): {wall:.1f} s wall for {periods / 5:.2f} s "
                   f"simulated ({steps} steps) = {wall / (periods / 5):.0f} "
                   "s per simulated s")
    print(f"\nBENCHMARK operating point ({model}, 40x70 cells, 5 Hz, "
          "4.5 mm, isothermal): " + "; ".join(out))
