"""vibroBed: read, override, validate and resolve a vibrated-bed parameter file.

``load(path, overrides)`` returns a :class:`Params`: the validated parameter
set (defaults filled in) and the resolved quantities the generator writes
(U, Umf and its source, Gamma, f_r*, time-step limit, cell counts, ...).
Every problem is reported as a :class:`ParamError` whose lines name the key.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import copy
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vibrobed import theory

from . import dem, perturbation, shaker
from .schema import (FRICTION_MODELS, FRICTION_OPTIONAL, FRICTION_WORD_COEFFS, SCHEMA, Key,
                     defaults, fill_solver_defaults)


class ParamError(ValueError):
    """A parameter file that cannot make a case; ``problems`` name the keys."""

    def __init__(self, problems: list[str], source: str = "") -> None:
        self.problems = problems
        self.source = source
        head = f"invalid parameters{f' in {source}' if source else ''}:"
        super().__init__("\n  ".join([head, *problems]))


@dataclass
class Params:
    values: dict[str, dict[str, Any]]     # validated, defaults filled in
    resolved: dict[str, Any]              # derived quantities
    warnings: list[str]
    source: str = ""
    files: dict[str, str] = field(default_factory=dict)   # extra case files (shaker table)


# ---------------------------------------------------------------------------
# reading and overrides
# ---------------------------------------------------------------------------
def read_toml(path: str | Path) -> dict[str, Any]:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise ParamError([f"cannot read the parameter file: {err.strerror}"], str(path)) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ParamError([f"not valid TOML: {err}"], str(path)) from None


def parse_override(item: str) -> tuple[str, Any]:
    """'section.key=value' -> (dotted key, value); value read as TOML, else a string."""
    if "=" not in item:
        raise ParamError([f"--set '{item}': expected section.key=value"])
    key, text = (s.strip() for s in item.split("=", 1))
    if key.count(".") < 1:
        raise ParamError([f"--set '{item}': the key must be section.key (e.g. vibration.frequency)"])
    try:
        value = tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        value = text
    return key, value


def set_dotted(raw: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    node = raw
    for p in parts[:-1]:
        node = node.setdefault(p, {})
        if not isinstance(node, dict):
            raise ParamError([f"{key}: '{p}' is not a section"])
    node[parts[-1]] = value


def get_dotted(values: dict[str, Any], key: str) -> Any:
    node: Any = values
    for p in key.split("."):
        node = node[p]
    return node


# ---------------------------------------------------------------------------
# validation
# ---------------------------------------------------------------------------
def _check_value(name: str, key: Key, value: Any, problems: list[str]) -> Any:
    # bool is an int in Python: refuse it where a number is meant, and vice versa
    if isinstance(value, bool) and bool not in key.type:
        problems.append(f"{name}: expected {_types(key)}, got a boolean ({value!r})")
        return None
    if not isinstance(value, key.type):
        problems.append(f"{name}: expected {_types(key)}, got {type(value).__name__} ({value!r})")
        return None
    if isinstance(value, float) and not math.isfinite(value):
        problems.append(f"{name}: must be a finite number (got {value})")
        return None
    if key.choices is not None and isinstance(value, str) and value not in key.choices:
        also = " or a number" if float in key.type else ""
        problems.append(f"{name}: must be one of {', '.join(key.choices)}{also} (got '{value}')")
        return None
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if key.gt is not None and not value > key.gt:
            problems.append(f"{name}: must be > {key.gt:g} (got {value:g})")
        if key.min is not None and not value >= key.min:
            what = "negative" if key.min == 0 else f"< {key.min:g}"
            problems.append(f"{name}: must be >= {key.min:g} (got {value:g}, {what})")
        if key.lt is not None and not value < key.lt:
            problems.append(f"{name}: must be < {key.lt:g} (got {value:g})")
        if key.max is not None and not value <= key.max:
            problems.append(f"{name}: must be <= {key.max:g} (got {value:g})")
        if isinstance(value, int) and float in key.type:
            value = float(value)
    if isinstance(value, list) and key.length is not None:
        if len(value) != key.length or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
            problems.append(f"{name}: expected {key.length} numbers (got {value!r})")
            return None
        value = [float(x) for x in value]
    return value


def _types(key: Key) -> str:
    names = {int: "an integer", float: "a number", str: "a string", bool: "a boolean",
             list: "an array", dict: "a table"}
    if set(key.type) == {int, float}:
        return "a number"
    return " or ".join(dict.fromkeys(names[t] for t in key.type if not (
        t is int and float in key.type)))


def validate(raw: dict[str, Any], source: str = "") -> tuple[dict[str, dict[str, Any]], list[str]]:
    """Fill defaults and check every key; raise ParamError listing all problems."""
    problems: list[str] = []
    values = defaults()
    for sname, sval in raw.items():
        if sname not in SCHEMA:
            problems.append(f"{sname}: unknown section (known: {', '.join(SCHEMA)})")
            continue
        if not isinstance(sval, dict):
            problems.append(f"{sname}: expected a [{sname}] table, got {type(sval).__name__}")
            continue
        sec = SCHEMA[sname]
        target = values.setdefault(sname, {k: copy.deepcopy(v.default)
                                           for k, v in sec.keys.items()})
        for kname, kval in sval.items():
            full = f"{sname}.{kname}"
            if kname not in sec.keys:
                hint = _close(kname, sec.keys)
                problems.append(f"{full}: unknown key{hint} (known: {', '.join(sec.keys)})")
                continue
            checked = _check_value(full, sec.keys[kname], kval, problems)
            if checked is not None:
                target[kname] = checked
    if not problems:
        fill_solver_defaults(values)
        _check_consistency(values, problems)
    if problems:
        raise ParamError(problems, source)
    return values, _warnings(values)


def _close(name: str, known: dict[str, Any]) -> str:
    import difflib
    m = difflib.get_close_matches(name, list(known), n=1)
    return f" (did you mean '{m[0]}'?)" if m else ""


def _check_consistency(v: dict[str, dict[str, Any]], problems: list[str]) -> None:
    p, bed, flow, fr = v["particles"], v["bed"], v["flow"], v["friction"]
    if bed["h0"] >= bed["height"]:
        problems.append(f"bed.h0: the initial bed ({bed['h0']:g} m) must be lower than "
                        f"bed.height ({bed['height']:g} m)")
    if p["alpha_init"] > p["alpha_max"]:
        problems.append(f"particles.alpha_init: {p['alpha_init']:g} is above "
                        f"particles.alpha_max = {p['alpha_max']:g}")
    if fr["alpha_min_friction"] >= p["alpha_max"]:
        problems.append(f"friction.alpha_min_friction: {fr['alpha_min_friction']:g} must be below "
                        f"particles.alpha_max = {p['alpha_max']:g}")
    umf = flow["Umf"]
    if isinstance(umf, str):
        if umf not in ("wen-yu", "ergun"):
            problems.append(f"flow.Umf: must be 'wen-yu', 'ergun' or a measured value in m/s "
                            f"(got '{umf}')")
    elif isinstance(umf, bool) or not umf > 0:
        problems.append(f"flow.Umf: a measured value must be > 0 m/s (got {umf!r})")
    direction = v["vibration"]["direction"]
    if math.sqrt(sum(x * x for x in direction)) == 0:
        problems.append("vibration.direction: must not be the zero vector")
    try:
        cell = cell_size(v["mesh"]["cell_size"], p["d_p"])
    except ValueError as err:
        problems.append(f"mesh.cell_size: {err}")
    else:
        n = v["mesh"]["min_cells"]
        for what, length in (("bed.h0", bed["h0"]), ("bed.width", bed["width"])):
            if cell > length / n:
                problems.append(
                    f"mesh.cell_size: {cell * 1e3:g} mm is coarser than the bed: {what} = "
                    f"{length * 1e3:g} mm needs at least mesh.min_cells = {n} cells "
                    f"(cell size <= {length / n * 1e3:g} mm)")
        if bed["geometry"] == "3D" and cell > bed["thickness"]:
            problems.append(f"mesh.cell_size: {cell * 1e3:g} mm is coarser than the 3D bed "
                            f"thickness {bed['thickness'] * 1e3:g} mm")
    coeffs = fr["coefficients"]
    known = (*FRICTION_MODELS[fr["model"]], *FRICTION_OPTIONAL.get(fr["model"], ()))
    for name, val in coeffs.items():
        if name not in known:
            problems.append(f"friction.coefficients.{name}: unknown coefficient of "
                            f"{fr['model']} (known: {', '.join(known) or 'none'})")
        elif name in FRICTION_WORD_COEFFS:
            if val not in FRICTION_WORD_COEFFS[name]:
                problems.append(f"friction.coefficients.{name}: expected one of "
                                f"{', '.join(FRICTION_WORD_COEFFS[name])}, got {val!r}")
        elif isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val):
            problems.append(f"friction.coefficients.{name}: expected a number, "
                            f"got {type(val).__name__} ({val!r})")
    osc = v.get("inlet_oscillation")
    if osc is not None:
        mean = osc["mean"] if osc["mean"] is not None else flow["U_Umf"]
        if mean - osc["amplitude"] < 0:
            problems.append(f"inlet_oscillation.amplitude: {osc['amplitude']:g} exceeds the mean "
                            f"{mean:g}: the inlet would suck gas in")
        perturbation = v.get("perturbation")
        if (perturbation is not None and perturbation["inlet_amplitude"] > 0
                and osc["amplitude"] > 0):
            # the oscillating inlet is one uniform sine (uniformFixedValue): no face-by-face list;
            # an amplitude of 0 is a steady inlet at the mean, which takes the noise
            problems.append("perturbation.inlet_amplitude: the inlet is the uniform sine of "
                            "[inlet_oscillation], which takes no face-by-face noise; leave one "
                            "of the two out")
    try:
        cell_m: float | None = cell_size(v["mesh"]["cell_size"], p["d_p"])
    except ValueError:
        cell_m = None
    dem.check(v, problems, cell_m)
    if "slurm" in v:
        _check_slurm(v["slurm"], v["run"]["ranks"], problems)


_SLURM_TIME_RE = re.compile(r"^(\d+-)?\d{1,3}(:\d{2}){0,2}$|^\d+-\d{1,2}$")
_SLURM_MEM_RE = re.compile(r"^\d+[KMGT]?$")


def _check_slurm(s: dict[str, Any], ranks: int, problems: list[str]) -> None:
    """The [slurm] section: SLURM's time and memory formats, nodes that the ranks can fill,
    #SBATCH options that are options, single-line strings."""
    for key in ("time", "table_time"):
        value = s[key]
        if isinstance(value, int) and value <= 0:
            problems.append(f"slurm.{key}: a time limit in minutes must be > 0 (got {value})")
        elif isinstance(value, str) and not _SLURM_TIME_RE.match(value.strip()):
            problems.append(f"slurm.{key}: '{value}' is not a SLURM time limit (minutes, "
                            "'HH:MM:SS', 'MM:SS' or 'D-HH:MM:SS')")
    if s["nodes"] is not None and s["nodes"] > ranks:
        problems.append(f"slurm.nodes: {s['nodes']} nodes for run.ranks = {ranks} tasks would "
                        "leave a node without a rank")
    if s["ntasks_per_node"] is not None and s["nodes"] is not None \
            and s["ntasks_per_node"] * s["nodes"] < ranks:
        problems.append(f"slurm.ntasks_per_node: {s['ntasks_per_node']} x slurm.nodes = "
                        f"{s['nodes']} holds fewer than run.ranks = {ranks} tasks")
    if s["mem_per_cpu"] is not None and not _SLURM_MEM_RE.match(s["mem_per_cpu"]):
        problems.append(f"slurm.mem_per_cpu: '{s['mem_per_cpu']}' is not a SLURM memory size "
                        "(e.g. 2000, 500M, 2G)")
    for i, line in enumerate(s["extra"]):
        if not isinstance(line, str) or not line.startswith("--") or "\n" in line:
            problems.append(f"slurm.extra[{i}]: expected an #SBATCH option string like "
                            f"'--qos=short' (got {line!r})")
    for key in ("partition", "account", "environment"):
        if s[key] is not None and ("\n" in s[key] or not s[key].strip()):
            problems.append(f"slurm.{key}: must be one non-empty line (got {s[key]!r})")


def _warnings(v: dict[str, dict[str, Any]]) -> list[str]:
    out = []
    cell = cell_size(v["mesh"]["cell_size"], v["particles"]["d_p"])
    if cell < 10 * v["particles"]["d_p"]:
        out.append(f"mesh.cell_size: {cell / v['particles']['d_p']:.1f} d_p is below the "
                   "~10 d_p where a two-fluid model is usually trusted")
    if v["run"]["application"] == "twoPhaseEulerFoam" and v["vibration"]["amplitude"] > 0:
        out.append("run.application: the stock twoPhaseEulerFoam ignores "
                   "frameMotionProperties; the bed will NOT be vibrated")
    if (v["run"]["application"] == "twoPhaseEulerFoam"
            and v["friction"].get("pressure_gradient", "implicit") != "implicit"):
        out.append("friction.pressure_gradient: only vibratedTwoPhaseEulerFoam applies the "
                   "explicit frictional-pressure gradient; the stock solver ignores it")
    if theory.vibration_strength(v["vibration"]["amplitude"], v["vibration"]["frequency"]) > 1:
        out.append("vibration: Gamma > 1, the bed lifts off the distributor every cycle")
    return out


def _filled_rows(h0: float, height: float, ny: int) -> int:
    """Cell rows of a uniform mesh whose centres lie below h0 (what boxToCell selects)."""
    dy = height / ny
    return sum(1 for k in range(ny) if (k + 0.5) * dy < h0)


_CELL_RE = re.compile(r"^\s*([0-9.eE+-]+)\s*(mm|m|d_p|dp)\s*$")


def cell_size(spec: str | float, d_p: float) -> float:
    """Cell size in m from a number (m) or '<x> mm' / '<x> m' / '<x> d_p'."""
    if isinstance(spec, (int, float)) and not isinstance(spec, bool):
        value = float(spec)
    else:
        m = _CELL_RE.match(str(spec))
        if not m:
            raise ValueError(f"'{spec}' is neither a length in m nor '<x> mm' or '<x> d_p'")
        try:
            x = float(m.group(1))
        except ValueError:
            raise ValueError(f"'{spec}': '{m.group(1)}' is not a number") from None
        value = x * {"mm": 1e-3, "m": 1.0, "d_p": d_p, "dp": d_p}[m.group(2)]
    if not value > 0 or not math.isfinite(value):
        raise ValueError(f"must be > 0 (got {spec!r})")
    return value


# ---------------------------------------------------------------------------
# resolution
# ---------------------------------------------------------------------------
def resolve(v: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """Derived quantities the case needs (and records)."""
    p, gas, bed, flow, vib = v["particles"], v["gas"], v["bed"], v["flow"], v["vibration"]
    tm = v["time"]
    if flow["Umf"] == "wen-yu":
        umf = theory.wen_yu_umf(p["d_p"], p["rho_p"], gas["rho_g"], gas["mu_g"])
        umf_source = "Wen-Yu correlation"
    elif flow["Umf"] == "ergun":
        eps = voidage_mf(v)
        umf = theory.ergun_umf(p["d_p"], p["rho_p"], gas["rho_g"], gas["mu_g"],
                                eps, flow["sphericity"])
        at = " = 1 - particles.alpha_init" if flow["voidage_mf"] == "bed" else ""
        umf_source = f"Ergun equation (voidage {eps:g}{at}, sphericity " \
                     f"{flow['sphericity']:g})"
    else:
        umf = float(flow["Umf"])
        umf_source = "measured value"
    period = 1.0 / vib["frequency"]
    cell = cell_size(v["mesh"]["cell_size"], p["d_p"])
    nx = max(1, round(bed["width"] / cell))
    ny = max(1, round(bed["height"] / cell))
    nz = 1 if bed["geometry"] == "2D" else max(1, round(bed["thickness"] / cell))
    n = [nx, ny, nz]
    osc = v.get("inlet_oscillation")
    u_mean_ratio = flow["U_Umf"] if osc is None or osc["mean"] is None else osc["mean"]
    direction = vib["direction"]
    norm = math.sqrt(sum(x * x for x in direction))
    res: dict[str, Any] = {
        "Umf": umf,
        "Umf_source": umf_source,
        "Archimedes": theory.archimedes_number(p["d_p"], p["rho_p"], gas["rho_g"], gas["mu_g"]),
        "U_Umf": u_mean_ratio,
        "U": u_mean_ratio * umf,
        "period": period,
        "omega": 2.0 * math.pi * vib["frequency"],
        "Gamma": theory.vibration_strength(vib["amplitude"], vib["frequency"]),
        "frameMotion": "sinusoidal" if vib["amplitude"] > 0 else "none",
        "direction": [x / norm for x in direction],
        "f_r_star": theory.resonant_frequency(bed["h0"], p["epsilon_s"]),
        "end_time": tm["end_periods"] * period,
        "frame_interval": period / tm["frames_per_period"],
        "write_interval": tm["write_periods"] * period,
        "max_deltaT": period / tm["min_steps_per_period"],
        "cell_size": cell,
        "cell_size_d_p": cell / p["d_p"],
        "cells": n,
        "n_cells": nx * ny * nz,
        "cells_in_h0": bed["h0"] / (bed["height"] / ny),
        "gas_temperature": theory.perfect_gas_temperature(gas["p_ref"], gas["rho_g"], gas["molar_mass"]),
        # setFields fills the cells whose centres lie below h0: the initial bed is whole rows
        "bed_height_mesh": _filled_rows(bed["h0"], bed["height"], ny) * bed["height"] / ny,
        "solids_mass": (p["rho_p"] * p["alpha_init"] * bed["width"] * bed["thickness"]
                        * _filled_rows(bed["h0"], bed["height"], ny) * bed["height"] / ny),
        "inlet_oscillation": None,
        "variant": _variant(vib["amplitude"] > 0, osc is not None and osc["amplitude"] > 0),
    }
    seeded = v.get("perturbation")
    if seeded is not None and (seeded["alpha_amplitude"] or 0) > 0:
        # the seeded bed holds what its cells hold (the noise's mean is not exactly zero)
        cell_volume = bed["width"] / nx * bed["height"] / ny * bed["thickness"] / nz
        res["solids_mass"] = float(p["rho_p"] * cell_volume
                                   * perturbation.initial_alpha(v, res).sum())
    # an oscillation of zero amplitude is a steady inlet at the mean (no sine entries)
    if osc is not None and osc["amplitude"] > 0:
        freq = osc["frequency"] if osc["frequency"] is not None else vib["frequency"]
        res["inlet_oscillation"] = {
            "mean_U_Umf": u_mean_ratio, "amplitude_U_Umf": osc["amplitude"],
            "U_mean": u_mean_ratio * umf, "U_amplitude": osc["amplitude"] * umf,
            "frequency": freq, "phase": osc["phase"],
            # Function1 sine has no phase: a sin(2 pi f (t - t0)) = a sin(2 pi f t + phase)
            "t0": -osc["phase"] / (2.0 * math.pi * freq),
        }
    return res


def voidage_mf(v: dict[str, dict[str, Any]]) -> float:
    """flow.voidage_mf as a number: "bed" is the initial packing's voidage 1 - alpha_init.

    With the Gidaspow drag (Ergun branch in the dense bed) the Ergun Umf at this
    voidage is the solver's own Umf for a bed that keeps its initial packing; a bed
    that compacts under its weight has a lower one (measure it: vibrobed-case umf).
    """
    eps = v["flow"]["voidage_mf"]
    return 1.0 - v["particles"]["alpha_init"] if eps == "bed" else float(eps)


def _variant(vibrated: bool, oscillated: bool) -> str:
    return {(False, False): "free bubbling", (True, False): "vibration",
            (False, True): "gas oscillation", (True, True): "vibration + gas oscillation"}[
        (vibrated, oscillated)]


def from_raw(raw: dict[str, Any], overrides: list[str] | None = None, source: str = "",
             base_dir: str | Path | None = None) -> Params:
    """Validate and resolve; ``base_dir`` is where relative file names (vibration.table) start."""
    raw = copy.deepcopy(raw)
    changed: list[str] = []
    for item in overrides or []:
        key, value = parse_override(item)
        set_dotted(raw, key, value)
        if not key.startswith("slurm."):      # batch-job settings do not change the case
            changed.append(key)
    values, warnings = validate(raw, source)
    if changed and "case.title" not in changed:
        # the file's title may name a value an override replaced ("5 Hz" run at 5.5 Hz): say so
        settings = ", ".join(f"{k}={get_dotted(values, k)!r}" for k in dict.fromkeys(changed))
        values["case"]["title"] = f"{values['case']['title']} [set: {settings}]"
    dem.finish(values, warnings, frozenset(raw))
    problems: list[str] = []
    end_time = values["time"]["end_periods"] / values["vibration"]["frequency"]
    files, table = shaker.load(values, Path(base_dir) if base_dir is not None else None,
                               end_time, problems, warnings)
    if problems:
        raise ParamError(problems, source)
    resolved = resolve(values)
    if table is not None:
        resolved.update({"frameMotion": "table", "table": table, "Gamma": table["Gamma"]})
        resolved["variant"] = _variant(True, resolved["inlet_oscillation"] is not None)
    if dem.is_dem(values):
        dem.resolve(values, resolved, warnings)
    return Params(values=values, resolved=resolved, warnings=warnings, source=source,
                  files=files)


def load(path: str | Path, overrides: list[str] | None = None) -> Params:
    return from_raw(read_toml(path), overrides, str(path), Path(path).resolve().parent)
