"""vibroBed benchmark: CFD-DEM coupling overhead (coupled vs LIGGGHTS alone) and time per
simulated second on 1 and 2 ranks.  Reports figures; target: coupled <= 1.25 x LIGGGHTS alone.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import os
import re
import resource
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "cfdDem"))

from cfddem_case import CfdDemCase  # noqa: E402

pytestmark = [pytest.mark.benchmark, pytest.mark.foam, pytest.mark.slow]

CG = 4
D = 238e-6 * CG
# simulated time [s]; VIBROBED_CFDDEM_BENCH_TIME=0.5 shows how fixed costs amortise
SIM_TIME = float(os.environ.get("VIBROBED_CFDDEM_BENCH_TIME", "0.1"))
# the gas solver settings of the committed tutorial this bed stands for (p: 1e-8, relTol
# 0.01 then 0; the physics tests' default is a tighter 1e-10 everywhere)
TUTORIAL_FV_SOLUTION = (Path(__file__).resolve().parents[2] / "tutorials" / "vibratedCfdDemFoam"
                        / "vibratedBed2D" / "system" / "fvSolution")


def bed(interval: int = 50, nprocs: int = 1) -> CfdDemCase:
    """The tutorial's bed (3444 parcels) and gas solver settings, unvibrated, U = 1.39 Umf.
    On 2 ranks both LIGGGHTS and the gas mesh are cut in x, so each rank holds half of the
    bed (cut in y, the default, one rank would hold every particle and the other idle)."""
    return CfdDemCase(
        u_in=0.064, size=(40e-3, 80e-3, 4e-3), cells=(10, 20, 1), d=D, floor=0.0,
        lattice_spacing=1.02 * D, bed_height=20e-3, dt_dem=1e-5, coupling_interval=interval,
        end_time=SIM_TIME, write_interval=SIM_TIME, void_fraction="divided",
        coarse_graining=CG, decompose=(nprocs, 1, 1),
        fv_solution=TUTORIAL_FV_SOLUTION.read_text(),
        processors=f"{nprocs} 1 1" if nprocs > 1 else "")


def _timer(stdout: str, name: str) -> tuple[float, float]:
    """(wall, CPU) seconds of one 'CFD-DEM timer' section (rank 0)."""
    m = re.search(rf"CFD-DEM timer {name}: wall ([\d.eE+-]+) s, CPU ([\d.eE+-]+) s", stdout)
    return float(m.group(1)), float(m.group(2))


def _liggghts_alone(run_foam, mpi, script: str, folder: Path) -> tuple[float, float, int]:
    """Run a LIGGGHTS script alone: (wall s, CPU s, neighbour pairs at the end)."""
    folder.mkdir()
    (folder / "in.alone").write_text(script.replace("${vibroBed_case}", str(folder)))
    c0 = _child_cpu()
    t0 = time.perf_counter()
    run_foam(mpi + ["liggghts", "-in", "in.alone", "-screen", "screen.txt", "-log", "log.txt"],
             cwd=folder)
    wall = time.perf_counter() - t0
    cpu = _child_cpu() - c0
    pairs = int(re.search(r"Total # of neighbors = (\d+)",
                          (folder / "log.txt").read_text()).group(1))
    return wall, cpu, pairs


def _child_cpu() -> float:
    """User + system CPU seconds of finished child processes (the machine is shared:
    wall-clock ratios are noisy, CPU ratios less so)."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


@pytest.mark.parametrize("nprocs,interval", [(1, 50), (1, 100), (2, 50), (2, 100)])
def test_coupling_overhead(tmp_path, run_foam, nprocs, interval):
    case = bed(interval, nprocs).write(tmp_path / "coupled")
    run_foam(["blockMesh"], cwd=case)
    # idle ranks yield the core instead of spinning (both runs): the CPU figures
    # then count work, not waiting, on a shared machine
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe",
           "--mca", "mpi_yield_when_idle", "1", "-np", str(nprocs)]
    if nprocs > 1:
        run_foam(["decomposePar", "-force"], cwd=case)
    c0 = _child_cpu()
    t0 = time.perf_counter()
    proc = run_foam(mpi + ["vibratedCfdDemFoam"] + (["-parallel"] if nprocs > 1 else []),
                    cwd=case, log="log.solver")
    coupled = time.perf_counter() - t0
    coupled_cpu = _child_cpu() - c0
    m = re.search(r"DEM ([\d.eE+-]+), exchange ([\d.eE+-]+), mapping/forces ([\d.eE+-]+)",
                  proc.stdout)
    dem_in, exch, mapping = (float(v) for v in m.groups())
    n_particles = int(re.search(r"CFD-DEM: (\d+) particles", proc.stdout).group(1))
    sections = {name: _timer(proc.stdout, name) for name in (
        "startup", "DEM", "gather", "locate", "voidFraction", "drag", "UEqn", "pEqn",
        "forces", "setForces", "output", "total")}
    pairs_coupled = int(re.search(r"neighbour pairs now (\d+)", proc.stdout).group(1))

    # LIGGGHTS alone: the same script, particles and DEM steps, with plain gravity
    steps = int(round(SIM_TIME / 1e-5))
    tail = f"fix grav all gravity 9.81 vector 0 -1 0\nrun {steps}\n"
    dem_alone, alone_cpu, pairs_alone = _liggghts_alone(
        run_foam, mpi, (case / "in.liggghts").read_text() + tail, tmp_path / "alone")

    # and from the coupled run's final particle state (a disordered bed, as in the
    # coupled run, instead of the settled lattice): the DEM work without the gas
    restart = case / "restart" / f"liggghts_{SIM_TIME:g}.restart"
    script = (case / "in.liggghts.restart").read_text().replace(
        "${vibroBed_restartFile}", str(restart))
    dem_state, state_cpu, pairs_state = _liggghts_alone(
        run_foam, mpi, script + tail, tmp_path / "alone_from_state")

    ratio = coupled / dem_alone
    print(f"\n[cfddem benchmark] ranks={nprocs} couplingInterval={interval} particles={n_particles} DEM steps={steps}: "
          f"coupled {coupled:.2f} s, LIGGGHTS alone {dem_alone:.2f} s, ratio {ratio:.2f} "
          f"(target <= 1.25); inside the coupled run: DEM {dem_in:.2f} s, exchange "
          f"{exch:.3f} s, mapping/forces {mapping:.2f} s; "
          f"{coupled / SIM_TIME:.1f} s per simulated second; CPU time coupled "
          f"{coupled_cpu:.2f} s vs alone {alone_cpu:.2f} s, ratio {coupled_cpu / alone_cpu:.2f}")
    split = ", ".join(f"{k} {w:.2f}/{c:.2f}" for k, (w, c) in sections.items())
    dem_w, dem_c = sections["DEM"]
    tot_w, tot_c = sections["total"]
    print(f"[cfddem benchmark]   rank-0 sections wall/CPU [s]: {split}")
    print(f"[cfddem benchmark]   coupling overhead on the DEM inside the run (rank 0): "
          f"wall {tot_w / dem_w:.3f}, CPU {tot_c / dem_c:.3f}; DEM neighbour pairs at the end: "
          f"coupled {pairs_coupled}, alone {pairs_alone} (ratio {pairs_coupled / pairs_alone:.2f})")
    print(f"[cfddem benchmark]   LIGGGHTS alone from the coupled end state: {dem_state:.2f} s, "
          f"CPU {state_cpu:.2f} s, neighbour pairs {pairs_state}; coupled/that: wall "
          f"{coupled / dem_state:.2f}, CPU {coupled_cpu / state_cpu:.2f}")
    assert coupled > 0 and dem_alone > 0 and dem_state > 0
    assert tot_c >= dem_c > 0
