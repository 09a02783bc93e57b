"""vibroBed stability suite: the stiff and extreme scenes, their runs and checks.

Each two-fluid scene is a base parameter file (``base.toml`` beside this module for the reduced
8 x 16 cell scenes, ``cases/examples/vibratedBed.toml`` for the full ones) plus ``--set``
overrides of ``vibrobed-case new``; a few scenes the generator refuses on purpose (alpha_init
above alpha_max, U = 0) get one documented edit of the generated case.  The small CFD-DEM scenes are
written with ``vibrobed.stability.cfddem_case`` (a box with a lattice of parcels, smaller than
the generator's CFD-DEM cases).  Every
scene runs decomposed on DEFAULT_RANKS (2) MPI ranks unless a caller asks for another count.

A run is classified from its outputs only:
  survived        reached endTime; no NaN/Inf in the log or the final fields;
                  -ALPHA_UNDERSHOOT <= alpha <= max(alpha_max, alpha_0) + ALPHA_EXCESS at every
                  PIMPLE iteration (the solver's Min/Max(alpha.particles) lines);
                  solids mass (bedMonitor Ms) within MASS_RTOL of its first value (DEM: particles
                  remaining + counted as lost = initial); smallest time step >= DT_FLOOR x maxDeltaT
  stopped clearly non-zero exit with a FOAM FATAL (IO) ERROR or LIGGGHTS ERROR message
  failed          anything else (crash without message, NaN, unbounded alpha, mass lost, dt collapse)

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..errors import VibrobedError
from ..foamenv import repo_root, sourced_environment
from ..provenance import head_commit
from ..readers import read_bed_monitor, read_internal_field
from .cfddem_case import CfdDemCase

REPO = repo_root()
REDUCED_BASE = Path(__file__).resolve().parent / "base.toml"
FULL_BASE = REPO / "cases" / "examples" / "vibratedBed.toml"

MODELS = ("GuoBoyce", "SrivastavaSundaresan", "SchaefferAlphaMax")

# Every scene runs on this many MPI ranks unless told otherwise (reduced and full size; two-fluid
# scenes: decomposePar into side-by-side columns, 4 x 16 cells per rank in the reduced bed;
# CFD-DEM scenes: 1 x 2 x 1 along the height, cfddem_case's decomposeParDict).
DEFAULT_RANKS = 2

# --- stated tolerances of the checks -------------------------------------------------------
ALPHA_EXCESS = 0.01       # alpha may exceed max(alpha_max, alpha_0) by this much
ALPHA_UNDERSHOOT = 1e-6   # alpha may dip below 0 by this much (solver round-off)
MASS_RTOL = 1e-4          # relative solids mass change allowed over the run
DT_FLOOR = 1e-3           # smallest time step allowed, as a fraction of maxDeltaT

SURVIVED, STOPPED, FAILED = "survived", "stopped clearly", "failed"

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?nan|[-+]?inf"
_NONFINITE = re.compile(r"(?<![A-Za-z_])[-+]?(nan|inf|infinity)(?![A-Za-z_])", re.I)
_FATAL = re.compile(r"--> FOAM FATAL (?:IO )?ERROR[^\n]*\n(.*?)(?:\n\s*\n|From )", re.S)
_RANK_PREFIX = re.compile(r"^\[\d+\] ?", re.M)   # "[1] " before every line of a parallel error


@dataclass
class Scene:
    """One two-fluid scene: generator overrides plus an optional edit of the written case."""

    name: str
    description: str
    overrides: dict[str, object] = field(default_factory=dict)
    full_overrides: dict[str, object] = field(default_factory=dict)   # extra, full size only
    alpha_init: float | None = None       # set after generation (above alpha_max)
    zero_inlet: bool = False              # inlet velocity set to 0 after generation
    dem: bool = False


TFM_SCENES: list[Scene] = [
    Scene("reference", "the paper's operating point (5 Hz, 4.5 mm, U/Umf 1.4)"),
    Scene("overpacked", "initial packing 0.64 above alpha_max 0.63 (1e24 Pa Schaeffer term)",
          {"particles.alpha_init": 0.63}, alpha_init=0.64),
    Scene("liftoff", "Gamma = 1.51 (A = 15 mm at 5 Hz): bed lift-off, gas gap at the distributor",
          {"vibration.amplitude": 0.015}),
    Scene("packed", "U = 0: vibrated packed bed (inlet velocity set to 0)",
          {"flow.U_Umf": 1.0}, zero_inlet=True),
    Scene("fine", "fine powder d_p = 60 um",
          {"particles.d_p": 60e-6}),
    Scene("heavy", "heavy particles rho_p = 6000, d_p = 600 um, U/Umf = 3",
          {"particles.d_p": 600e-6, "particles.rho_p": 6000.0, "flow.U_Umf": 3.0,
           "bed.height": 0.096}, {"bed.height": 0.35}),
    Scene("f50", "50 Hz vibration, A = 45 um (Gamma = 0.45), 3 periods (full: 10)",
          {"vibration.frequency": 50.0, "vibration.amplitude": 4.5e-5,
           "time.end_periods": 3, "time.write_periods": 3, "time.frames_per_period": 1},
          {"time.end_periods": 10, "time.write_periods": 10}),
    Scene("empty", "near-empty domain: h0 = 4 mm, one cell row of bed",
          {"bed.h0": 0.004, "mesh.min_cells": 1}),
]

DEM_SCENES: list[Scene] = [
    Scene("dem-overlap", "CFD-DEM: lattice spacing 0.9 d_p, every neighbour overlaps by 10 %",
          dem=True),
    Scene("dem-escape", "CFD-DEM: open top, gas at 8 m/s blows the bed out of the domain",
          dem=True),
]

ALL_SCENES = {s.name: s for s in TFM_SCENES + DEM_SCENES}


@dataclass
class Result:
    scene: str
    model: str
    status: str
    reason: str
    steps: int
    sim_time: float
    end_time: float
    wall_time: float
    min_dt: float
    max_alpha: float
    min_alpha: float
    mass_error: float
    ranks: int
    case: str = ""
    commit: str = ""               # checkout HEAD when the cell ran (vibrobed.provenance)

    def row(self) -> dict:
        return asdict(self)


# ----------------------------------------------------------------------- generation
def _toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    return repr(value)


# The suite stresses the solver's upstream formulation on a uniform bed: cell-centred momentum,
# the relative-velocity Courant limit on every face, no seed (the scenes that edit the initial
# packing need the bed setFields writes); the full-size scenes on the 4 mm mesh they were run on.
UPSTREAM_NUMERICS: dict[str, object] = {
    "numerics.face_momentum": False,
    "numerics.ur_courant_min_alpha": 0.0,
    "perturbation.alpha_amplitude": 0.0,
}
FULL_CELL_SIZE = "4 mm"
#: formulations a scene can run with: the suite's ("upstream") and whatever the generator gives a
#: file that leaves the numerics and the seed out ("defaults")
FORMULATIONS = ("upstream", "defaults")


def generate_command(scene: Scene, model: str, case: Path, size: str = "reduced",
                     ranks: int | None = None, end_periods: float | None = None,
                     formulation: str = "upstream") -> list[str]:
    """The ``vibrobed-case new`` command that writes the scene (a user can run it too)."""
    if formulation not in FORMULATIONS:
        raise ValueError(f"formulation must be one of {', '.join(FORMULATIONS)}, not {formulation!r}")
    base = REDUCED_BASE if size == "reduced" else FULL_BASE
    sets: dict[str, object] = {"friction.model": model}
    if formulation == "upstream":
        sets.update(UPSTREAM_NUMERICS)
    elif scene.alpha_init is not None:
        sets["perturbation.alpha_amplitude"] = 0.0   # the packing edit needs setFields' bed
    if size != "reduced":
        sets.update({"run.analyse": False, "time.end_periods": 2, "time.write_periods": 2,
                     "mesh.cell_size": FULL_CELL_SIZE})
        sets.update(scene.overrides)
        sets.update(scene.full_overrides)
        if "mesh.min_cells" in sets:
            sets["bed.h0"] = 0.004
    else:
        sets.update(scene.overrides)
    if model == "SrivastavaSundaresan":
        sets["friction.coefficients"] = {"Fr": 0.05, "r": 2, "s": 5, "phi": 28.5}
    if ranks is not None:
        sets["run.ranks"] = ranks
    if end_periods is not None:
        sets["time.end_periods"] = end_periods
        sets["time.write_periods"] = end_periods
    cmd = ["vibrobed-case", "new", str(base), "-o", str(case), "--force"]
    for key, value in sets.items():
        if isinstance(value, dict):
            text = "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"
        else:
            text = _toml_value(value)
        cmd += ["--set", f"{key}={text}"]
    return cmd


def _edit_case(scene: Scene, case: Path) -> None:
    """The documented post-generation edits; the final fields are written in ASCII for the check."""
    ctrl = case / "system" / "controlDict"
    ctrl.write_text(re.sub(r"^writeFormat\s+\w+;", "writeFormat     ascii;", ctrl.read_text(),
                           flags=re.M))
    if scene.alpha_init is not None:
        sf = case / "system" / "setFieldsDict"
        text, n = re.subn(r"(regions.*?volScalarFieldValue\s+alpha\.particles\s+)[-+.\deE]+",
                          rf"\g<1>{scene.alpha_init}", sf.read_text(), flags=re.S)
        if n != 1:
            raise RuntimeError(f"cannot set alpha_init in {sf}")
        sf.write_text(text)
    if scene.zero_inlet:
        ua = case / "0.orig" / "U.air"
        text, n = re.subn(r"(inletVelocity\s+uniform\s+)\([^)]*\)", r"\1(0 0 0)", ua.read_text())
        if n != 1:
            raise RuntimeError(f"cannot zero the inlet velocity in {ua}")
        ua.write_text(text)


# ----------------------------------------------------------------------- reading a run
def _floats(pattern: str, text: str) -> np.ndarray:
    return np.array([float(m) for m in re.findall(pattern, text)], dtype=float)


def fatal_message(log: str) -> str:
    """First line(s) of the FOAM FATAL / LIGGGHTS ERROR message, '' if there is none."""
    log = _RANK_PREFIX.sub("", log)
    m = _FATAL.search(log)
    if m:
        return " ".join(m.group(1).split())[:600]
    m = re.search(r"^ERROR[^\n]*", log, re.M)
    return m.group(0).strip()[:300] if m else ""


def time_dirs(case: Path) -> list[Path]:
    """Every time folder of the case and of its processor* folders (decomposed runs)."""
    roots = [case] + sorted(case.glob("processor*"))
    out = []
    for root in roots:
        for tdir in root.iterdir():
            if not tdir.is_dir():
                continue
            try:
                float(tdir.name)
            except ValueError:
                continue
            out.append(tdir)
    return out


def nonfinite_in_fields(case: Path) -> list[str]:
    """Names of written (ASCII) fields holding nan/inf, over all time folders (and ranks)."""
    bad = []
    for tdir in time_dirs(case):
        for f in tdir.iterdir():
            if f.is_file():
                body = f.read_text(errors="replace").split("FoamFile", 1)[-1]
                if _NONFINITE.search(body.split("}", 1)[-1]):
                    bad.append(str(f.relative_to(case)))
    return bad


def classify_tfm(case: Path, log: str, returncode: int, wall: float, alpha_limit: float,
                 end_time: float, max_dt: float, scene: str, model: str, ranks: int) -> Result:
    times = np.array([float(t) for t in re.findall(r"^Time = (\S+)\s*$", log, re.M)])
    dts = np.diff(np.concatenate([[0.0], times])) if times.size else np.array([np.nan])
    amin = _floats(r"Min\(alpha\.particles\) = (" + _NUM + ")", log)
    amax = _floats(r"Max\(alpha\.particles\) = (" + _NUM + ")", log)
    try:
        ms = read_bed_monitor(case)["Ms"]
    except VibrobedError:          # no output: the run stopped before its first write
        ms = np.array([np.nan])
    mass_err = float(np.max(np.abs(ms - ms[0])) / abs(ms[0])) if ms.size and ms[0] else math.nan
    res = Result(scene, model, FAILED, "", int(times.size), float(times[-1]) if times.size else 0.0,
                 end_time, wall, float(np.min(dts)) if dts.size else math.nan,
                 float(np.max(amax)) if amax.size else math.nan,
                 float(np.min(amin)) if amin.size else math.nan, mass_err, ranks, str(case))
    fatal = fatal_message(log)
    if returncode != 0:
        res.status, res.reason = (STOPPED, fatal) if fatal else (FAILED, f"exit {returncode} "
                                                                 "without a FOAM FATAL message")
        return res
    problems = []
    if _NONFINITE.search(log):
        problems.append("nan/inf in the log")
    bad_fields = nonfinite_in_fields(case)
    if bad_fields:
        problems.append("nan/inf in " + ", ".join(bad_fields[:4]))
    if not times.size or times[-1] < end_time * (1 - 1e-6) or "\nEnd" not in log:
        problems.append(f"did not reach endTime {end_time}")
    if not amax.size or not np.all(np.isfinite(amax)) or res.max_alpha > alpha_limit:
        problems.append(f"max alpha {res.max_alpha:.6g} > {alpha_limit:.6g}")
    if not amin.size or res.min_alpha < -ALPHA_UNDERSHOOT:
        problems.append(f"min alpha {res.min_alpha:.3g} < 0")
    if not (mass_err <= MASS_RTOL):
        problems.append(f"solids mass error {mass_err:.3g} > {MASS_RTOL}")
    if not (res.min_dt >= DT_FLOOR * max_dt):
        problems.append(f"min deltaT {res.min_dt:.3g} < {DT_FLOOR} x maxDeltaT {max_dt:.3g}")
    if problems:
        res.reason = "; ".join(problems)
    else:
        res.status = SURVIVED
    return res


# ----------------------------------------------------------------------- running
def foam_env() -> dict[str, str]:
    """The sourced OpenFOAM environment; MPI ranks waiting for a message yield their core (on
    a shared 2-core machine a busy-polling rank starves its partner: measured 30x slower)."""
    env = dict(sourced_environment())
    env.setdefault("OMPI_MCA_mpi_yield_when_idle", "1")
    return env


def run_tfm(scene: Scene, model: str, workdir: Path, size: str = "reduced",
            ranks: int | None = None, end_periods: float | None = None,
            timeout: float = 3600, nice: int = 10, formulation: str = "upstream") -> Result:
    """Generate, run (Allrun) and classify one two-fluid scene."""
    env = foam_env()
    suffix = "" if formulation == "upstream" else f"-{formulation}"
    case = Path(workdir) / f"{scene.name}-{model}{suffix}"
    # a fresh folder: Allrun's RunFunctions skip every step whose log file is already there
    shutil.rmtree(case, ignore_errors=True)
    gen = subprocess.run(generate_command(scene, model, case, size, ranks, end_periods,
                                          formulation),
                         env=env, capture_output=True, text=True)
    if gen.returncode != 0:
        raise RuntimeError(f"vibrobed-case refused scene {scene.name}:\n{gen.stdout}{gen.stderr}")
    _edit_case(scene, case)
    info = json.loads((case / "vibrobed-case.json").read_text())
    par, resolved = info["parameters"], info["resolved"]
    alpha0 = scene.alpha_init or par["particles"]["alpha_init"]
    limit = max(par["particles"]["alpha_max"], alpha0) + ALPHA_EXCESS
    t0 = time.monotonic()
    proc = subprocess.run(["nice", "-n", str(nice), "./Allrun"], cwd=case, env=env,
                          capture_output=True, text=True, timeout=timeout)
    wall = time.monotonic() - t0
    logf = case / "log.vibratedTwoPhaseEulerFoam"
    log = logf.read_text(errors="replace") if logf.exists() else proc.stdout + proc.stderr
    rc = proc.returncode
    if rc != 0 and logf.exists() and "\nEnd" not in log and not fatal_message(log):
        # Allrun hides the solver's status; a missing 'End' with no message is a crash
        log += proc.stdout + proc.stderr
    return classify_tfm(case, log, rc, wall, limit, resolved["end_time"],
                        resolved["max_deltaT"], scene.name, model, par["run"]["ranks"])


def _dem_case(scene: Scene, size: str) -> CfdDemCase:
    scale = 1 if size == "reduced" else 2
    if scene.name == "dem-overlap":
        return CfdDemCase(size=(8.4e-3, 27.3e-3 * scale, 8.4e-3), cells=(4, 13 * scale, 4),
                          u_in=0.5, lattice_spacing=0.9e-3, bed_height=8.4e-3,
                          void_fraction="divided", end_time=0.02 * scale,
                          write_interval=0.02 * scale,
                          dt_dem=5e-6, coupling_interval=10,
                          frame={"amplitude": 2e-3, "frequency": 10})
    return CfdDemCase(size=(8.4e-3, 27.3e-3, 8.4e-3), cells=(4, 13, 4), u_in=8.0,
                      bed_height=8.4e-3, void_fraction="divided", end_time=0.03 * scale,
                      write_interval=0.01 * scale, neighbor_skin=2e-3, extra_liggghts="unfix w3")


def _written_void_fractions(case: Path) -> np.ndarray:
    """Every voidfraction value written at t > 0, on every rank (NaN if a file holds a
    non-number)."""
    vals = []
    for tdir in time_dirs(case):
        f = tdir / "voidfraction"
        try:
            if float(tdir.name) <= 0 or not f.is_file():
                continue
            vals.append(read_internal_field(f).ravel())
        except (ValueError, VibrobedError):
            vals.append(np.array([np.nan]))
    return np.concatenate(vals) if vals else np.array([])


def _dem_atoms(case: Path) -> np.ndarray:
    log = case / "log.liggghts"
    if not log.exists():
        return np.array([])
    vals = re.findall(r"^\s*\d+\s+(\d+)\s+" + r"(?:" + _NUM + r")\s*$",
                      log.read_text(errors="replace"), re.M)
    return np.array([int(v) for v in vals])


def run_dem(scene: Scene, workdir: Path, size: str = "reduced", ranks: int = DEFAULT_RANKS,
            timeout: float = 3600, nice: int = 10) -> Result:
    """Write, run and classify one CFD-DEM scene (particle count conservation as mass check)."""
    env = foam_env()
    spec = _dem_case(scene, size)
    shutil.rmtree(Path(workdir) / scene.name, ignore_errors=True)
    case = spec.write(Path(workdir) / scene.name)
    ctrl = case / "system" / "controlDict"
    subprocess.run(["blockMesh"], cwd=case, env=env, capture_output=True, check=True)
    cmd = ["nice", "-n", str(nice), "vibratedCfdDemFoam"]
    if ranks > 1:
        subprocess.run(["decomposePar", "-force"], cwd=case, env=env, capture_output=True,
                       check=True)
        cmd = ["nice", "-n", str(nice), str(REPO / "bin" / "vibrobed-mpirun"), "-np", str(ranks),
               "vibratedCfdDemFoam", "-parallel"]
    t0 = time.monotonic()
    proc = subprocess.run(cmd, cwd=case, env=env, capture_output=True, text=True,
                          timeout=timeout)
    wall = time.monotonic() - t0
    log = proc.stdout + proc.stderr
    (case / "log.solver").write_text(log)
    times = np.array([float(t) for t in re.findall(r"^Time = (\S+)\s*$", log, re.M)])
    dts = np.diff(times) if times.size > 1 else np.array([spec.dt_dem * spec.coupling_interval])
    eps_min = _written_void_fractions(case)
    lost = re.findall(r"\((\d+) in total, (\d+) remain\)", log)
    atoms = _dem_atoms(case)
    n0 = int(atoms[0]) if atoms.size else 0
    if lost:
        total, remain = int(lost[-1][0]), int(lost[-1][1])
    else:
        total, remain = 0, int(atoms[-1]) if atoms.size else 0
    mass_err = abs(remain + total - n0) / n0 if n0 else math.nan
    res = Result(scene.name, "DEM", FAILED, "", int(times.size),
                 float(times[-1]) if times.size else 0.0, spec.end_time, wall,
                 float(np.min(dts)) if dts.size else math.nan,
                 float(1 - np.min(eps_min)) if eps_min.size else math.nan,
                 float(1 - np.max(eps_min)) if eps_min.size else math.nan,
                 mass_err, ranks, str(case))
    fatal = fatal_message(log) or fatal_message((case / "log.liggghts").read_text(errors="replace")
                                                if (case / "log.liggghts").exists() else "")
    if proc.returncode != 0:
        res.status, res.reason = (STOPPED, fatal) if fatal else (
            FAILED, f"exit {proc.returncode} without a FOAM FATAL or LIGGGHTS ERROR message")
        return res
    problems = []
    if _NONFINITE.search(log):
        problems.append("nan/inf in the log")
    bad = nonfinite_in_fields(case)
    if bad:
        problems.append("nan/inf in " + ", ".join(bad[:4]))
    if not times.size or times[-1] < spec.end_time * (1 - 1e-6):
        problems.append("did not reach endTime")
    if not (mass_err == 0):
        problems.append(f"particles not accounted for: {n0} at start, {remain} remain, "
                        f"{total} counted as lost")
    if not eps_min.size:
        problems.append("no voidfraction written")
    elif not np.all(np.isfinite(eps_min)) or np.min(eps_min) <= 0 or np.max(eps_min) > 1 + 1e-12:
        problems.append("void fraction outside (0, 1]")
    res.reason = "; ".join(problems) if problems else f"{total} particles left, {remain} remain"
    if not problems:
        res.status = SURVIVED
    return res


def run_scene(name: str, model: str, workdir: Path, size: str = "reduced",
              ranks: int | None = None, end_periods: float | None = None,
              formulation: str = "upstream") -> Result:
    """Run and classify one cell; the result records the commit it ran from.  ``formulation``
    "defaults" runs a two-fluid scene with the generator's default numerics and seed."""
    scene = ALL_SCENES[name]
    if ranks is None:
        ranks = DEFAULT_RANKS
    commit = head_commit(REPO)
    if scene.dem:
        result = run_dem(scene, workdir, size, ranks)
    else:
        result = run_tfm(scene, model, workdir, size, ranks, end_periods,
                         formulation=formulation)
    result.commit = commit
    return result


def cells() -> list[tuple[str, str]]:
    """Every (scene, model) cell of the table."""
    return [(s.name, m) for s in TFM_SCENES for m in MODELS] + [(s.name, "DEM") for s in DEM_SCENES]
