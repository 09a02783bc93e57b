"""vibroBed benchmark: parallel scaling of both solvers on 1 and 2 ranks, and the cost
prediction of ``vibrobed-case check`` against the 2-rank tutorial.  Reports figures.

Two-fluid: the paper's bed (tutorials/vibratedTwoPhaseEulerFoam/vibratedBed2D) at 4, 3 and
2 mm cells.  One 4 mm run on 2 ranks spins the bed up for one period (the gas has crossed
the settled bed, bubbles rise and the pressure solver does the work of the bubbling bed);
its last state is mapped (mapFields -consistent) onto each mesh, and every mesh then runs
a fixed number of time steps on 1 and on 2 ranks, alternately.  The time per step is the
wall clock between the solver's ``Time =`` lines over the last N steps (the first steps,
with the process start-up, are left out), read as the log streams; the run is stopped
after them by the stock ``abort`` function object.  Each step is also split into the solve
(``Time =`` to ``ExecutionTime``) and the function objects (bedMonitor, the vtkWrite frame
every T/20, written by the master) up to the next step; GAMG p_rgh iterations per step and
the decomposition's balance are read from the logs.

CFD-DEM: the coupling-overhead benchmark's bed (3444 parcels, cg 4) and one k times as wide
(k x 3444 parcels), cut in x on 2 ranks; the solver's own rank-0 timers give the split.

Every figure is printed with the machine's state while it was taken: the 1-minute load
average before the run and the cores that other processes used during it (/proc/stat busy
time minus this run's own CPU time).

Options (environment): VIBROBED_SCALING_CELLS ("4,3,2" mm), VIBROBED_SCALING_STEPS (100
timed steps), VIBROBED_SCALING_WARMUP (10 steps before them), VIBROBED_SCALING_REPEATS (2:
1/2-rank pairs, the fastest counts), VIBROBED_SCALING_SPINUP (1 period; 0: from the settled
bed), VIBROBED_SCALING_PARCELS ("1,4": bed widths in units of 3444 parcels),
VIBROBED_SCALING_DEM_TIME (0.1 s), VIBROBED_COST_PERIODS (3).

License: GPL-3.0-or-later
"""
from __future__ import annotations

import os
import re
import resource
import shutil
import statistics
import subprocess
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from vibrobed.stability.cfddem_case import CfdDemCase
from vibrobed_cases import cost
from vibrobed_cases.params import load

pytestmark = [pytest.mark.benchmark, pytest.mark.foam, pytest.mark.slow, pytest.mark.mpi]

REPO = Path(__file__).resolve().parents[2]
TUTORIAL = REPO / "tutorials" / "vibratedTwoPhaseEulerFoam" / "vibratedBed2D" / "params.toml"
DEM_FV_SOLUTION = REPO / "tutorials" / "vibratedCfdDemFoam" / "vibratedBed2D" / "system" / "fvSolution"
PERIOD = 0.2                                     # the tutorial's 5 Hz


def _env_list(name: str, default: str) -> list[float]:
    return [float(v) for v in os.environ.get(name, default).split(",") if v.strip()]


CELL_SIZES_MM = _env_list("VIBROBED_SCALING_CELLS", "4,3,2")
STEPS = int(os.environ.get("VIBROBED_SCALING_STEPS", "100"))
WARMUP = max(int(os.environ.get("VIBROBED_SCALING_WARMUP", "10")), 1)
REPEATS = int(os.environ.get("VIBROBED_SCALING_REPEATS", "2"))
SPINUP_PERIODS = float(os.environ.get("VIBROBED_SCALING_SPINUP", "1"))
PARCEL_WIDTHS = [int(k) for k in _env_list("VIBROBED_SCALING_PARCELS", "1,4")]
DEM_TIME = float(os.environ.get("VIBROBED_SCALING_DEM_TIME", "0.1"))
COST_PERIODS = float(os.environ.get("VIBROBED_COST_PERIODS", "3"))


# ---------------------------------------------------------------------- machine state
def _busy_cpu_seconds() -> float:
    """CPU seconds all processes of the machine spent busy since boot (/proc/stat)."""
    fields = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    idle = fields[3] + fields[4]                 # idle, iowait
    return (sum(fields[:8]) - idle) / os.sysconf("SC_CLK_TCK")


def _own_cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


@dataclass
class Machine:
    """The load before a run and the cores other processes used during it."""

    load_before: float = 0.0
    others_cores: float = 0.0
    _start: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def start(self) -> None:
        self.load_before = os.getloadavg()[0]
        self._start = (time.perf_counter(), _busy_cpu_seconds(), _own_cpu_seconds())

    def stop(self) -> None:
        wall = time.perf_counter() - self._start[0]
        busy = _busy_cpu_seconds() - self._start[1]
        own = _own_cpu_seconds() - self._start[2]
        self.others_cores = max(busy - own, 0.0) / wall

    def __str__(self) -> str:
        return f"load {self.load_before:.2f}, others {self.others_cores:.2f} cores"


# ---------------------------------------------------------------------- two-fluid runs
@dataclass
class StepLog:
    """Wall clock at each step's ``Time =`` and ``ExecutionTime`` line, rank 0's CPU time,
    GAMG p_rgh iterations per step and the steps whose function objects wrote a frame."""

    starts: list[float] = field(default_factory=list)
    solved: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)
    p_iterations: list[int] = field(default_factory=list)
    frame_steps: set[int] = field(default_factory=set)
    machine: Machine = field(default_factory=Machine)

    def window(self) -> range:
        """The timed steps: the last STEPS after WARMUP (each has a following Time line)."""
        return range(WARMUP, min(WARMUP + STEPS, len(self.starts) - 1))

    def per_step(self) -> float:
        w = self.window()
        return (self.starts[w.stop] - self.starts[w.start]) / len(w)

    def cpu_per_step(self) -> float:
        w = self.window()
        return (self.cpu[w.stop - 1] - self.cpu[w.start - 1]) / len(w)

    def split(self) -> dict[str, float]:
        """Mean seconds per step: solve, function objects on steps without and with a frame."""
        w = self.window()
        post = {i: self.starts[i + 1] - self.solved[i] for i in w}
        plain = [v for i, v in post.items() if i not in self.frame_steps]
        frames = [v for i, v in post.items() if i in self.frame_steps]
        return {"solve": statistics.fmean(self.solved[i] - self.starts[i] for i in w),
                "fo": statistics.fmean(plain) if plain else float("nan"),
                "fo_frame": statistics.fmean(frames) if frames else float("nan"),
                "frames": len(frames), "p_its": statistics.fmean(self.p_iterations[i] for i in w)}


ABORT = """functions
{{
    stopAfterSteps
    {{
        type    abort;
        libs    ("libutilityFunctionObjects.so");
        file    "STOP";
        action  noWriteNow;
    }}
"""


def _add_stop_trigger(case: Path) -> None:
    """The stock abort function object, watching <case>/STOP (checked by the master)."""
    control = case / "system" / "controlDict"
    text = control.read_text()
    assert "stopAfterSteps" not in text
    control.write_text(text.replace("functions\n{\n", ABORT.format(), 1))


def run_steps(cmd: Sequence[str], case: Path, env: dict[str, str], log_name: str) -> StepLog:
    """Run the solver, time-stamping its log lines, and stop it after WARMUP + STEPS steps."""
    stop = case / "STOP"
    stop.unlink(missing_ok=True)
    steps, lines = StepLog(), []
    steps.machine.start()
    with subprocess.Popen(["nice", "-n", "10", *cmd], cwd=case, env=env, text=True,
                          stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT) as proc:
        assert proc.stdout is not None
        for line in proc.stdout:
            now = time.perf_counter()
            lines.append(line)
            if line.startswith("Time = "):
                steps.starts.append(now)
                steps.p_iterations.append(0)
                if len(steps.starts) == WARMUP + STEPS + 1:
                    stop.write_text("action=noWriteNow\n")
            elif line.startswith("ExecutionTime = "):
                steps.solved.append(now)
                steps.cpu.append(float(line.split()[2]))
            elif "Solving for p_rgh" in line and steps.p_iterations:
                steps.p_iterations[-1] += int(line.rsplit(maxsplit=1)[-1])
            elif line.startswith("vtkWrite output Time"):
                steps.frame_steps.add(len(steps.starts) - 1)
    steps.machine.stop()
    text = "".join(lines)
    (case / log_name).write_text(text)
    assert proc.returncode == 0 and "FOAM FATAL" not in text, text[-3000:]
    assert len(steps.starts) > WARMUP + STEPS, f"{case}: the run ended after {len(steps.starts)} steps"
    return steps


def _side_by_side(case: Path, env: dict[str, str], r: int) -> tuple[float, Machine]:
    """Two serial runs of the case at once (the case and a copy), as a sweep's jobs run side
    by side: their mean time per step shows what the two cores give without any MPI."""
    twin = case.with_name(case.name + "-twin")
    if not twin.exists():
        shutil.copytree(case, twin, ignore=shutil.ignore_patterns("processor*", "log.*",
                                                                  "postProcessing"))
    machine = Machine()
    machine.start()
    with ThreadPoolExecutor(2) as pool:
        logs = list(pool.map(lambda c: run_steps(["vibratedTwoPhaseEulerFoam"], c, env,
                                                 f"log.twin.{r}"), (case, twin)))
    machine.stop()
    return statistics.fmean(log.per_step() for log in logs), machine


def _generate(run_foam, case: Path, sets: list[str]) -> Path:
    run_foam(["vibrobed-case", "new", str(TUTORIAL), "-o", str(case), "-q",
              *[a for s in ["run.analyse=false", *sets] for a in ("--set", s)]], cwd=case.parent)
    return case


def _balance(decompose_log: str) -> str:
    cells = re.findall(r"Number of cells = (\d+)", decompose_log)
    shared = re.search(r"Max number of faces between processors = (\d+)", decompose_log)
    return f"cells {'/'.join(cells)}, {shared.group(1) if shared else '?'} processor faces"


def _prepare_mesh(run_foam, tmp: Path, size_mm: float, source: Path | None) -> tuple[Path, int, str]:
    """The tutorial at this cell size on 2 ranks, the spun-up bed mapped onto it."""
    sets = [f'mesh.cell_size="{size_mm:g} mm"', "run.ranks=2"]
    if size_mm <= 2:
        sets.append("numerics.ur_courant_min_alpha=0.01")
    case = _generate(run_foam, tmp / f"tfm{size_mm:g}mm", sets)
    _add_stop_trigger(case)
    run_foam("cp -r 0.orig 0 && blockMesh && setFields", cwd=case, log="log.prepare")
    if source is not None:
        run_foam(["mapFields", str(source), "-consistent", "-sourceTime", "latestTime"],
                 cwd=case, log="log.mapFields")
    decomposed = run_foam(["decomposePar", "-force"], cwd=case, log="log.decomposePar")
    cells = int(load(TUTORIAL, sets).resolved["n_cells"])
    return case, cells, _balance(decomposed.stdout)


def _spin_up(run_foam, tmp: Path) -> Path | None:
    """The 4 mm tutorial on 2 ranks for SPINUP_PERIODS, reconstructed at its end."""
    if SPINUP_PERIODS <= 0:
        return None
    case = _generate(run_foam, tmp / "spinup", [])
    end = f"{SPINUP_PERIODS * PERIOD:.10g}"
    # its end is a write time (the tutorial writes every 5 T), reconstructed by Allrun
    for key in ("endTime", "writeInterval"):
        run_foam(["foamDictionary", "system/controlDict", "-entry", key, "-set", end], cwd=case)
    run_foam("nice -n 10 ./Allrun", cwd=case, log="log.Allrun", timeout=3600)
    assert (case / end).is_dir(), f"the spin-up wrote no {end}"
    return case


def test_two_fluid_scaling(foam_env, run_foam, tmp_path):
    source = _spin_up(run_foam, tmp_path)
    start = f"after a {SPINUP_PERIODS:g}-period spin-up at 4 mm" if source else "from the settled bed"
    rows = []
    for size in CELL_SIZES_MM:
        case, cells, balance = _prepare_mesh(run_foam, tmp_path, size, source)
        runs: dict[int, list[StepLog]] = {1: [], 2: []}
        twins: list[tuple[float, Machine]] = []
        for r in range(REPEATS):
            for ranks in (1, 2):
                run_foam("rm -rf postProcessing", cwd=case)
                cmd = (["vibratedTwoPhaseEulerFoam"] if ranks == 1 else
                       ["vibrobed-mpirun", "-np", "2", "vibratedTwoPhaseEulerFoam", "-parallel"])
                log = run_steps(cmd, case, foam_env, f"log.np{ranks}.{r}")
                runs[ranks].append(log)
                s = log.split()
                print(f"\n[scaling] {size:g} mm ({cells} cells) {ranks} rank(s) pass {r + 1}: "
                      f"{log.per_step() * 1e3:.1f} ms/step wall over steps {log.window().start}-"
                      f"{log.window().stop - 1}, rank-0 CPU {log.cpu_per_step() * 1e3:.1f} ms/step; "
                      f"solve {s['solve'] * 1e3:.1f} ms, function objects {s['fo'] * 1e3:.1f} ms "
                      f"({s['fo_frame'] * 1e3:.1f} ms on the {s['frames']} frame steps), "
                      f"p_rgh GAMG {s['p_its']:.1f} its/step; {log.machine}", end="")
            twins.append(_side_by_side(case, foam_env, r))
            print(f"\n[scaling] {size:g} mm two serial runs side by side pass {r + 1}: "
                  f"{twins[-1][0] * 1e3:.1f} ms/step each; {twins[-1][1]}", end="")
        best = {n: min(v, key=StepLog.per_step) for n, v in runs.items()}
        t1, t2 = best[1].per_step(), best[2].per_step()
        rows.append((size, cells, balance, best, t1 / t2, min(twins, key=lambda t: t[0])))
        assert t1 > 0 and t2 > 0
    print(f"\n[scaling] two-fluid, {STEPS} steps after {WARMUP}, {start}, fastest of {REPEATS}:")
    print("| cells | mesh | 1 rank [ms/step] | 2 ranks [ms/step] | speed-up | efficiency | "
          "us per cell and step (1 rank) | p_rgh its/step 1/2 | frame steps' extra, 2 ranks [ms] | "
          "decomposition | 2 serial side by side [ms/step each] | their throughput / 2 | "
          "load / others' cores (1 rank; 2 ranks; side by side) |")
    for size, cells, balance, best, speedup, (twin, twin_machine) in rows:
        s1, s2 = best[1].split(), best[2].split()
        print(f"| {cells} | {size:g} mm | {best[1].per_step() * 1e3:.1f} | "
              f"{best[2].per_step() * 1e3:.1f} | {speedup:.2f} | {speedup / 2:.0%} | "
              f"{best[1].per_step() / cells * 1e6:.1f} | {s1['p_its']:.1f}/{s2['p_its']:.1f} | "
              f"{(s2['fo_frame'] - s2['fo']) * 1e3:.1f} | {balance} | {twin * 1e3:.1f} | "
              f"{best[1].per_step() / twin:.0%} | "
              f"{best[1].machine}; {best[2].machine}; {twin_machine} |")


# ---------------------------------------------------------------------- CFD-DEM runs
def _dem_bed(width: int, ranks: int) -> CfdDemCase:
    """The overhead benchmark's bed (40 x 80 mm, 10 x 20 cells, 3444 parcels) made
    ``width`` times as wide (as many times the parcels), cut in x on 2 ranks."""
    d = 238e-6 * 4
    return CfdDemCase(
        u_in=0.064, size=(width * 40e-3, 80e-3, 4e-3), cells=(width * 10, 20, 1), d=d,
        floor=0.0, lattice_spacing=1.02 * d, bed_height=20e-3, dt_dem=1e-5,
        coupling_interval=50, end_time=DEM_TIME, write_interval=DEM_TIME,
        void_fraction="divided", coarse_graining=4, decompose=(ranks, 1, 1),
        fv_solution=DEM_FV_SOLUTION.read_text(), processors="2 1 1" if ranks > 1 else "")


def _dem_timers(stdout: str) -> dict[str, float]:
    timers = {name: float(wall) for name, wall in
              re.findall(r"CFD-DEM timer (\w+): wall ([\d.eE+-]+) s", stdout)}
    loop = re.search(r"LIGGGHTS loop \[s\]: total [\d.eE+-]+, Pair ([\d.eE+-]+), Neigh "
                     r"([\d.eE+-]+), Comm ([\d.eE+-]+)", stdout)
    timers.update(zip(("Pair", "Neigh", "Comm"), (float(v) for v in loop.groups())))
    timers["particles"] = float(re.search(r"CFD-DEM: (\d+) particles", stdout).group(1))
    return timers


def test_cfddem_scaling(foam_env, run_foam, tmp_path):
    rows = []
    for width in PARCEL_WIDTHS:
        best: dict[int, tuple[float, dict[str, float], Machine]] = {}
        for r in range(REPEATS):
            for ranks in (1, 2):
                case = _dem_bed(width, ranks).write(tmp_path / f"dem{width}x{ranks}.{r}")
                run_foam(["blockMesh"], cwd=case)
                if ranks > 1:
                    run_foam(["decomposePar", "-force"], cwd=case)
                machine = Machine()
                machine.start()
                proc = run_foam(["nice", "-n", "10", "vibrobed-mpirun", "-np", str(ranks),
                                 "vibratedCfdDemFoam", *(["-parallel"] if ranks > 1 else [])],
                                cwd=case, log="log.solver", timeout=3600)
                machine.stop()
                t = _dem_timers(proc.stdout)
                run_time = t["total"] - t["startup"]
                print(f"\n[scaling] CFD-DEM {t['particles']:.0f} parcels, {width * 200} cells, "
                      f"{ranks} rank(s) pass {r + 1}: {run_time:.2f} s wall (rank-0 timers, "
                      f"start-up {t['startup']:.2f} s left out): DEM {t['DEM']:.2f} (LIGGGHTS "
                      f"Pair {t['Pair']:.2f}, Neigh {t['Neigh']:.2f}, Comm {t['Comm']:.2f}), "
                      f"gas UEqn+pEqn {t['UEqn'] + t['pEqn']:.2f}, exchange "
                      f"{t['gather'] + t['setForces']:.2f}; {machine}", end="")
                if ranks not in best or run_time < best[ranks][0]:
                    best[ranks] = (run_time, t, machine)
        rows.append((width, best))
        assert best[1][0] > 0 and best[2][0] > 0
    print(f"\n[scaling] CFD-DEM, {DEM_TIME:g} s ({DEM_TIME / 1e-5:.0f} DEM steps), fastest of "
          f"{REPEATS}:")
    print("| parcels | cells | 1 rank [s] | 2 ranks [s] | speed-up | efficiency | "
          "DEM 1/2 [s] | LIGGGHTS Comm 2 ranks [s] | load / others' cores (1 rank; 2 ranks) |")
    for width, best in rows:
        (w1, t1, m1), (w2, t2, m2) = best[1], best[2]
        print(f"| {t1['particles']:.0f} | {width * 200} | {w1:.2f} | "
              f"{w2:.2f} | {w1 / w2:.2f} | {w1 / w2 / 2:.0%} | {t1['DEM']:.2f}/{t2['DEM']:.2f} | "
              f"{t2['Comm']:.2f} | {m1}; {m2} |")


# ---------------------------------------------------------------------- the prediction
def test_cost_prediction_of_the_2_rank_tutorial(run_foam, tmp_path):
    """The tutorial as it runs (4 mm, 2 ranks) shortened to COST_PERIODS: the solver's wall
    time (ClockTime) against the predicted wall time of ``vibrobed-case check``."""
    sets = [f"time.end_periods={COST_PERIODS:g}"]
    check = run_foam(["vibrobed-case", "check", str(TUTORIAL),
                      *[a for s in sets for a in ("--set", s)]], cwd=tmp_path)
    case = _generate(run_foam, tmp_path / "tutorial", [])
    machine = Machine()
    machine.start()
    # not checked: without the analysis Allrun ends with reconstructPar -latestTime, which
    # fails when the shortened end is no write time; the solver log is checked instead
    run_foam(f"VIBROBED_END_PERIODS={COST_PERIODS:g} nice -n 10 ./Allrun", cwd=case,
             log="log.Allrun", timeout=3600, check=False)
    machine.stop()
    log = (case / "log.vibratedTwoPhaseEulerFoam").read_text()
    assert re.search(r"^End\s*$", log, re.M) and "FOAM FATAL" not in log, log[-3000:]
    cpu, wall = (float(v) for v in re.findall(r"ExecutionTime = (\S+) s  ClockTime = (\S+) s",
                                               log)[-1])
    steps = len(re.findall(r"^Time = ", log, re.M))
    p = cost.predict(load(TUTORIAL, sets))
    line = next(s for s in check.stdout.splitlines() if s.strip().startswith("cost"))
    print(f"\n[scaling] vibrobed-case check: {line.strip()[4:].strip()}")
    print(f"[scaling] tutorial, {COST_PERIODS:g} T on {p.ranks} ranks: measured {wall:.0f} s wall "
          f"(ClockTime), rank-0 CPU {cpu:.1f} s, {steps} steps; predicted {p.wall_seconds:.1f} s "
          f"wall, {p.cpu_seconds:.1f} s CPU, {p.steps:.0f} steps; predicted / measured wall "
          f"{p.wall_seconds / wall:.2f}; {machine}")
    assert 1 / 1.5 <= p.wall_seconds / wall <= 1.5
