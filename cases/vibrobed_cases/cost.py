"""vibroBed: predicted CPU time of a two-fluid case from a measured cost per cell per time step.

    CPU = c * N_cells * N_steps
    N_steps = t_end / dt_max + n_start * (dx_fit / dx)^2

``c`` is the solver's CPU time per cell and per time step, ``dt_max`` = T /
``time.min_steps_per_period`` the case's largest step (the bubbling bed of the
tutorial runs at it after the start-up), and ``n_start`` the extra, Courant-limited
steps of the start-up (the gas first crossing the settled bed), scaled with the
square of the cell size.  Both coefficients were measured with
``VIBROBED_END_PERIODS=1 ./Allrun`` of tutorials/vibratedTwoPhaseEulerFoam/vibratedBed2D
on 1 rank (4 mm cells, 4350 cells: 742 steps, 25.9 s ExecutionTime); the figures
and the checks against other runs are in docs/commands/cluster.md.  The
wall time on R ranks is CPU / (R * E), E the parallel efficiency measured on 2 ranks
at the case's cells per rank (tests/benchmarks/test_parallel_scaling.py; interpolated
in log(cells per rank), held at the ends; more than 2 ranks were not measured).
CFD-DEM cases are not covered (their cost is the DEM's).

License: GPL-3.0-or-later
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .params import Params

#: the fit: solver CPU s per cell and step, start-up steps, at this cell size (m)
CPU_PER_CELL_STEP = 25.9 / (4350 * 742)
START_STEPS = 742 - 200
FIT_CELL_SIZE = 0.004
FIT_SOURCE = ("tutorials/vibratedTwoPhaseEulerFoam/vibratedBed2D, 1 period on 1 rank, "
              "4 mm cells (4350), 742 steps, 25.9 s CPU")

#: measured 2-rank parallel efficiency (speed-up / 2) against cells per rank: the
#: tutorial's bed at 4, 3 and 2 mm, bubbling (docs/commands/cluster.md, "Ranks per cell count")
EFFICIENCY_CELLS_PER_RANK = (2175.0, 3920.0, 8750.0)
EFFICIENCY = (0.70, 0.70, 0.77)


def parallel_efficiency(cells: int, ranks: int) -> float:
    """E of a run of ``cells`` on ``ranks`` (1 on one rank)."""
    if ranks <= 1:
        return 1.0
    return float(np.interp(np.log(cells / ranks), np.log(EFFICIENCY_CELLS_PER_RANK), EFFICIENCY))


@dataclass(frozen=True)
class Prediction:
    steps: float
    cells: int
    cpu_seconds: float
    ranks: int

    @property
    def efficiency(self) -> float:
        return parallel_efficiency(self.cells, self.ranks)

    @property
    def wall_seconds(self) -> float:
        return self.cpu_seconds / (self.ranks * self.efficiency)


def predict(params: Params, end_time: float | None = None) -> Prediction | None:
    """Predicted solver CPU time of the case (None for CFD-DEM); ``end_time`` shortens it."""
    v, r = params.values, params.resolved
    if v["case"]["solver"] != "tfm":
        return None
    t_end = r["end_time"] if end_time is None else end_time
    steps = t_end / r["max_deltaT"] + START_STEPS * (FIT_CELL_SIZE / r["cell_size"]) ** 2
    return Prediction(steps=steps, cells=int(r["n_cells"]),
                      cpu_seconds=CPU_PER_CELL_STEP * r["n_cells"] * steps,
                      ranks=int(v["run"]["ranks"]))


def duration(seconds: float) -> str:
    """A duration as people read it: 42 s, 7.5 min, 3.2 h, 2.1 d."""
    for unit, size in (("d", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= 2 * size:
            return f"{seconds / size:.2g} {unit}" if seconds < 10 * size \
                else f"{seconds / size:.0f} {unit}"
    return f"{seconds:.2g} s" if seconds < 10 else f"{seconds:.0f} s"


def summary_line(params: Params) -> str:
    """The line ``vibrobed-case check`` prints."""
    p = predict(params)
    if p is None:
        return "  cost          no prediction for CFD-DEM (the DEM dominates; see the solver docs)"
    per = f"{CPU_PER_CELL_STEP * 1e6:.1f} us"
    wall = (f", ~{duration(p.wall_seconds)} wall on {p.ranks} ranks ({p.efficiency:.0%} "
            "parallel efficiency)" if p.ranks > 1 else "")
    return (f"  cost          ~{duration(p.cpu_seconds)} CPU ({p.steps:.0f} steps x {p.cells} "
            f"cells x {per}){wall}")


def time_limit_warning(params: Params, limit_seconds: float | None) -> str | None:
    """A warning when the predicted wall time exceeds the job's time limit."""
    p = predict(params)
    if p is None or limit_seconds is None or p.wall_seconds <= limit_seconds:
        return None
    return (f"slurm.time: the job's limit ({duration(limit_seconds)}) is below the predicted "
            f"{duration(p.wall_seconds)} on {p.ranks} rank(s): the job will be stopped and "
            "need a resubmission (it restarts from the last written time)")


def as_dict(prediction: Prediction | None) -> dict[str, Any] | None:
    if prediction is None:
        return None
    return {"steps": prediction.steps, "cells": prediction.cells,
            "cpu_seconds": prediction.cpu_seconds, "wall_seconds": prediction.wall_seconds,
            "ranks": prediction.ranks, "efficiency": prediction.efficiency,
            "cpu_per_cell_step": CPU_PER_CELL_STEP,
            "fit": FIT_SOURCE}
