"""vibroBed: libvibroBedCfdDemCoupling's run-time-selectable families live in namespace
Foam::cfdDem, so the library loads into one process with twoPhaseEulerFoam's interfacial
models (Foam::dragModel, Foam::dragModels::GidaspowErgunWenYu, ...) without a clash.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "solvers"))
from tfm_cases import BedCase, prepare, run_solver, write_case  # noqa: E402

pytestmark = pytest.mark.foam


def test_unit_app_selects_models_of_both_families(run_foam, tmp_path):
    """testCfdDemModels links both libraries: two drag tables, formulas to 1e-12."""
    proc = run_foam(["testCfdDemModels"], cwd=tmp_path, log="log.test", check=False)
    assert proc.returncode == 0, proc.stdout[-3000:]
    m = re.search(r"testCfdDemModels: (\d+) passed, (\d+) failed", proc.stdout)
    assert m and int(m.group(1)) >= 150 and int(m.group(2)) == 0


def test_stock_two_fluid_case_runs_with_the_coupling_loaded(run_foam, foam_env, tmp_path):
    """The stock fluidisedBed (its interfacial drag is GidaspowErgunWenYu, the name of one
    of ours) with libs ("libvibroBedCfdDemCoupling.so") runs under twoPhaseEulerFoam."""
    case = write_case(tmp_path / "bed", foam_env, BedCase(
        width=0.06, height=0.2, nx=6, ny=20, bed_height=0.1, end_time=0.002,
        delta_t=2e-4, extra_libs=["libvibroBedCfdDemCoupling.so"]))
    # dlLibraryTable reports, at the end, each library the controlDict had loaded
    ctrl = case / "system" / "controlDict"
    ctrl.write_text(ctrl.read_text() + "DebugSwitches { dlLibraryTable 1; }\n")
    prepare(case, run_foam)
    run_solver(case, run_foam, app="twoPhaseEulerFoam")
    log = (case / "log.twoPhaseEulerFoam").read_text()
    assert re.search(r'Closed \[\d+\] "libvibroBedCfdDemCoupling\.so" with handle', log)
    assert "could not load" not in log and "Duplicate entry" not in log
    # the upstream model was selected from the upstream table and the run went on
    assert re.search(r"Selecting dragModel for \(particles in air\): GidaspowErgunWenYu", log)
    assert len(re.findall(r"^Time = ", log, re.M)) == 10
    assert re.search(r"^End\s*$", log, re.M)
