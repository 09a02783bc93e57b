"""vibroBed benchmark: CFD-DEM coupling overhead (coupled vs LIGGGHTS alone) and time per
simulated second on 1 and 2 ranks.  Reports figures; target: coupled <= 1.25 x LIGGGHTS alone.

"LIGGGHTS alone on the same particles and DEM steps" is measured two ways: replaying the
coupled run's recorded per-interval forces and gravity (recordForces; the same trajectories,
hence the same collision work), and the literal same script with plain gravity, whose bed
stays a resting lattice and so does less work than a fluidized one.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import os
import re
import resource
import statistics
import time
from pathlib import Path

import pytest

from vibrobed.stability.cfddem_case import CfdDemCase, liggghts_replay_script

pytestmark = [pytest.mark.benchmark, pytest.mark.foam, pytest.mark.slow]

CG = 4
D = 238e-6 * CG
# simulated time [s]; VIBROBED_CFDDEM_BENCH_TIME=0.5 shows how fixed costs amortise
SIM_TIME = float(os.environ.get("VIBROBED_CFDDEM_BENCH_TIME", "0.1"))
# timed coupled/replay pairs per configuration (medians are reported)
REPEATS = int(os.environ.get("VIBROBED_CFDDEM_BENCH_REPEATS", "3"))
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


def _liggghts_alone(run_foam, mpi, script: str, folder: Path) -> dict[str, float]:
    """Run a LIGGGHTS script alone: wall and CPU seconds of the process, the sum of
    LIGGGHTS' own loop times over its runs (the DEM work, without reading inputs) and
    the neighbour pairs at the end (-1: the script printed none)."""
    folder.mkdir()
    (folder / "in.alone").write_text(script.replace("${vibroBed_case}", str(folder)))
    c0 = _child_cpu()
    t0 = time.perf_counter()
    run_foam(mpi + ["liggghts", "-in", "in.alone", "-screen", "screen.txt", "-log", "log.txt"],
             cwd=folder)
    wall = time.perf_counter() - t0
    cpu = _child_cpu() - c0
    log = (folder / "log.txt").read_text()
    pairs = re.findall(r"Total # of neighbors = (\d+)", log)
    loops = [float(v) for v in re.findall(r"Loop time of ([\d.eE+-]+) on", log)]
    return dict(wall=wall, cpu=cpu, loop=sum(loops), pairs=int(pairs[-1]) if pairs else -1)


def _child_cpu() -> float:
    """User + system CPU seconds of finished child processes (the machine is shared:
    wall-clock ratios are noisy, CPU ratios less so)."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _run_coupled(run_foam, mpi: list[str], case: Path, nprocs: int):
    """Run the solver; (CompletedProcess, wall s, CPU s)."""
    if nprocs > 1:
        run_foam(["decomposePar", "-force"], cwd=case)
    c0 = _child_cpu()
    t0 = time.perf_counter()
    proc = run_foam(mpi + ["vibratedCfdDemFoam"] + (["-parallel"] if nprocs > 1 else []),
                    cwd=case, log="log.solver")
    return proc, time.perf_counter() - t0, _child_cpu() - c0


@pytest.mark.parametrize("nprocs,interval", [(1, 50), (1, 100), (2, 50), (2, 100)])
def test_coupling_overhead(tmp_path, run_foam, nprocs, interval):
    # idle ranks yield the core instead of spinning (all runs): the CPU figures
    # then count work, not waiting, on a shared machine
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe",
           "--mca", "mpi_yield_when_idle", "1", "-np", str(nprocs)]
    steps = int(round(SIM_TIME / 1e-5))
    post_stats = "run 0 pre no post yes\n"   # prints the pairs of the current list

    # The run once with recordForces on (untimed): what LIGGGHTS alone replays
    recorded = bed(interval, nprocs)
    recorded.record_forces = True
    rec_case = recorded.write(tmp_path / "recorded")
    run_foam(["blockMesh"], cwd=rec_case)
    rec_proc, _, _ = _run_coupled(run_foam, mpi, rec_case, nprocs)
    pairs_recorded = int(re.search(r"neighbour pairs now (\d+)", rec_proc.stdout).group(1))
    # what reading the record costs the replay process: the replay without its runs
    reading = _liggghts_alone(
        run_foam, mpi, liggghts_replay_script(rec_case, tmp_path / "reading", read_only=True),
        tmp_path / "reading")
    # the literal reading, same script, particles and DEM steps with plain gravity: the
    # bed stays a resting lattice (less collision work); also gives the start-up of a
    # LIGGGHTS-alone process (launch, MPI, script, set-up: its wall - its loop)
    tail = f"fix grav all gravity 9.81 vector 0 -1 0\nrun {steps}\n"
    plain = _liggghts_alone(run_foam, mpi, (rec_case / "in.liggghts").read_text() + tail,
                            tmp_path / "plain")
    startup = plain["wall"] - plain["loop"]

    # Timed: the coupled run (recordForces off) and LIGGGHTS alone replaying it,
    # alternately, REPEATS times; the machine's speed drifts by +-15 % over minutes, so
    # only a coupled run and the replay next to it are compared
    ratios, runs = [], []
    for r in range(REPEATS):
        case = bed(interval, nprocs).write(tmp_path / f"coupled{r}")
        run_foam(["blockMesh"], cwd=case)
        proc, coupled, coupled_cpu = _run_coupled(run_foam, mpi, case, nprocs)
        replay_dir = tmp_path / f"replay{r}"
        replay = _liggghts_alone(
            run_foam, mpi, liggghts_replay_script(rec_case, replay_dir) + post_stats,
            replay_dir)
        # DEM part of the replay two ways (process minus reading; sum of LIGGGHTS loop
        # times); the smaller baseline, i.e. the larger ratio, counts
        by_difference = replay["wall"] - reading["wall"]
        alone = min(by_difference, replay["loop"]) + startup
        ratios.append(coupled / alone)
        runs.append((proc, coupled, coupled_cpu, replay, by_difference, alone))
        print(f"\n[cfddem benchmark]   pass {r + 1}: coupled {coupled:.2f} s wall, "
              f"{coupled_cpu:.2f} s CPU; LIGGGHTS alone, same work: replay "
              f"{replay['wall']:.2f} s - reading {reading['wall']:.2f} s = "
              f"{by_difference:.2f} s, its loops {replay['loop']:.2f} s; + start-up "
              f"{startup:.2f} s = {alone:.2f} s; ratio {ratios[-1]:.2f}", end="")

    proc, coupled, coupled_cpu, replay, by_difference, alone = runs[-1]
    n_particles = int(re.search(r"CFD-DEM: (\d+) particles", proc.stdout).group(1))
    pairs_coupled = int(re.search(r"neighbour pairs now (\d+)", proc.stdout).group(1))
    m = re.search(r"DEM ([\d.eE+-]+), exchange ([\d.eE+-]+), mapping/forces ([\d.eE+-]+)",
                  proc.stdout)
    dem_in, exch, mapping = (float(v) for v in m.groups())
    sections = {name: _timer(proc.stdout, name) for name in (
        "startup", "DEM", "gather", "locate", "voidFraction", "drag", "UEqn", "pEqn",
        "forces", "setForces", "output", "total")}
    walls = [run[1] for run in runs]
    print(f"\n[cfddem benchmark] ranks={nprocs} couplingInterval={interval} "
          f"particles={n_particles} DEM steps={steps}: coupled {statistics.median(walls):.2f} s "
          f"wall (median of {REPEATS}), {statistics.median(walls) / SIM_TIME:.1f} s per "
          f"simulated second; coupled / LIGGGHTS alone (same work) median "
          f"{statistics.median(ratios):.2f}, range {min(ratios):.2f}-{max(ratios):.2f} "
          f"(target <= 1.25); neighbour pairs at the end: replay {replay['pairs']}, coupled "
          f"{pairs_coupled}")
    print(f"[cfddem benchmark]   LIGGGHTS alone with plain gravity (the bed stays a resting "
          f"lattice, neighbour pairs {plain['pairs']}): {plain['wall']:.2f} s wall, "
          f"{plain['cpu']:.2f} s CPU; coupled/that: wall {coupled / plain['wall']:.2f}, CPU "
          f"{coupled_cpu / plain['cpu']:.2f}")
    split = ", ".join(f"{k} {w:.2f}/{c:.2f}" for k, (w, c) in sections.items())
    dem_w, dem_c = sections["DEM"]
    tot_w, tot_c = sections["total"]
    print(f"[cfddem benchmark]   inside the last coupled run: DEM {dem_in:.2f} s, exchange "
          f"{exch:.3f} s, mapping/forces {mapping:.2f} s; rank-0 sections wall/CPU [s]: "
          f"{split}; total over own DEM: wall {tot_w / dem_w:.3f}, CPU {tot_c / dem_c:.3f}")
    # the timed runs and the recording run are the same run; the replay did their work
    assert pairs_recorded == pairs_coupled
    assert abs(replay["pairs"] - pairs_coupled) <= 0.01 * pairs_coupled
    assert all(ratio > 0 for ratio in ratios) and plain["wall"] > 0
    assert tot_c >= dem_c > 0
