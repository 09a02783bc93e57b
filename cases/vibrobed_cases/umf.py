"""vibroBed: measure the minimum fluidization velocity Umf in the solver itself.

``vibrobed-case umf params.toml`` turns a parameter file into a narrow
column of the same bed (one cell thick, or the slab's cells and walls for a
thin-3D two-fluid bed; particles, gas, h0, alpha_init, friction model or
[dem] parcels, and cell size; no vibration, no inlet oscillation), runs the
case's solver (two-fluid or CFD-DEM, from case.solver) at
a ladder of superficial velocities (independent runs, each from the initial
packing alpha_init: an ascending set, not the experiment's descending
defluidization sweep), time-averages the bedMonitor pressure drop over the
last part of each run and fits Umf as the intersection of the packed-bed
branch (dp = a U + b U^2, b >= 0, or a U) with the bed-weight plateau.

Outputs in the output folder: ``umf.csv``, ``umf.json``, ``umf.png`` and
one case per velocity (``U-<value>``); a finished velocity is not run again
(marker ``.vibrobed-sweep-done`` holding the case's digest, as in sweeps).

License: GPL-3.0-or-later
"""
from __future__ import annotations

import copy
import csv
import datetime
import hashlib
import json
import math
import os
import shutil
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from vibrobed import theory
from vibrobed.errors import VibrobedError
from vibrobed.readers import read_bed_monitor as _read_bed_monitor, read_internal_field

from . import generator
from .dem import is_dem
from .params import Params, from_raw, parse_override, read_toml, set_dotted
from .sweep import MARKER, _failed_logs, run_command

#: default ladder, in units of the Ergun Umf at the initial packing (1 - alpha_init)
DEFAULT_LADDER = (0.2, 0.35, 0.5, 0.65, 0.8, 1.0, 1.2, 1.5)
RESULT = "umf-run.json"


class UmfError(RuntimeError):
    """The measurement cannot be made or fitted; the message says why and what to do."""


# ---------------------------------------------------------------------------
# the fit (pure)
# ---------------------------------------------------------------------------
@dataclass
class UmfFit:
    umf: float                      # branch(Umf) = plateau reference (bed weight) [m/s]
    umf_plateau: float              # branch(Umf) = measured plateau level [m/s]
    weight: float                   # bed weight per area [Pa]
    plateau_level: float            # mean dp of the plateau runs [Pa]
    a: float                        # packed branch dp = a U + b U^2 [Pa s/m]
    b: float                        # [Pa s^2/m^2]
    branch: str                     # "ergun" | "linear"
    packed: list[int]               # indices (into the input) of packed-branch points
    plateau: list[int]              # indices of plateau points
    warnings: list[str] = field(default_factory=list)

    @property
    def plateau_ratio(self) -> float:
        return self.plateau_level / self.weight

    def packed_dp(self, u: np.ndarray) -> np.ndarray:
        return self.a * u + self.b * u * u

    def invert(self, dp: float) -> float:
        """The velocity at which the packed branch carries dp."""
        if self.b > 0:
            return (-self.a + math.sqrt(self.a**2 + 4.0 * self.b * dp)) / (2.0 * self.b)
        return dp / self.a


#: a plateau must fall this far below the packed branch extrapolated to its fastest run
DEPARTURE = 0.05


def _check_plateau_tolerance(plateau_tolerance: float) -> None:
    if not 0.0 < plateau_tolerance < 1.0:
        raise UmfError(f"--plateau-tolerance must be in (0, 1) (got {plateau_tolerance!r})")


def fit_umf(u: Sequence[float], dp: Sequence[float], weight: float, branch: str = "ergun",
            plateau_tolerance: float = 0.15) -> UmfFit:
    """Umf from pressure drops dp [Pa] at superficial velocities u [m/s].

    The runs, sorted by velocity, are split into a packed-bed branch (the
    slower runs, fitted through the origin by least squares: ``ergun``
    a U + b U^2 with b >= 0, ``linear`` a U) and a plateau (the faster runs,
    a constant level); the split with the smallest squared residual wins,
    among splits whose plateau carries at least (1 - plateau_tolerance) x the
    bed weight and lies at least 5 % below the packed branch extrapolated to
    the fastest run (the bed has left the packed branch).  Umf solves
    branch(Umf) = weight; ``umf_plateau`` solves branch = the measured level.
    """
    u = np.asarray(u, dtype=float)
    dp = np.asarray(dp, dtype=float)
    if u.shape != dp.shape or u.ndim != 1:
        raise UmfError("velocities and pressure drops must be 1-D arrays of equal length")
    if not (weight > 0 and math.isfinite(weight)):
        raise UmfError(f"bed weight per area must be > 0 (got {weight!r})")
    if branch not in ("ergun", "linear"):
        raise UmfError(f"branch must be 'ergun' or 'linear' (got {branch!r})")
    _check_plateau_tolerance(plateau_tolerance)
    idx = np.flatnonzero(np.isfinite(u) & np.isfinite(dp) & (u > 0))
    idx = idx[np.argsort(u[idx])]
    need = 2 if branch == "ergun" else 1
    if len(idx) < need + 1:
        raise UmfError(f"{len(idx)} usable run(s): the fit needs at least {need + 1} "
                       "(packed-bed branch and plateau)")
    ratio = dp / weight
    floor = (1.0 - plateau_tolerance) * weight    # the lowest plateau the fit accepts
    best = None
    low_plateau = None      # the highest level of a split that left the branch but fell short
    for k in range(need, len(idx)):
        pk, pl = idx[:k], idx[k:]
        try:
            a, b = _fit_branch(u[pk], dp[pk], branch)
        except UmfError:
            continue
        level = float(dp[pl].mean())
        fastest = pl[np.argmax(u[pl])]
        departed = (a * u[fastest] + b * u[fastest] ** 2) >= (1.0 + DEPARTURE) * dp[fastest]
        if departed and level < floor:
            low_plateau = level if low_plateau is None else max(low_plateau, level)
        if level < floor or not departed:
            continue
        cost = float(np.sum((dp[pk] - a * u[pk] - b * u[pk] ** 2) ** 2)
                     + np.sum((dp[pl] - level) ** 2))
        if best is None or cost < best[0]:
            best = (cost, pk, pl, a, b, level)
    top = idx[np.argmax(ratio[idx])]
    if best is None and low_plateau is None and dp[top] < floor:
        raise UmfError(
            f"no run reached the bed-weight plateau (dp >= {floor:.4g} Pa, "
            f"{1 - plateau_tolerance:g} x the weight); the highest is dp/weight = "
            f"{ratio[top]:.3f} at U = {u[top]:.4g} m/s: the bed never fluidized, "
            "add higher velocities")
    if best is None and low_plateau is not None:
        # the bed left the packed branch, but its plateau is lower than the tolerance allows:
        # in a narrow column the walls and the distributor carry part of the fluidized bed
        ratio_low = low_plateau / weight
        raise UmfError(
            f"the runs that left the packed-bed branch carry {ratio_low:.3f} x the bed weight, "
            f"below the {1 - plateau_tolerance:g} the fit accepts: the walls or the distributor "
            f"hold the rest; accept such a plateau with --plateau-tolerance "
            f"{(math.ceil(round((1.0 - ratio_low) * 100, 6)) + 1) / 100:g} (or widen the column)")
    if best is None:
        raise UmfError(
            f"the pressure drop still follows the packed-bed branch at the fastest run "
            f"(U = {u[idx[-1]]:.4g} m/s, dp/weight = {ratio[idx[-1]]:.3f}): no plateau, "
            "add higher velocities")
    _, pk, pl, a, b, level = best
    fit = UmfFit(umf=0.0, umf_plateau=0.0, weight=float(weight), plateau_level=level, a=a, b=b,
                 branch=branch, packed=sorted(int(i) for i in pk),
                 plateau=sorted(int(i) for i in pl))
    fit.umf = fit.invert(weight)
    fit.umf_plateau = fit.invert(level)
    if abs(fit.plateau_ratio - 1.0) > 0.03:
        fit.warnings.append(
            f"the plateau carries {fit.plateau_ratio:.3f} x the bed weight: "
            + ("the rest is held by solids stresses (friction) at the distributor and walls; "
               f"the packed branch meets the measured plateau at {fit.umf_plateau:.4g} m/s"
               if fit.plateau_ratio < 1 else "runs too short, or the weight is wrong"))
    return fit


def _fit_branch(u: np.ndarray, dp: np.ndarray, branch: str) -> tuple[float, float]:
    if branch == "ergun" and len(u) >= 2:
        (a, b), *_ = np.linalg.lstsq(np.column_stack([u, u * u]), dp, rcond=None)
        if a > 0 and b >= 0:
            return float(a), float(b)
    a = float(np.dot(u, dp) / np.dot(u, u))
    if not a > 0:
        raise UmfError("the packed-bed runs give no positive pressure drop: check the inlet")
    return a, 0.0


# ---------------------------------------------------------------------------
# the column cases
# ---------------------------------------------------------------------------
@dataclass
class UmfRun:
    U: float                        # superficial velocity [m/s]
    path: Path
    params: Params
    digest: str
    status: str = "pending"
    seconds: float = 0.0
    result: dict[str, Any] | None = None


@dataclass
class Column:
    base: Params                    # the user's parameter set (their Umf, for U/Umf)
    raw: dict[str, Any]             # the column's raw parameters (before the velocity)
    umf_ergun_bed: float            # Ergun Umf at voidage 1 - alpha_init [m/s]
    umf_wen_yu: float
    weight: float                   # (rho_p - rho_g) alpha_init g h0 [Pa]


def column(params_path: str | Path, overrides: list[str] | None = None, cells_wide: int = 6,
           duration: float = 3.0, freeboard: float = 1.0) -> Column:
    """The narrow column of the parameter file's bed (raw parameters).

    One cell thick (2D), except a two-fluid bed in a thin 3D slab, whose column keeps the
    slab's cells and its front and back walls.
    """
    if cells_wide < 2:
        raise UmfError(f"--cells-wide must be >= 2 (got {cells_wide})")
    if not duration > 0:
        raise UmfError(f"--duration must be > 0 s (got {duration})")
    raw = read_toml(params_path)
    for item in overrides or []:
        set_dotted(raw, *parse_override(item))
    base = from_raw(raw, [], str(params_path))
    v, r = base.values, base.resolved
    dem = is_dem(v)
    cell = r["cell_size"]
    h0 = v["bed"]["h0"]
    ny = math.ceil(round(h0 * (1.0 + freeboard) / cell, 6))
    period = r["period"]
    col = copy.deepcopy(raw)
    col.pop("inlet_oscillation", None)
    for key in [k for k in col.get("vibration", {}) if k.startswith("table")]:
        del col["vibration"][key]      # a shaker table: still, like the sine at A = 0
    # a two-fluid bed's front and back walls exist only on a 3D mesh, so its column keeps them;
    # a CFD-DEM column needs one gas cell across: the parcels' walls are set by bed.thickness
    geometry = v["bed"]["geometry"] if not dem else "2D"
    sets = {
        "case.title": f"Umf column of {Path(params_path).name}",
        "bed.width": cells_wide * cell, "bed.height": ny * cell, "bed.geometry": geometry,
        "mesh.cell_size": cell, "mesh.min_cells": 1,
        "vibration.amplitude": 0.0,
        "time.end_periods": duration / period, "time.write_periods": duration / period,
        "time.frames_per_period": 1,
        "run.ranks": 1, "run.bed_monitor": True, "run.analyse": False,
    }
    if dem:
        # the parcels settle (dem.settling_time) and the gas flows through them from the
        # start; no particle dumps: the column needs the pressure drop only
        sets["dem.dumps_per_period"] = 0
    for k, val in sets.items():
        set_dotted(col, k, val)
    p, gas = v["particles"], v["gas"]
    return Column(
        base=base, raw=col,
        umf_ergun_bed=theory.ergun_umf(p["d_p"], p["rho_p"], gas["rho_g"], gas["mu_g"],
                                        1.0 - p["alpha_init"], v["flow"]["sphericity"]),
        umf_wen_yu=theory.wen_yu_umf(p["d_p"], p["rho_p"], gas["rho_g"], gas["mu_g"]),
        weight=(p["rho_p"] - gas["rho_g"]) * p["alpha_init"] * theory.GRAVITY * h0)


def parse_velocities(text: str | None, umf_ref: float, umf_ergun_bed: float) -> list[float]:
    """'0.5,0.8,1.2' (U/Umf of the parameter file) or '0.02,0.04 m/s' -> velocities [m/s].

    None: DEFAULT_LADDER x the Ergun Umf at the initial packing.
    """
    if text is None:
        return [round(x * umf_ergun_bed, 6) for x in DEFAULT_LADDER]
    s = text.strip()
    absolute = s.endswith("m/s")
    if absolute:
        s = s[:-3]
    try:
        vals = [float(x) for x in s.replace(",", " ").split()]
    except ValueError:
        raise UmfError(f"--velocities '{text}': expected numbers separated by commas "
                       "(U/Umf), or ending in 'm/s'") from None
    if not vals or any(not (x > 0 and math.isfinite(x)) for x in vals):
        raise UmfError(f"--velocities '{text}': expected positive numbers")
    out = vals if absolute else [x * umf_ref for x in vals]
    return sorted(set(round(x, 6) for x in out))


def make_runs(col: Column, velocities: Sequence[float], output: Path) -> list[UmfRun]:
    runs = []
    umf_ref = col.base.resolved["Umf"]
    for u in velocities:
        params = from_raw(col.raw, [f"flow.U_Umf={u / umf_ref!r}"],
                          f"{col.base.source} (Umf column, U = {u:g} m/s)")
        files = _column_files(params)
        digest = hashlib.sha256("".join(f"{k}\n{t}" for k, t in sorted(files.items())).encode()
                                ).hexdigest()[:16]
        runs.append(UmfRun(U=float(u), path=output / f"U-{u:.6g}", params=params,
                           digest=digest))
    return runs


def _column_files(params: Params) -> dict[str, str]:
    """The generated case without the vtkWrite frames (the column needs bedMonitor only)."""
    files = generator.case_files(params)
    text = files["system/controlDict"]
    start = text.find("    vtkWrite\n")
    if start >= 0:
        end = text.find("    }\n", start)
        head = text[:start]
        # drop the comment line above the block too
        cut = head.rfind("    // frames")
        head = head[:cut] if cut >= 0 else head
        text = head + text[end + len("    }\n"):].lstrip("\n")
    # ascii fields: the final solids fraction is read back (packing of the bed)
    files["system/controlDict"] = text.replace("writeFormat     binary;", "writeFormat     ascii;")
    return files


def final_alpha(case: Path, gas_fraction: bool = False) -> np.ndarray:
    """Solids fraction (internal field) of the latest time directory: alpha.particles, or
    1 - voidfraction for a CFD-DEM case (``gas_fraction``)."""
    name = "voidfraction" if gas_fraction else "alpha.particles"
    times = []
    for d in case.iterdir():
        try:
            times.append((float(d.name), d))
        except ValueError:
            continue
    times = [td for td in times if td[0] > 0 and (td[1] / name).exists()]
    if not times:
        raise UmfError(f"{case}: no time directory with {name}")
    try:
        field = read_internal_field(max(times)[1] / name)
    except VibrobedError as err:
        raise UmfError(str(err)) from None
    return 1.0 - field if gas_fraction else field


def is_finished(run: UmfRun) -> bool:
    try:
        marker = json.loads((run.path / MARKER).read_text())
        return marker.get("digest") == run.digest and (run.path / RESULT).exists()
    except (OSError, ValueError):
        return False


def application(params: Params) -> str:
    """The solver the column runs: vibratedCfdDemFoam for a CFD-DEM case, else run.application."""
    v = params.values
    return "vibratedCfdDemFoam" if is_dem(v) else v["run"]["application"]


def check_solver(application: str) -> None:
    if shutil.which(application) is None:
        raise UmfError(f"{application} not found on PATH: source etc/bashrc of vibroBed "
                       "(and build the solver with ./Allwmake)")
    if not os.environ.get("WM_PROJECT_DIR"):
        raise UmfError("WM_PROJECT_DIR is not set: source etc/bashrc of vibroBed first")


def read_bed_monitor(case: Path) -> dict[str, np.ndarray]:
    """The run's bedMonitor columns (vibrobed's reader), failures as UmfError."""
    try:
        return _read_bed_monitor(case)
    except VibrobedError as err:
        raise UmfError(str(err)) from None


def summarise(run: UmfRun, average: float) -> dict[str, Any]:
    """Time averages of one finished run over its last ``average`` fraction."""
    d = read_bed_monitor(run.path)
    t = d["Time"]
    t_end = float(t[-1])
    sel = t >= t_end * (1.0 - average)
    v = run.params.values
    # the mesh depth: the parcel slab of a CFD-DEM case, bed.thickness of a two-fluid one
    area = v["bed"]["width"] * run.params.resolved.get("thickness", v["bed"]["thickness"])
    rho_g, rho_p = v["gas"]["rho_g"], v["particles"]["rho_p"]
    # dp between inlet and outlet holds the gas column rho_g g H too: take it off, the
    # rest is carried by the solids, (rho_p - rho_g)/rho_p Ms g / A once fluidized
    gas_head = rho_g * theory.GRAVITY * v["bed"]["height"]
    ms0 = float(d["Ms"][0])
    dp = d["dp"][sel] - gas_head
    dem = is_dem(v)
    alpha = final_alpha(run.path, gas_fraction=dem)
    dense = alpha[alpha > 0.5 * v["particles"]["alpha_init"]]
    weight = (1.0 - rho_g / rho_p) * ms0 * theory.GRAVITY / area
    below_tap = 0.0
    if dem:
        # the CFD-DEM distributor is a zeroGradient pressure patch: its value is that of the
        # first row of cell centres, so dp is measured at a tap half a cell above the
        # distributor and is compared with the weight of the solids above that tap
        row = alpha[: run.params.resolved["cells"][0]]
        below_tap = (rho_p - rho_g) * theory.GRAVITY * float(row.mean()) \
            * 0.5 * run.params.resolved["cell_size"]
    return {"U": run.U, "dp": float(dp.mean()), "dp_std": float(dp.std()),
            "alpha_bed": float(np.median(dense)) if dense.size else float("nan"),
            "height": float(d["hThreshold"][sel].mean()),
            "weight": weight - below_tap, "weight_below_tap": below_tap,
            "mass_initial": ms0, "mass_final": float(d["Ms"][-1]),
            "t_end": t_end, "t_average_from": float(t[sel][0]), "samples": int(sel.sum())}


def run_all(runs: list[UmfRun], jobs: int = 1, nice: int = 10, average: float = 0.5,
            say: Callable[[str], None] = lambda s: print(s, flush=True)) -> None:
    """Write and run every case not finished yet (``jobs`` serial runs side by side)."""
    total = len(runs)
    todo = [r for r in runs if not is_finished(r)]
    for r in runs:
        if r not in todo:
            r.status = "done (earlier)"
            r.result = json.loads((r.path / RESULT).read_text())
    say(f"umf: {total} velocities, {total - len(todo)} finished earlier, {len(todo)} to run, "
        f"{jobs} at a time")
    if todo:
        check_solver(application(runs[0].params))
    lock = threading.Lock()
    done = [total - len(todo)]

    def one(run: UmfRun) -> None:
        run.path.mkdir(parents=True, exist_ok=True)
        (run.path / MARKER).unlink(missing_ok=True)
        (run.path / RESULT).unlink(missing_ok=True)
        # a rerun starts clean: no fields, output or logs of an earlier attempt (before the
        # case is written: a CFD-DEM case's initial fields are its 0/ directory)
        for old in run.path.iterdir():
            if old.is_dir() and (_is_time(old.name) or old.name.startswith("processor")
                                 or old.name in ("postProcessing", "post", "restart")):
                shutil.rmtree(old, ignore_errors=True)
        for old in run.path.glob("log.*"):
            old.unlink()
        _write(run)
        log = run.path / "log.Allrun"
        rc, run.seconds = run_command(run.path, "./Allrun", nice, log)
        solver_log = run.path / f"log.{application(run.params)}"
        if rc != 0 or _failed_logs(run.path):
            bad = solver_log if solver_log.exists() else log
            run.status = f"failed (exit {rc}), see {bad}"
        else:
            try:
                run.result = summarise(run, average)
            except UmfError as err:
                run.status = f"failed ({err}), see {solver_log}"
            else:
                run.result["seconds"] = round(run.seconds, 1)
                (run.path / RESULT).write_text(json.dumps(run.result, indent=2) + "\n")
                (run.path / MARKER).write_text(json.dumps(
                    {"digest": run.digest, "seconds": round(run.seconds, 1)}) + "\n")
                run.status = "done"
        with lock:
            done[0] += 1
            extra = (f": dp/weight = {run.result['dp'] / run.result['weight']:.3f}"
                     if run.result else "")
            say(f"[{done[0]}/{total}] U = {run.U:.4g} m/s {run.status} in "
                f"{run.seconds:.0f} s{extra}")

    if jobs <= 1:
        for r in todo:
            one(r)
    else:
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            list(pool.map(one, todo))


def _is_time(name: str) -> bool:
    try:
        float(name)
    except ValueError:
        return False
    return True


def _write(run: UmfRun) -> None:
    files = _column_files(run.params)
    for rel, text in files.items():
        target = run.path / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text)
        if rel in generator.EXECUTABLES:
            target.chmod(0o755)


# ---------------------------------------------------------------------------
# outputs
# ---------------------------------------------------------------------------
def write_csv(path: Path, runs: list[UmfRun]) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["U", "dp", "dp_over_weight", "bed_height", "dp_std", "status"])
        for r in runs:
            if r.result:
                res = r.result
                w.writerow([f"{r.U:.6g}", f"{res['dp']:.6g}", f"{res['dp'] / res['weight']:.5f}",
                            f"{res['height']:.5g}", f"{res['dp_std']:.4g}", r.status])
            else:
                w.writerow([f"{r.U:.6g}", "", "", "", "", r.status])


def plot(path: Path, u: np.ndarray, dp: np.ndarray, fit: UmfFit, col: Column,
         alpha_packed: float, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 5.0))
    umax = max(float(u.max()), fit.umf) * 1.08
    uu = np.linspace(0.0, umax, 200)
    ax.plot(u, dp, "o", color="k", label="solver runs (time-averaged)")
    ax.plot(uu, np.minimum(fit.packed_dp(uu), fit.weight * 1.3), "-", color="C0",
            label=f"packed-bed branch ({fit.branch} fit)")
    ax.axhline(fit.weight, color="C1", label="bed weight per area")
    ax.axhline(fit.plateau_level, color="C1", ls="--", lw=1,
               label=f"measured plateau ({fit.plateau_ratio:.3f} x weight)")
    ax.plot(u[fit.plateau], dp[fit.plateau], "s", mfc="none", color="C1", ms=9,
            label="plateau runs")
    v = col.base.values
    p, gas = v["particles"], v["gas"]
    eps = 1.0 - p["alpha_init"]
    ergun = theory.ergun_pressure_gradient(np.asarray(uu), p["d_p"], eps, gas["rho_g"],
                                           gas["mu_g"], v["flow"]["sphericity"]) * v["bed"]["h0"]
    ax.plot(uu, np.minimum(ergun, fit.weight * 1.3), "--", color="C2", lw=1,
            label=f"Ergun, voidage 1 - alpha_init = {eps:g}")
    if math.isfinite(alpha_packed):
        h = v["bed"]["h0"] * p["alpha_init"] / alpha_packed
        ergun = theory.ergun_pressure_gradient(np.asarray(uu), p["d_p"], 1.0 - alpha_packed,
                                               gas["rho_g"], gas["mu_g"], v["flow"]["sphericity"]) * h
        ax.plot(uu, np.minimum(ergun, fit.weight * 1.3), ":", color="C2", lw=1.5,
                label=f"Ergun, packed bed of the runs (alpha = {alpha_packed:.3f})")
    ax.axvline(fit.umf, color="C3", label=f"Umf measured = {fit.umf:.4g} m/s")
    ax.axvline(col.umf_wen_yu, color="0.5", ls=":", label=f"Wen-Yu = {col.umf_wen_yu:.4g} m/s")
    ax.set_xlim(0, umax)
    ax.set_ylim(0, fit.weight * 1.3)
    ax.set_xlabel("superficial gas velocity U [m/s]")
    ax.set_ylabel("bed pressure drop dp [Pa]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def measure(params_path: str | Path, overrides: list[str] | None = None,
            velocities: str | None = None, output: str | Path | None = None, jobs: int = 1,
            nice: int = 10, duration: float = 3.0, average: float = 0.5, cells_wide: int = 6,
            branch: str = "ergun", plateau_tolerance: float = 0.15, plateau: str = "weight",
            say: Callable[[str], None] = lambda s: print(s, flush=True)) -> dict[str, Any]:
    """Generate, run, fit and write umf.csv / umf.json / umf.png; return the summary."""
    if not 0 < average <= 1:
        raise UmfError(f"--average must be in (0, 1] (got {average})")
    _check_plateau_tolerance(plateau_tolerance)     # before any run, not after the last
    if jobs not in (1, 2):
        raise UmfError(f"--jobs must be 1 or 2 (got {jobs}); the machine has 2 cores")
    col = column(params_path, overrides, cells_wide, duration)
    out = Path(output) if output else Path(f"{Path(params_path).stem}-umf")
    out.mkdir(parents=True, exist_ok=True)
    us = parse_velocities(velocities, col.base.resolved["Umf"], col.umf_ergun_bed)
    runs = make_runs(col, us, out)
    r0 = runs[0].params.resolved
    say(f"umf column: {' x '.join(map(str, r0['cells'][:2]))} cells of "
        f"{r0['cell_size'] * 1e3:.3g} mm, {duration:g} s per run (dp averaged over the last "
        f"{average * 100:.0f} %), U = {', '.join(f'{u:.4g}' for u in us)} m/s -> {out}")
    t0 = time.monotonic()
    run_all(runs, jobs=jobs, nice=nice, average=average, say=say)
    wall = time.monotonic() - t0
    write_csv(out / "umf.csv", runs)
    failed = [r for r in runs if not r.result]
    if failed:
        raise UmfError("run(s) failed: " + "; ".join(f"U = {r.U:.4g} m/s {r.status}"
                                                      for r in failed))
    u = np.array([r.U for r in runs])
    dp = np.array([r.result["dp"] for r in runs])
    weight = float(np.mean([r.result["weight"] for r in runs]))
    fit = fit_umf(u, dp, weight, branch=branch, plateau_tolerance=plateau_tolerance)
    if plateau == "measured":
        fit.umf = fit.umf_plateau
    elif plateau != "weight":
        raise UmfError(f"--plateau must be 'weight' or 'measured' (got {plateau!r})")
    lost = [r for r in runs if r.result["mass_final"] < 0.99 * r.result["mass_initial"]]
    if lost:
        fit.warnings.append("solids left the column at U = " + ", ".join(
            f"{r.U:.4g}" for r in lost) + " m/s (more than 1 % of the mass)")
    # the packing the solver's bed actually has on the packed branch (it may compact
    # from alpha_init under its weight) and the Ergun Umf there
    alpha_packed = float(np.nanmean([runs[i].result["alpha_bed"] for i in fit.packed]))
    pv, gv = col.base.values["particles"], col.base.values["gas"]
    umf_ergun_packed = theory.ergun_umf(pv["d_p"], pv["rho_p"], gv["rho_g"], gv["mu_g"],
                                         1.0 - alpha_packed,
                                         col.base.values["flow"]["sphericity"])
    app = application(runs[0].params)
    date = datetime.date.today().isoformat()
    line = f"Umf = {fit.umf:.4g}  # measured in {app}, {date}, {len(runs)} runs"
    summary = {
        "Umf": fit.umf, "line": line, "application": app, "date": date, "runs": len(runs),
        "mode": "independent runs from the initial packing (ascending set)",
        "parameters": str(params_path), "set": list(overrides or []),
        "bed_weight": weight, "bed_weight_alpha_init": col.weight,
        "branch": {"form": fit.branch, "a": fit.a, "b": fit.b},
        "packed_runs": [float(u[i]) for i in fit.packed],
        "plateau_runs": [float(u[i]) for i in fit.plateau],
        "plateau_level": fit.plateau_level, "plateau_ratio": fit.plateau_ratio,
        "Umf_plateau": fit.umf_plateau, "Umf_meets": plateau,
        "alpha_packed": alpha_packed, "Umf_ergun_packed": umf_ergun_packed,
        "Umf_ergun_alpha_init": col.umf_ergun_bed, "Umf_wen_yu": col.umf_wen_yu,
        "Umf_parameter_file": col.base.resolved["Umf"],
        "Umf_parameter_file_source": col.base.resolved["Umf_source"],
        "column": {"cells": r0["cells"], "cell_size": r0["cell_size"],
                   "width": runs[0].params.values["bed"]["width"],
                   "height": runs[0].params.values["bed"]["height"],
                   "duration": duration, "average_fraction": average,
                   "alpha_init": col.base.values["particles"]["alpha_init"]},
        "wall_seconds": round(wall, 1),
        "solver_seconds": round(sum(r.result.get("seconds", 0.0) for r in runs), 1),
        "warnings": fit.warnings,
        "data": [r.result for r in runs],
    }
    (out / "umf.json").write_text(json.dumps(summary, indent=2) + "\n")
    plot(out / "umf.png", u, dp, fit, col, alpha_packed,
         f"{Path(params_path).name}: Umf = {fit.umf:.4g} m/s measured in {app}\n"
         f"Ergun(1 - alpha_init) {col.umf_ergun_bed:.4g}, Ergun(1 - alpha_packed) "
         f"{umf_ergun_packed:.4g}, Wen-Yu {col.umf_wen_yu:.4g} m/s")
    return summary


def command(args: Any) -> int:
    """The ``vibrobed-case umf`` subcommand (argparse namespace from cli.py)."""
    try:
        s = measure(args.params, args.set, args.velocities, args.output, jobs=args.jobs,
                    nice=args.nice, duration=args.duration, average=args.average,
                    cells_wide=args.cells_wide, branch=args.branch,
                    plateau_tolerance=args.plateau_tolerance, plateau=args.plateau)
    except UmfError as err:
        print(f"vibrobed-case umf: error: {err}", file=sys.stderr, flush=True)
        return 1
    for w in s["warnings"]:
        print(f"warning: {w}", file=sys.stderr)
    print(f"packed bed: alpha = {s['alpha_packed']:.4f} (alpha_init "
          f"{s['column']['alpha_init']:g}), Ergun Umf there {s['Umf_ergun_packed']:.4g} m/s; "
          f"plateau {s['plateau_ratio']:.3f} x bed weight, met at {s['Umf_plateau']:.4g} m/s")
    print(f"Umf measured {s['Umf']:.4g} m/s; Ergun at 1 - alpha_init "
          f"{s['Umf_ergun_alpha_init']:.4g} m/s, Wen-Yu {s['Umf_wen_yu']:.4g} m/s, parameter "
          f"file {s['Umf_parameter_file']:.4g} m/s; {s['wall_seconds']:.0f} s")
    print("paste into [flow] of the parameter file:")
    print(s["line"])
    return 0
