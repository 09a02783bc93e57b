"""vibroBed tests: small two-fluid cases for vibratedTwoPhaseEulerFoam, built
from the stock fluidisedBed tutorial (copied at test time, then re-meshed and
re-configured), and readers for the solver's and bedMonitor's outputs.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vibrobed.readers import frame_motion_vectors, read_bed_monitor, read_frame_motion

TUTORIAL = "multiphase/twoPhaseEulerFoam/laminar/fluidisedBed"

HEADER = (
    "FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"
)


def tutorial_dir(env: dict[str, str]) -> Path:
    return Path(env["FOAM_TUTORIALS"]) / TUTORIAL


@dataclass
class BedCase:
    """Parameters of a rectangular 2-D (one cell deep) bed."""

    width: float = 0.15
    height: float = 1.0
    nx: int = 30
    ny: int = 200
    bed_height: float | None = 0.5       # None: no particles at all
    alpha_bed: float = 0.55
    inlet_velocity: float = 0.25         # superficial air velocity [m/s]
    d_p: float | None = None             # particle diameter [m]
    rho_p: float | None = None           # particle density [kg/m^3]
    end_time: float = 0.004
    delta_t: float = 2e-4
    adjust_time_step: bool = False
    max_co: float = 0.5
    write_interval: float | None = None  # default: end_time
    write_format: str = "ascii"
    min_steps_per_period: int | None = None
    frame: str | None = None             # frameMotionProperties body
    solve_energy: bool | None = None
    bed_monitor: bool = False
    kinetic_theory: str | None = None    # frictionalStressModel name
    alpha_max: float = 0.62
    extra_libs: list[str] = field(default_factory=list)


def _sub(path: Path, pattern: str, repl: str, count: int = 1) -> None:
    text = path.read_text()
    new, n = re.subn(pattern, repl, text, count=count, flags=re.M | re.S)
    if n == 0:
        raise ValueError(f"pattern {pattern!r} not found in {path}")
    path.write_text(new)


def write_case(dst: Path, env: dict[str, str], c: BedCase) -> Path:
    """Copy the tutorial to dst and configure it as described by c."""
    shutil.copytree(tutorial_dir(env), dst)
    sysd, const, zero = dst / "system", dst / "constant", dst / "0"

    # mesh
    w, h = c.width, c.height
    _sub(sysd / "blockMeshDict", r"vertices\s*\(.*?\);\s*blocks\s*\(.*?\);",
         "vertices\n(\n"
         f"    (0 0 -0.01) ({w} 0 -0.01) ({w} {h} -0.01) (0 {h} -0.01)\n"
         f"    (0 0 0.01) ({w} 0 0.01) ({w} {h} 0.01) (0 {h} 0.01)\n);\n"
         f"blocks\n(\n    hex (0 1 2 3 4 5 6 7) ({c.nx} {c.ny} 1) "
         "simpleGrading (1 1 1)\n);")

    # initial bed
    if c.bed_height is not None:
        a = c.alpha_bed
        _sub(sysd / "setFieldsDict", r"box \(.*?\) \(.*?\);",
             f"box (-1 -1 -1) (10 {c.bed_height} 1);")
        _sub(sysd / "setFieldsDict", r"alpha\.air 0\.45", f"alpha.air {1 - a}")
        _sub(sysd / "setFieldsDict", r"alpha\.particles 0\.55",
             f"alpha.particles {a}")
    # a uniform starting field (setFields overwrites it when there is a bed)
    shutil.copy(zero / "alpha.particles.orig", zero / "alpha.particles")

    # inlet gas
    _sub(zero / "U.air", r"inletVelocity\s+uniform \(0 [^ ]+ 0\);",
         f"inletVelocity      uniform (0 {c.inlet_velocity} 0);")

    if c.d_p is not None:
        _sub(const / "phaseProperties", r"(particles\s*\{\s*diameterModel constant;"
             r"\s*constantCoeffs\s*\{\s*d\s+)[^;]+;", rf"\g<1>{c.d_p};")
    if c.rho_p is not None:
        _sub(const / "thermophysicalProperties.particles",
             r"rho\s+2500;", f"rho         {c.rho_p};")
    _sub(const / "phaseProperties", r"alphaMax\s+0\.62;",
         f"alphaMax        {c.alpha_max};")

    if c.kinetic_theory is not None:
        write_kinetic_theory(const, c)
        _sub(sysd / "fvSchemes", r"(divSchemes\s*\{)",
             r"\g<1>\n    div((((thermo:rho.particles*nut.particles)*dev2(T(grad("
             r"U.particles))))+(((thermo:rho.particles*lambda.particles)*"
             r"div(phi.particles))*I))) Gauss linear;")

    # controlDict
    write_interval = c.write_interval or c.end_time
    libs = ['"libvibroBedFunctionObjects.so"'] if c.bed_monitor else []
    libs += [f'"{lib}"' for lib in c.extra_libs]
    lines = [
        HEADER.format(cls="dictionary", obj="controlDict"),
        "application vibratedTwoPhaseEulerFoam;",
        "startFrom startTime;", "startTime 0;", "stopAt endTime;",
        f"endTime {c.end_time};", f"deltaT {c.delta_t};",
        "writeControl adjustableRunTime;" if c.adjust_time_step
        else "writeControl runTime;",
        f"writeInterval {write_interval};", "purgeWrite 0;",
        f"writeFormat {c.write_format};", "writePrecision 12;",
        "writeCompression off;", "timeFormat general;", "timePrecision 8;",
        "runTimeModifiable off;",
        f"adjustTimeStep {'yes' if c.adjust_time_step else 'no'};",
        f"maxCo {c.max_co};", f"maxDeltaT {c.delta_t};",
    ]
    if libs:
        lines.append(f"libs ({' '.join(libs)});")
    if c.min_steps_per_period is not None:
        lines.append(f"minStepsPerPeriod {c.min_steps_per_period};")
    lines.append("functions\n{")
    if c.bed_monitor:
        lines.append(
            "    bed\n    {\n        type bedMonitor;\n"
            "        bottomPatch inlet;\n        topPatch outlet;\n"
            "        alpha alpha.particles;\n"
            f"        alphaBed {c.alpha_bed};\n"
            "        writeControl timeStep;\n        writeInterval 1;\n    }")
    lines.append("}")
    (sysd / "controlDict").write_text("\n".join(lines) + "\n")

    # PIMPLE options
    opts = ""
    if c.solve_energy is not None:
        opts += f"    solveEnergy {'yes' if c.solve_energy else 'no'};\n"
    if opts:
        _sub(sysd / "fvSolution", r"(PIMPLE\s*\{)", rf"\g<1>\n{opts}")

    if c.frame is not None:
        (const / "frameMotionProperties").write_text(
            HEADER.format(cls="dictionary", obj="frameMotionProperties")
            + c.frame + "\n")
    return dst


def write_kinetic_theory(const: Path, c: BedCase) -> None:
    """Kinetic-theory particle stresses with the given frictional model."""
    model = c.kinetic_theory
    coeffs = {
        "JohnsonJackson": "JohnsonJacksonCoeffs { Fr 0.05; eta 2; p 5; "
                          "phi 28.5; alphaDeltaMin 0.05; }",
        "GuoBoyce": "GuoBoyceCoeffs { phi 28.5; }",
    }[model]
    (const / "turbulenceProperties.particles").write_text(
        HEADER.format(cls="dictionary", obj="turbulenceProperties.particles")
        + "simulationType RAS;\nRAS\n{\n    RASModel kineticTheory;\n"
        "    turbulence on;\n    printCoeffs on;\n"
        "    kineticTheoryCoeffs\n    {\n        equilibrium on;\n"
        f"        e 0.9;\n        alphaMax {c.alpha_max};\n"
        "        alphaMinFriction 0.5;\n        residualAlpha 1e-6;\n"
        "        viscosityModel Gidaspow;\n        conductivityModel Gidaspow;\n"
        "        granularPressureModel Lun;\n"
        f"        frictionalStressModel {model};\n"
        "        radialModel SinclairJackson;\n"
        f"        {coeffs}\n    }}\n}}\n")


def sinusoidal(amplitude: float, frequency: float, phase: float = 0.0) -> str:
    return ("frameMotion sinusoidal;\nsinusoidalCoeffs\n{\n"
            f"    amplitude {amplitude};\n    frequency {frequency};\n"
            f"    phase {phase};\n    direction (0 1 0);\n}}")


def prepare(case: Path, run_foam, bed: bool = True, np_ranks: int = 1) -> None:
    run_foam(["blockMesh"], cwd=case, log="log.blockMesh")
    if bed:
        run_foam(["setFields"], cwd=case, log="log.setFields")
    if np_ranks > 1:
        (case / "system" / "decomposeParDict").write_text(
            HEADER.format(cls="dictionary", obj="decomposeParDict")
            + f"numberOfSubdomains {np_ranks};\nmethod simple;\n"
            f"simpleCoeffs {{ n (1 {np_ranks} 1); delta 0.001; }}\n")
        run_foam(["decomposePar", "-force"], cwd=case, log="log.decomposePar")


def run_solver(case: Path, run_foam, np_ranks: int = 1,
               app: str = "vibratedTwoPhaseEulerFoam", timeout: float = 900):
    if np_ranks > 1:
        return run_foam(f"nice -n 10 vibrobed-mpirun -np {np_ranks} {app} -parallel",
                        cwd=case, log=f"log.{app}", timeout=timeout)
    return run_foam(f"nice -n 10 {app}", cwd=case, log=f"log.{app}",
                    timeout=timeout)


def bed_monitor(case: Path) -> dict[str, np.ndarray]:
    """The bedMonitor columns by name (vibrobed.readers), the time also as ``t``."""
    d = read_bed_monitor(case, "bed")
    return dict(d, t=d["Time"])


def frame_motion(case: Path) -> dict[str, np.ndarray]:
    """The frame-motion log as t and (n, 3) arrays x, v, a, gEff (vibrobed.readers)."""
    d = read_frame_motion(case)
    return {"t": d["t"], **{q: frame_motion_vectors(d, q) for q in ("x", "v", "a", "gEff")}}


def latest_time(case: Path) -> str:
    times = [p.name for p in case.iterdir()
             if p.is_dir() and re.fullmatch(r"[0-9.eE+-]+", p.name)
             and p.name != "0"]
    return max(times, key=float)


def gas_density(env: dict[str, str], p: float = 1e5, T: float = 600.0,
                molweight: float = 28.9) -> float:
    """Perfect-gas density of the tutorial's air (600 K)."""
    return p * molweight / (8314.46 * T)


__all__ = [n for n in dir() if not n.startswith("_")]
