"""vibroBed: write a runnable OpenFOAM case from a validated parameter set.

The Jinja2 templates under ``templates/vibratedBed`` (two-fluid model) or
``templates/vibratedBedCfdDem`` (CFD-DEM, ``case.solver = "cfd-dem"``; it
shares frameMotionProperties, g and the macros of the first) are rendered with
``p`` (the parameter values), ``r`` (the resolved quantities) and a few
switches; the generator decides which files the scene needs (no
decomposeParDict for a serial run).  The case also receives
``params.toml`` (every parameter, defaults filled in, so regenerating from it
gives the same case) and ``vibrobed-case.json`` (parameters + resolved values).

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Any

import jinja2

from . import perturbation, shaker
from .params import Params
from .schema import FRICTION_MODELS, SCHEMA, VIBROBED_FRICTION_MODELS

TEMPLATE_DIR = Path(__file__).parent / "templates" / "vibratedBed"
DEM_TEMPLATE_DIR = Path(__file__).parent / "templates" / "vibratedBedCfdDem"
#: files of the two-fluid template a CFD-DEM case writes as they are
DEM_SHARED = ("constant/frameMotionProperties", "constant/g")
EXECUTABLES = ("Allrun", "Allclean")
GENERATOR_VERSION = 1


def _num(value: float, digits: int = 10) -> str:
    """A number as OpenFOAM reads it: short, exact enough, no trailing noise (words pass)."""
    if isinstance(value, str):
        return value
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value)
    text = f"{float(value):.{digits}g}"
    return "0" if text == "-0" else text


def _environment(template_dir: Path = TEMPLATE_DIR) -> jinja2.Environment:
    loader = jinja2.ChoiceLoader([jinja2.FileSystemLoader(str(template_dir)),
                                  jinja2.FileSystemLoader(str(TEMPLATE_DIR))])
    env = jinja2.Environment(loader=loader,
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                             trim_blocks=True, lstrip_blocks=True, autoescape=False)
    env.filters["n"] = _num
    return env


def case_files(params: Params) -> dict[str, str]:
    """Relative path -> text of every file of the case."""
    v, r = params.values, params.resolved
    libs = []
    if v["friction"]["model"] in VIBROBED_FRICTION_MODELS:
        libs.append("libvibroBedFrictionalStressModels.so")
    coeffs = dict(FRICTION_MODELS[v["friction"]["model"]])
    coeffs.update(v["friction"]["coefficients"])
    context = {"p": v, "r": r, "two_d": v["bed"]["geometry"] == "2D", "libs": libs,
               "friction_coeffs": coeffs, **perturbation.context(v, r)}
    template_dir = DEM_TEMPLATE_DIR if v["case"]["solver"] == "cfd-dem" else TEMPLATE_DIR
    env = _environment(template_dir)
    names = [p.relative_to(template_dir).as_posix() for p in sorted(template_dir.rglob("*"))
             if p.is_file() and not p.name.startswith("_")]
    if template_dir == DEM_TEMPLATE_DIR:
        names = sorted({*names, *DEM_SHARED})
    out: dict[str, str] = {}
    for rel in names:
        if rel == "system/decomposeParDict" and v["run"]["ranks"] == 1:
            continue
        out[rel] = env.get_template(rel).render(context)
    out.update(params.files)
    # the case's own params.toml names the copied table, so it regenerates the case
    recorded = {s: dict(vals) for s, vals in v.items()}
    if v["vibration"].get("table") is not None:
        recorded["vibration"]["table"] = shaker.CASE_FILE
    out["params.toml"] = dump_toml(recorded)
    for sname in ("vibration", "dem"):
        if sname in recorded:
            recorded[sname] = {k: x for k, x in recorded[sname].items() if x is not None}
    files = sorted([*out, "vibrobed-case.json"])
    out["vibrobed-case.json"] = json.dumps(
        {"generator": "vibrobed-case", "version": GENERATOR_VERSION,
         "parameters": recorded, "resolved": r, "warnings": params.warnings, "files": files},
        indent=2, sort_keys=False) + "\n"
    return out


def write_case(params: Params, outdir: str | Path, force: bool = False) -> list[Path]:
    """Write the case to ``outdir``; refuse to overwrite a different case unless ``force``."""
    outdir = Path(outdir)
    files = case_files(params)
    if outdir.exists() and any(outdir.iterdir()) and not force:
        if not (outdir / "vibrobed-case.json").exists():
            raise FileExistsError(f"{outdir} exists and is not a vibrobed-case case "
                                  "(use --force to write into it)")
    # files an earlier generation wrote that this scene does not need
    old = outdir / "vibrobed-case.json"
    if old.exists():
        try:
            stale = set(json.loads(old.read_text()).get("files", [])) - set(files)
        except (ValueError, AttributeError):
            stale = set()
        for rel in stale:
            (outdir / rel).unlink(missing_ok=True)
    written = []
    for rel, text in files.items():
        target = outdir / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        if not target.exists() or target.read_text() != text:
            target.write_text(text)
        if rel in EXECUTABLES:
            mode = target.stat().st_mode
            target.chmod(mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
        written.append(target)
    return written


def dump_toml(values: dict[str, dict[str, Any]]) -> str:
    """Every parameter as TOML, one commented line per key (units and meaning)."""
    lines = ["# vibroBed vibrated-bed parameters (vibrobed-case). Every key, defaults filled in;",
             "# edit and regenerate:  vibrobed-case new params.toml -o <caseDir>",
             "# Reference: docs/cases/parameters.md.  License: GPL-3.0-or-later", ""]
    for sname, sec in SCHEMA.items():
        if sname not in values:
            continue
        lines.append(f"[{sname}]")
        items = [(k, key, _toml(values[sname][k])) for k, key in sec.keys.items()
                 if values[sname].get(k) is not None]
        width = max(len(k) for k, _, _ in items)
        vwidth = min(24, max(len(t) for _, _, t in items))
        for k, key, text in items:
            unit = f" [{key.unit}]" if key.unit and key.unit != "-" else ""
            lines.append(f"{k:<{width}} = {text:<{vwidth}}  # {key.doc}{unit}")
        lines.append("")
    return "\n".join(lines)


def _toml(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        text = repr(v)
        return text if any(c in text for c in ".enai") else text + ".0"
    if isinstance(v, list):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {v!r} as TOML")


def is_executable(path: Path) -> bool:
    return os.access(path, os.X_OK)
