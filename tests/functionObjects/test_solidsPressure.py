"""vibroBed tests: the solidsPressure function object (kinetic-theory, frictional and total
particle pressure of a two-fluid run) against the closures written independently in Python.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv
from foamlib import FoamFieldFile

from vibrobed.closures import frictional_values, kinetic_pressure, shear_gradient, strain_state
from vibrobed_cases import load
from vibrobed_cases.generator import write_case

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "cases" / "examples" / "vibratedBed.toml"
# a 50 x 100 mm bed of 5 mm cells (10 x 20), bed 40 mm high
SMALL = ["output.solids_pressure=true", "bed.width=0.05", "bed.height=0.1", "bed.h0=0.04",
         "mesh.cell_size='5 mm'", "run.ranks=1", "run.analyse=false"]
FIELDS = ("pKin.particles", "pFric.particles", "ps.particles")

pytestmark = pytest.mark.foam


def _generated(case: Path, *overrides: str):
    params = load(EXAMPLE, [*SMALL, *overrides])
    write_case(params, case)
    return params.values


def _kinetic(alpha: np.ndarray, theta: np.ndarray, v: dict) -> np.ndarray:
    return np.array([kinetic_pressure(max(float(a), 0.0), float(t), v["particles"]["rho_p"],
                                      v["particles"]["restitution"], v["particles"]["alpha_max"],
                                      v["friction"]["alpha_min_friction"])
                     for a, t in zip(alpha, theta)])


def test_generated_case_frames_hold_the_solids_pressures(tmp_path, run_foam):
    """A two-frame run: every frame holds pKin, pFric, ps and Theta next to alpha; ps = pKin + pFric,
    pKin is Lun's pressure at the frame's alpha and Theta, pFric is 0 below alphaMinFriction and
    positive in most of the packed bed; no time directory is written between output times."""
    case = tmp_path / "c"
    v = _generated(case, "time.end_periods=0.1")
    run_foam("./Allrun", cwd=case, log="log.Allrun", timeout=600)
    log = (case / "log.vibratedTwoPhaseEulerFoam").read_text()
    assert "FOAM FATAL" not in log and re.search(r"^End\s*$", log, re.M)
    frames = sorted((case / "postProcessing" / "vtkWrite").glob("*/internal.vtu"))
    assert len(frames) == 2
    for frame in frames:
        mesh = pv.read(frame)
        alpha = np.asarray(mesh.cell_data["alpha.particles"], dtype=float)
        theta = np.asarray(mesh.cell_data["Theta.particles"], dtype=float)
        p_kin, p_fric, p_s = (np.asarray(mesh.cell_data[name], dtype=float) for name in FIELDS)
        scale = p_s.max()
        assert scale > 0
        # the frames are 32-bit floats
        assert np.abs(p_s - p_kin - p_fric).max() <= 1e-6 * scale
        expected = _kinetic(alpha, theta, v)
        assert np.abs(p_kin - expected).max() <= 1e-6 * expected.max()
        assert expected.max() > 0
        loose = alpha < v["friction"]["alpha_min_friction"]
        assert loose.any() and (p_fric[loose] == 0).all()
        packed = alpha > 0.55
        assert packed.sum() > 20 and (p_fric[packed] > 0).mean() > 0.8
    # only the mesh's 0 (and no frame time) is a time directory: frames do not make restart times
    assert sorted(p.name for p in case.iterdir() if re.fullmatch(r"[0-9.e-]+", p.name)) == ["0"]


@pytest.mark.parametrize("model", ["GuoBoyce", "SrivastavaSundaresan"])
def test_frictional_pressure_at_a_known_shear(tmp_path, run_foam, model):
    """Prescribed fields, evaluated once (-postProcess): solids fraction rising with height through
    alphaMinFriction up to alphaMax, simple shear U_x = gammaDot y of the particles and a uniform
    Theta.  In every cell away from the walls (where the cell gradient of the linear U is exact)
    pFric is the model's P_f at that alpha and gammaDot, and pKin Lun's pressure."""
    case = tmp_path / "c"
    v = _generated(case, "time.end_periods=0.1", f"friction.model='{model}'")
    shutil.copytree(case / "0.orig", case / "0")
    run_foam("foamDictionary system/controlDict -entry writeFormat -set ascii > /dev/null && "
             "blockMesh > log.blockMesh 2>&1 && postProcess -func writeCellCentres -time 0 > log.centres 2>&1",
             cwd=case)
    centres = np.asarray(FoamFieldFile(case / "0" / "C").internal_field, dtype=float)
    x, y = centres[:, 0], centres[:, 1]
    n = len(y)
    a_minf, a_max = v["friction"]["alpha_min_friction"], v["particles"]["alpha_max"]
    gamma_dot, theta = 40.0, 2e-4
    # alpha from 0.40 at the bottom row to 0.625 at the top one (GuoBoyce's upper branch starts at 0.62)
    rows = np.rint((y - y.min()) / 0.005).astype(int)
    alpha = 0.40 + (0.625 - 0.40) * rows / rows.max()
    velocity = np.zeros((n, 3))
    velocity[:, 0] = gamma_dot * y
    FoamFieldFile(case / "0" / "alpha.particles").internal_field = alpha
    FoamFieldFile(case / "0" / "U.particles").internal_field = velocity
    theta_file = FoamFieldFile(case / "0" / "Theta.particles")
    # OpenFOAM adds a field file's referenceLevel to the internal field it reads
    theta_file.internal_field = theta - float(theta_file.get("referenceLevel", 0.0))
    run_foam("vibratedTwoPhaseEulerFoam -postProcess -time 0", cwd=case, log="log.postProcess")
    p_kin, p_fric, p_s = (np.asarray(FoamFieldFile(case / "0" / name).internal_field, dtype=float)
                          for name in FIELDS)
    # written with writePrecision 8
    assert np.allclose(p_s, p_kin + p_fric, rtol=2e-7, atol=0)
    d_p, rho_p = v["particles"]["d_p"], v["particles"]["rho_p"]
    interior = ((x > x.min() + 1e-9) & (x < x.max() - 1e-9)
                & (y > y.min() + 1e-9) & (y < y.max() - 1e-9))
    state = strain_state(shear_gradient(gamma_dot, 0.0), theta, d_p, rho_p)
    phi = v["friction"]["coefficients"].get("phi", 28.5)
    expected = np.array([frictional_values(model, float(a), state, a_minf, a_max, phi)["Pf"]
                         for a in alpha])
    assert (expected[interior] > 0).sum() >= 3 * 8 and (expected[interior] == 0).sum() >= 3 * 8
    assert np.allclose(p_fric[interior], expected[interior], rtol=2e-7, atol=0)
    assert np.allclose(p_kin, _kinetic(alpha, np.full(n, theta), v), rtol=2e-7, atol=0)
    assert math.isclose(float(state.gammaDot), gamma_dot, rel_tol=1e-12)


def test_a_phase_without_kinetic_theory_stops_with_the_entry_named(tmp_path, run_foam):
    """phase names a phase the solver does not have: the first write stops, naming the entry and the
    turbulence dictionary it looked for."""
    case = tmp_path / "c"
    _generated(case, "time.end_periods=0.1")
    run_foam("foamDictionary system/controlDict -entry functions.solidsPressure.phase -set grains > /dev/null",
             cwd=case)
    shutil.copytree(case / "0.orig", case / "0")
    run_foam("blockMesh > log.blockMesh 2>&1", cwd=case)
    proc = run_foam("vibratedTwoPhaseEulerFoam -postProcess -time 0", cwd=case, log="log.postProcess", check=False)
    assert proc.returncode != 0
    text = (case / "log.postProcess").read_text()
    assert "FOAM FATAL" in text
    assert "entry phase grains" in text and "turbulenceProperties.grains" in text
