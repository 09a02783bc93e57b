"""The stock RAS/fluidisedBed tutorial of twoPhaseEulerFoam (kineticTheory),
copied to a temporary folder and switched to a chosen frictional model that the
packaged solver loads through ``libs``."""
from __future__ import annotations

import os
import re
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vibrobed.readers import read_internal_field

from foam_apps import foam

PACKAGED_SOLVER = "/usr/bin/twoPhaseEulerFoam"
DELTA_T = 2e-4  # the tutorial's fixed time step

COEFFS = {
    "GuoBoyce": "GuoBoyceCoeffs { phi 28.5; }",
    "SrivastavaSundaresan": "SrivastavaSundaresanCoeffs { Fr 0.05; r 2; s 5; phi 28.5; }",
    "SchaefferAlphaMax": "SchaefferAlphaMaxCoeffs { phi 28.5; }",
    "JohnsonJackson": "",  # the tutorial's own JohnsonJacksonCoeffs stay
}


@dataclass
class BedRun:
    case: Path
    log: str
    returncode: int
    wall_time: float
    steps: int
    alpha_min: float
    alpha_max: float

    @property
    def cpu_time(self) -> float:
        """The solver's own last ExecutionTime (CPU seconds), nan if absent."""
        found = re.findall(r"ExecutionTime = ([0-9.eE+-]+) s", self.log)
        return float(found[-1]) if found else float("nan")

    @property
    def has_nan(self) -> bool:
        return re.search(r"\bnan\b", self.log, re.IGNORECASE) is not None


def prepare(tmp: Path, model: str, end_time: float, foam_env: dict[str, str],
            alpha_min_friction: float | None = None) -> Path:
    tutorial = Path(foam_env["FOAM_TUTORIALS"]) / "multiphase/twoPhaseEulerFoam/RAS/fluidisedBed"
    case = tmp / f"fluidisedBed-{model}"
    shutil.copytree(tutorial, case)
    control = case / "system/controlDict"
    text = control.read_text()
    text = re.sub(r"^endTime\s+[^;]+;", f"endTime {end_time:g};", text, flags=re.M)
    text = re.sub(r"^writeInterval\s+[^;]+;", f"writeInterval {end_time:g};", text, flags=re.M)
    if model != "JohnsonJackson":
        text = re.sub(r"^(application\s+[^;]+;)",
                      r'\1\nlibs ("libvibroBedFrictionalStressModels.so");', text, flags=re.M)
    control.write_text(text)
    turb = case / "constant/turbulenceProperties.particles"
    text = turb.read_text()
    text, n = re.subn(r"frictionalStressModel\s+JohnsonJackson;",
                      f"frictionalStressModel   {model};\n        {COEFFS[model]}", text)
    assert n == 1, "tutorial layout changed: frictionalStressModel entry not found"
    if alpha_min_friction is not None:
        text = re.sub(r"alphaMinFriction\s+[^;]+;", f"alphaMinFriction {alpha_min_friction};", text)
    turb.write_text(text)
    for tool in ("blockMesh", "setFields"):
        proc = foam([tool], case, foam_env)
        assert proc.returncode == 0, proc.stdout[-2000:]
    return case


def run(case: Path, foam_env: dict[str, str], timeout: float = 3600) -> BedRun:
    start = time.perf_counter()
    proc = foam(["nice", "-n", "10", PACKAGED_SOLVER], case, foam_env, timeout=timeout)
    wall = time.perf_counter() - start
    (case / "log.twoPhaseEulerFoam").write_text(proc.stdout)
    steps = len(re.findall(r"^Time = ", proc.stdout, re.M))
    times = [d for d in case.iterdir() if d.is_dir() and re.fullmatch(r"[0-9.eE+-]+", d.name)
             and float(d.name) > 0]
    a_min = a_max = float("nan")
    if times:
        last = max(times, key=lambda d: float(d.name))
        alpha = read_internal_field(last / "alpha.particles")
        a_min, a_max = float(alpha.min()), float(alpha.max())
    return BedRun(case, proc.stdout, proc.returncode, wall, steps, a_min, a_max)


def nice_available() -> bool:
    return shutil.which("nice") is not None or os.path.exists("/usr/bin/nice")
