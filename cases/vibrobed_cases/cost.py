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
wall time on R ranks is CPU / R (ideal scaling).  CFD-DEM cases are not covered
(their cost is the DEM's).

License: GPL-3.0-or-later
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .params import Params

#: the fit: solver CPU s per cell and step, start-up steps, at this cell size (m)
CPU_PER_CELL_STEP = 25.9 / (4350 * 742)
START_STEPS = 742 - 200
FIT_CELL_SIZE = 0.004
FIT_SOURCE = ("tutorials/vibratedTwoPhaseEulerFoam/vibratedBed2D, 1 period on 1 rank, "
              "4 mm cells (4350), 742 steps, 25.9 s CPU")


@dataclass(frozen=True)
class Prediction:
    steps: float
    cells: int
    cpu_seconds: float
    ranks: int

    @property
    def wall_seconds(self) -> float:
        return self.cpu_seconds / self.ranks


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
    wall = f", ~{duration(p.wall_seconds)} wall on {p.ranks} ranks" if p.ranks > 1 else ""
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
            "ranks": prediction.ranks, "cpu_per_cell_step": CPU_PER_CELL_STEP,
            "fit": FIT_SOURCE}
