"""Cell-by-cell checks of the frictional-stress models against docs/physics.md §3.

The C++ application testFrictionalStressModels evaluates each model on a row of
cells of a real twoPhaseEulerFoam phaseModel (through the same calls
kineticTheory makes) and checks its own consistency; here the values are
compared with the independent Python implementation in vibrobed.closures.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from vibrobed import closures as ref
from foam_apps import foam, foam_list, read_csv

pytestmark = pytest.mark.foam

MODELS = ["GuoBoyce", "SrivastavaSundaresan", "SchaefferAlphaMax"]
A_MINF, A_MAX = 0.5, 0.63
D_P, RHO_P = 238e-6, 2500.0
A_SWITCH = A_MAX - ref.DELTA
H = 1e-7

# alpha at and around alphaMinFriction, alphaMax - delta and alphaMax
ALPHAS = [0.3, 0.45, A_MINF - 1e-6, A_MINF, A_MINF + 1e-6, A_MINF + 1e-4, 0.52, 0.55, 0.58,
          0.6, 0.61, 0.619, A_SWITCH - 1e-6, A_SWITCH, A_SWITCH + 1e-6, 0.622, 0.625, 0.629,
          A_MAX, A_MAX + 1e-6, 0.632, 0.635, 0.64, 0.65]

# (gammaDot [1/s], div(U) [1/s], Theta [m2/s2])
STRAIN_STATES = {
    "shear": (10.0, 0.0, 0.0),
    "shear_theta": (1.0, 0.0, 1e-4),
    "dilation": (10.0, 2.0, 1e-5),       # 0 < X < 1
    "dilation_X_gt_1": (1.0, 5.0, 0.0),  # X > 1: P_f = 0
    "compaction": (10.0, -3.0, 1e-5),    # n = 1.03, ratio > 1
    "compaction_cap": (1.0, -50.0, 0.0), # ratio capped at (n/(n-1))^(n-1), mu_f = 0
    "slow_shear": (0.05, 0.0, 0.0),      # viscosity cap muMax reached early
}


def run_app(foam_env, tmp_path: Path, model: str, alphas, G: np.ndarray, Theta: float,
            extra: list[str] | None = None) -> tuple[dict[str, np.ndarray], str]:
    out = tmp_path / f"{model}.csv"
    cmd = ["testFrictionalStressModels", "-model", model, "-alphas", foam_list(alphas),
           "-gradU", foam_list(G.ravel()), "-Theta", repr(Theta), "-d", repr(D_P),
           "-rho", repr(RHO_P), "-h", repr(H), "-output", str(out),
           "-workDir", str(tmp_path / f"work-{model}")] + (extra or [])
    proc = foam(cmd, tmp_path, foam_env)
    assert proc.returncode == 0 and "PASSED" in proc.stdout, proc.stdout[-3000:]
    return read_csv(out), proc.stdout


def near_branch(a: float) -> bool:
    return any(abs(a - b) <= 2 * H for b in (A_MINF, A_SWITCH, A_MAX))


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("case", list(STRAIN_STATES))
def test_values_match_spec(foam_env, tmp_path, model, case):
    gamma_dot, div_u, Theta = STRAIN_STATES[case]
    G = ref.shear_gradient(gamma_dot, div_u)
    got, _ = run_app(foam_env, tmp_path, model, ALPHAS, G, Theta)
    s = ref.strain_state(G, Theta, D_P, RHO_P)

    # The state the model saw is the one asked for
    np.testing.assert_allclose(got["divU"], s.divU, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(got["gammaDot"], s.gammaDot, rtol=1e-9)

    expected = [ref.frictional_values(model, a, s, A_MINF, A_MAX) for a in ALPHAS]
    for key in ("Pc", "Pf", "PfPrime", "nuf", "muf"):
        want = np.array([e[key] for e in expected])
        np.testing.assert_allclose(got[key], want, rtol=1e-8, atol=1e-300,
                                   err_msg=f"{model} {case} {key}")
    assert np.all(got["Pf"] >= 0) and np.all(got["muf"] <= ref.MU_MAX * (1 + 1e-12))

    # P_f' against a central difference of P_f
    fd = (got["PfPlus"] - got["PfMinus"]) / (2 * H)
    for a, analytic, numeric in zip(ALPHAS, got["PfPrime"], fd):
        if not near_branch(a):
            assert numeric == pytest.approx(analytic, rel=1e-4, abs=1e-12), (model, case, a)

    # The strain state exercises the branch it is meant to
    active = [e for a, e in zip(ALPHAS, expected) if e["Pc"] > 0]
    assert active, "no alpha with a frictional pressure"
    if model != "SchaefferAlphaMax":
        if case == "dilation_X_gt_1":
            assert all(e["ratio"] == 0 and e["Pf"] == 0 for e in active)
            assert np.all(got["Pf"] == 0) and np.any(got["Pc"] > 0)
        elif case == "dilation":
            assert all(0 < e["ratio"] < 1 for e in active)
        elif case == "compaction":
            assert all(e["ratio"] > 1 and not e["capped"] for e in active)
        elif case == "compaction_cap":
            assert all(e["capped"] for e in active)
            assert np.all(got["muf"] == 0) and np.any(got["Pf"] > got["Pc"])
    if case == "slow_shear":
        assert np.any(np.isclose(got["muf"], ref.MU_MAX, rtol=1e-12)), "viscosity cap not reached"


@pytest.mark.parametrize("model", MODELS)
def test_continuity_of_critical_pressure(foam_env, tmp_path, model):
    eps = 1e-9
    alphas = [A_MINF - eps, A_MINF + eps, 0.55, A_SWITCH - eps, A_SWITCH + eps, A_MAX - eps, A_MAX + eps]
    got, _ = run_app(foam_env, tmp_path, model, alphas, ref.shear_gradient(10.0, 0.0), 0.0)
    pc = got["Pc"]
    assert pc[0] == 0
    if model == "SchaefferAlphaMax":
        assert np.all(pc[:6] == 0) and 0 <= pc[6] < 1e-60
        return
    # at alphaMinFriction: P_c rises from 0 continuously
    assert pc[1] < 1e-5 * pc[2]
    # across alphaMax - delta: GuoBoyce's transition factor n_t is 1 - 5.3e-4 there,
    # so the jump is that small; Srivastava-Sundaresan continues exactly
    jump = abs(pc[4] - pc[3]) / pc[3]
    if model == "GuoBoyce":
        n_t = 2 / math.pi * math.atan(ref.TRANSITION * (A_SWITCH - A_MINF))
        assert jump == pytest.approx(1 - n_t, rel=1e-2)
        assert jump < 1e-3
    else:
        # no jump beyond the change the slope gives over 2 eps (C1 continuation)
        assert abs(pc[4] - pc[3]) <= 1.01 * 2 * eps * max(got["PfPrime"][3], got["PfPrime"][4])
        assert got["PfPrime"][4] == pytest.approx(got["PfPrime"][3], rel=1e-6)
    # P_f follows P_c with the same ratio (pure shear: ratio 1)
    np.testing.assert_allclose(got["Pf"], pc, rtol=1e-12)


def test_theta_from_registry_and_warning(foam_env, tmp_path):
    """Theta.<phase> enters zeta; without the field the model uses 0 and warns once."""
    G = ref.shear_gradient(1.0, 0.5)
    alphas = [0.55, 0.6, 0.62]
    with_theta, _ = run_app(foam_env, tmp_path, "GuoBoyce", alphas, G, 1e-3)
    s = ref.strain_state(G, 1e-3, D_P, RHO_P)
    want = [ref.frictional_values("GuoBoyce", a, s, A_MINF, A_MAX)["Pf"] for a in alphas]
    np.testing.assert_allclose(with_theta["Pf"], want, rtol=1e-8)

    (tmp_path / "none").mkdir()
    without, log = run_app(foam_env, tmp_path / "none", "GuoBoyce", alphas, G, 1e-3, ["-noTheta"])
    s0 = ref.strain_state(G, 0.0, D_P, RHO_P)
    want0 = [ref.frictional_values("GuoBoyce", a, s0, A_MINF, A_MAX)["Pf"] for a in alphas]
    np.testing.assert_allclose(without["Pf"], want0, rtol=1e-8)
    assert log.count("Theta.particles not found") == 1
    # Theta reduces X under dilation, so P_f is larger with it
    assert np.all(with_theta["Pf"] > without["Pf"])


@pytest.mark.parametrize("model", MODELS)
def test_face_averaged_strain_rate_equals_cell_centred_on_a_linear_field(foam_env, tmp_path, model):
    """strainRate faceAveraged measures S:S on the faces; for the probe's linear velocity field
    (the same gradient in every cell and on every face) it must give the cell-centred values."""
    coeffs = {"GuoBoyce": "phi 28.5;", "SrivastavaSundaresan": "Fr 0.05; r 2; s 5; phi 28.5;",
              "SchaefferAlphaMax": "phi 28.5;"}[model]
    dict_file = tmp_path / "modelDict"
    dict_file.write_text(f"frictionalStressModel {model};\nalphaMax {A_MAX};\n"
                         f"alphaMinFriction {A_MINF};\n"
                         f"{model}Coeffs {{ {coeffs} strainRate faceAveraged; }}\n")
    gamma_dot, div_u, Theta = STRAIN_STATES["dilation"]
    G = ref.shear_gradient(gamma_dot, div_u)
    alphas = [0.52, 0.58, 0.6, 0.625, 0.635]
    got, _ = run_app(foam_env, tmp_path, model, alphas, G, Theta, ["-dict", str(dict_file)])
    s = ref.strain_state(G, Theta, D_P, RHO_P)
    for key in ("Pc", "Pf", "PfPrime"):
        want = np.array([ref.frictional_values(model, a, s, A_MINF, A_MAX)[key] for a in alphas])
        np.testing.assert_allclose(got[key], want, rtol=1e-8, atol=1e-300, err_msg=key)


# odd-even (checkerboard) mode: u_y = a (-1)^i on a row of cubes of side 1 mm (the probe's
# mesh); every x-face then has du_y/dx = 2a/h, the cell-centred (Gauss linear) gradient of an
# interior cell is 0, and the face average of S:S over its six faces (two x-faces with
# S:S = 2 (a/h)^2, four side faces without) is (2/3) (a/h)^2, i.e. gammaDot = sqrt(4/3) a/h
ODD_EVEN_A, PROBE_H = 0.1, 1e-3
ODD_EVEN_ALPHAS = {"GuoBoyce": [0.52, 0.55, 0.58, 0.6, 0.61, 0.6, 0.58, 0.55],
                   # below the 100 Pa s viscosity cap both at rest and with the mode
                   "SrivastavaSundaresan": [0.52, 0.53, 0.54, 0.55, 0.56, 0.55, 0.54, 0.53],
                   # P_f only above alpha_max; mu_f = P_f sin(phi)/gammaDot under the 100 Pa s cap
                   "SchaefferAlphaMax": [0.632, 0.634, 0.636, 0.638, 0.639, 0.64, 0.637, 0.633]}


@pytest.mark.parametrize("model", MODELS)
def test_face_averaged_strain_rate_sees_a_checkerboard_mode(foam_env, tmp_path, model):
    """strainRate faceAveraged exists for the odd-even velocity mode a collocated gradient
    misses: cell-centred, the interior cells read S:S = 0 (no shear pressure, no viscosity from
    the mode); face-averaged, they get the values of gammaDot = sqrt(4/3) a/h."""
    coeffs = {"GuoBoyce": "phi 28.5;", "SrivastavaSundaresan": "Fr 0.05; r 2; s 5; phi 28.5;",
              "SchaefferAlphaMax": "phi 28.5;"}[model]
    alphas = ODD_EVEN_ALPHAS[model]
    theta = 1e-4
    got = {}
    for rate in ("cellCentred", "faceAveraged"):
        (tmp_path / rate).mkdir()
        d = tmp_path / f"dict-{rate}"
        d.write_text(f"frictionalStressModel {model};\nalphaMax {A_MAX};\nalphaMinFriction {A_MINF};\n"
                     f"{model}Coeffs {{ {coeffs} strainRate {rate}; }}\n")
        got[rate], _ = run_app(foam_env, tmp_path / rate, model, alphas, np.zeros((3, 3)), theta,
                               ["-dict", str(d), "-oddEven", f"(0 {ODD_EVEN_A} 0)"])
    inner = slice(1, len(alphas) - 1)      # the end cells see the mode through their wall face
    cell = got["cellCentred"]
    # the cell-centred strain rate reads ~0 in the interior (central differences cancel) ...
    assert np.all(cell["SS"][inner] < 1e-20) and np.all(cell["SS"][[0, -1]] > 1e3)
    rest = ref.strain_state(np.zeros((3, 3)), theta, D_P, RHO_P)
    face_state = ref.strain_state(ref.shear_gradient(math.sqrt(4 / 3) * ODD_EVEN_A / PROBE_H, 0.0),
                                  theta, D_P, RHO_P)
    for i, a in list(enumerate(alphas))[inner]:
        at_rest = ref.frictional_values(model, a, rest, A_MINF, A_MAX)
        want = ref.frictional_values(model, a, face_state, A_MINF, A_MAX)
        for key in ("Pc", "Pf", "nuf"):
            # ... so the cell-centred model answers as if the bed were at rest ...
            assert cell[key][i] == pytest.approx(at_rest[key], rel=1e-6, abs=1e-20), (key, a)
            # ... while the face-averaged one sees the mode's shear rate
            assert got["faceAveraged"][key][i] == pytest.approx(want[key], rel=1e-6), (key, a)
        if model == "GuoBoyce":
            assert want["Pc"] > 1.0 and at_rest["Pc"] == 0.0       # P_c grows with gammaDot^2
        elif model == "SchaefferAlphaMax":
            assert at_rest["muf"] == ref.MU_MAX > want["muf"] > 0  # finite shear: below the cap
        else:
            assert at_rest["nuf"] > want["nuf"] > 0               # zeta includes the mode
