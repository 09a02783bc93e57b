"""vibroBed benchmark: CFD-DEM coupling overhead (coupled vs LIGGGHTS alone) and time per
simulated second on 1 and 2 ranks.  Reports figures; target: coupled <= 1.25 x LIGGGHTS alone.

License: GPL-3.0-or-later
"""
from __future__ import annotations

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
SIM_TIME = 0.1


def bed(interval: int = 50) -> CfdDemCase:
    """The tutorial's bed (4250 parcels), unvibrated, U = 1.39 Umf."""
    return CfdDemCase(
        u_in=0.064, size=(40e-3, 80e-3, 4e-3), cells=(10, 20, 1), d=D, floor=0.0,
        lattice_spacing=1.02 * D, bed_height=20e-3, dt_dem=1e-5, coupling_interval=interval,
        end_time=SIM_TIME, write_interval=10.0, void_fraction="divided",
        coarse_graining=CG)


def _child_cpu() -> float:
    """User + system CPU seconds of finished child processes (the machine is shared:
    wall-clock ratios are noisy, CPU ratios less so)."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


@pytest.mark.parametrize("nprocs,interval", [(1, 50), (1, 100), (2, 50), (2, 100)])
def test_coupling_overhead(tmp_path, run_foam, nprocs, interval):
    case = bed(interval).write(tmp_path / "coupled")
    run_foam(["blockMesh"], cwd=case)
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(nprocs)]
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

    # LIGGGHTS alone: the same script, particles and DEM steps, with plain gravity
    alone = tmp_path / "alone"
    alone.mkdir()
    script = (case / "in.liggghts").read_text().replace("${vibroBed_case}", str(alone))
    steps = int(round(SIM_TIME / 1e-5))
    script += f"fix grav all gravity 9.81 vector 0 -1 0\nrun {steps}\n"
    (alone / "in.alone").write_text(script)
    c0 = _child_cpu()
    t0 = time.perf_counter()
    run_foam(mpi + ["liggghts", "-in", "in.alone", "-screen", "screen.txt", "-log", "log.txt"],
             cwd=alone)
    dem_alone = time.perf_counter() - t0
    alone_cpu = _child_cpu() - c0

    ratio = coupled / dem_alone
    print(f"\n[cfddem benchmark] ranks={nprocs} couplingInterval={interval} particles={n_particles} DEM steps={steps}: "
          f"coupled {coupled:.2f} s, LIGGGHTS alone {dem_alone:.2f} s, ratio {ratio:.2f} "
          f"(target <= 1.25); inside the coupled run: DEM {dem_in:.2f} s, exchange "
          f"{exch:.3f} s, mapping/forces {mapping:.2f} s; "
          f"{coupled / SIM_TIME:.1f} s per simulated second; CPU time coupled "
          f"{coupled_cpu:.2f} s vs alone {alone_cpu:.2f} s, ratio {coupled_cpu / alone_cpu:.2f}")
    assert coupled > 0 and dem_alone > 0
