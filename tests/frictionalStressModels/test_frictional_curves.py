"""The frictionalCurves utility: CSV contract and values for every model."""
from __future__ import annotations

import math

import numpy as np
import pytest

from vibrobed import closures as ref
from foam_apps import foam, read_csv, read_metadata

pytestmark = pytest.mark.foam

COLUMNS = ["alpha", "Pc", "Pf", "PfPrime", "nuf", "muf"]


@pytest.mark.parametrize("model", ["GuoBoyce", "SrivastavaSundaresan", "SchaefferAlphaMax"])
def test_curves_follow_spec(foam_env, tmp_path, model):
    out = tmp_path / "curve.csv"
    proc = foam(["frictionalCurves", "-model", model, "-gammaDot", "10", "-divU", "0.5",
                 "-Theta", "1e-5", "-alphaRange", "(0.45 0.66)", "-nPoints", "85",
                 "-output", str(out), "-workDir", str(tmp_path / "work")], tmp_path, foam_env)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert not (tmp_path / "work").exists(), "scratch case not removed"

    lines = out.read_text().splitlines()
    header = next(ln for ln in lines if not ln.startswith("#"))
    assert header == ",".join(COLUMNS)
    meta = read_metadata(out)
    assert meta["model"] == model and float(meta["gammaDot"]) == 10
    assert float(meta["alphaMax"]) == 0.63 and float(meta["alphaMinFriction"]) == 0.5

    got = read_csv(out)
    assert len(got["alpha"]) == 85
    s = ref.strain_state(ref.shear_gradient(10.0, 0.5), 1e-5, 238e-6, 2500.0)
    for i, a in enumerate(got["alpha"]):
        want = ref.frictional_values(model, a, s, 0.5, 0.63)
        for key in ("Pc", "Pf", "PfPrime", "nuf", "muf"):
            assert got[key][i] == pytest.approx(want[key], rel=1e-8, abs=1e-300), (key, a)
    np.testing.assert_allclose(got["muf"], 2500.0 * got["alpha"] * got["nuf"], rtol=1e-10)


def test_upstream_model_through_the_same_interface(foam_env, tmp_path):
    """Upstream JohnsonJackson is selectable too; its P_f is Fr (a-amf)^2/max(amax-a, 0.05)^5."""
    out = tmp_path / "jj.csv"
    proc = foam(["frictionalCurves", "-model", "JohnsonJackson", "-nPoints", "22",
                 "-output", str(out), "-workDir", str(tmp_path / "work")], tmp_path, foam_env)
    assert proc.returncode == 0, proc.stdout[-2000:]
    got = read_csv(out)
    a = got["alpha"]
    want = 0.05 * np.maximum(a - 0.5, 0) ** 2 / np.maximum(0.63 - a, 0.05) ** 5
    np.testing.assert_allclose(got["Pf"], want, rtol=1e-10)
    np.testing.assert_allclose(got["Pc"], got["Pf"])
    # upstream nu = 0.5 s * (pf/rho) sin(phi)
    np.testing.assert_allclose(got["nuf"], 0.5 * want / 2500.0 * math.sin(math.radians(28.5)), rtol=1e-10)
