"""Bad input to vibratedTwoPhaseEulerFoam stops with a message naming the entry.

Not repeated here (already in tests/frictionalStressModels/test_bad_dictionaries.py): frictional
coefficients missing or out of range.  Added: unknown model names (frictional, frame motion, drag),
vibration with f <= 0, negative amplitude, missing frame-motion entries, a bad direction and
minStepsPerPeriod < 0, all read by the solver from a generated case.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from vibrobed.stability.scenes import REDUCED_BASE

pytestmark = pytest.mark.foam

BASE = REDUCED_BASE                  # the stability suite's reduced bed (package data)


@pytest.fixture(scope="module")
def meshed_case(tmp_path_factory, foam_env):
    """One generated, meshed and initialised reduced case, copied per test."""
    import subprocess

    root = tmp_path_factory.mktemp("badinput")
    case = root / "case"
    for cmd in (["vibrobed-case", "new", str(BASE), "-o", str(case), "--set", "run.ranks=1"],
                ["bash", "-c", "cp -r 0.orig 0 && blockMesh && setFields"]):
        proc = subprocess.run(cmd, cwd=root if cmd[0] == "vibrobed-case" else case, env=foam_env,
                              capture_output=True, text=True)
        assert proc.returncode == 0, proc.stdout + proc.stderr
    return case


def _sub(path: Path, pattern: str, repl: str) -> None:
    text, n = re.subn(pattern, repl, path.read_text(), count=1, flags=re.S | re.M)
    assert n == 1, f"{pattern!r} not in {path}"
    path.write_text(text)


FRAME = "constant/frameMotionProperties"
TURB = "constant/turbulenceProperties.particles"

# name: (file, pattern, replacement, words the message must hold)
BAD = {
    "frequency_zero": (FRAME, r"frequency\s+[^;]+;", "frequency 0;",
                       ["Entry 'frequency' = 0", "0 < frequency", "frameMotionProperties"]),
    "frequency_negative": (FRAME, r"frequency\s+[^;]+;", "frequency -5;",
                           ["Entry 'frequency' = -5", "out of range"]),
    "amplitude_negative": (FRAME, r"amplitude\s+[^;]+;", "amplitude -0.0045;",
                           ["Entry 'amplitude' = -0.0045", "0 <= amplitude"]),
    "frequency_missing": (FRAME, r"frequency\s+[^;]+;", "",
                          ["frequency", "not found", "sinusoidalCoeffs"]),
    "frequency_not_a_number": (FRAME, r"frequency\s+[^;]+;", "frequency fast;",
                               ["frequency"]),
    "frame_model_unknown": (FRAME, r"^frameMotion\s+\w+;", "frameMotion wobble;",
                            ["Unknown frameMotion wobble", "sinusoidal"]),
    "frictional_model_unknown": (TURB, r"frictionalStressModel\s+\w+;",
                                 "frictionalStressModel Gidaspow;",
                                 ["Unknown frictionalStressModel type Gidaspow", "GuoBoyce"]),
    "drag_model_unknown": ("constant/phaseProperties", r"type\s+GidaspowErgunWenYu;",
                           "type WenYuErgun;", ["Unknown dragModel type WenYuErgun", "SchillerNaumann"]),
    "alphaMaxExcess_negative": ("system/fvSolution", r"^(PIMPLE\s*\{)", "PIMPLE\n{\n    alphaMaxExcess -0.1;",
                                ["Entry alphaMaxExcess = -0.1", "must be positive"]),
    "frictionalPressureGradient_unknown": ("system/fvSolution", r"^(PIMPLE\s*\{)",
                                           "PIMPLE\n{\n    frictionalPressureGradient sometimes;",
                                           ["frictionalPressureGradient must be implicit or explicit",
                                            "sometimes"]),
    "minStepsPerPeriod_negative": ("system/controlDict", r"^minStepsPerPeriod\s+[^;]+;",
                                   "minStepsPerPeriod -10;",
                                   ["minStepsPerPeriod must be >= 0, got -10"]),
    # the generated controlDict carries the entry (numerics.ur_courant_min_alpha, default 0.01)
    "UrCourantMinAlpha_too_large": ("system/controlDict", r"^UrCourantMinAlpha\s+[^;]+;",
                                    "UrCourantMinAlpha 0.7;",
                                    ["Entry UrCourantMinAlpha = 0.7", "must lie in [0, 0.5)"]),
}


@pytest.mark.parametrize("name", list(BAD))
def test_bad_solver_input_stops_naming_the_entry(meshed_case, tmp_path, run_foam, name):
    file, pattern, repl, words = BAD[name]
    case = tmp_path / "case"
    shutil.copytree(meshed_case, case)
    _sub(case / file, pattern, repl)
    proc = run_foam(["vibratedTwoPhaseEulerFoam"], cwd=case, log="log.solver", check=False,
                    timeout=120)
    assert proc.returncode != 0
    assert "FOAM FATAL" in proc.stdout and "Starting time loop" not in proc.stdout
    for w in words:
        assert w in proc.stdout, f"{name}: {w!r} missing from\n{proc.stdout[-1500:]}"


def test_unchanged_case_runs(meshed_case, tmp_path, run_foam):
    """The control: the same case without the edit starts its time loop."""
    case = tmp_path / "case"
    shutil.copytree(meshed_case, case)
    _sub(case / "system/controlDict", r"^endTime\s+[^;]+;", "endTime 0.002;")
    proc = run_foam(["vibratedTwoPhaseEulerFoam"], cwd=case, log="log.solver", timeout=120)
    assert "Starting time loop" in proc.stdout and "\nEnd" in proc.stdout
