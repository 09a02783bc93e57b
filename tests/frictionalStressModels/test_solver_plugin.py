"""The library loads into the PACKAGED twoPhaseEulerFoam through ``libs`` and each
new model runs the stock fluidisedBed tutorial (kineticTheory) for 30 steps."""
from __future__ import annotations

import pytest

import fluidised_bed as bed

pytestmark = [pytest.mark.foam, pytest.mark.slow]

STEPS = 30


@pytest.mark.parametrize("model", ["GuoBoyce", "SrivastavaSundaresan", "SchaefferAlphaMax"])
def test_packaged_solver_runs_model(foam_env, tmp_path, model):
    case = bed.prepare(tmp_path, model, STEPS * bed.DELTA_T, foam_env)
    result = bed.run(case, foam_env, timeout=900)
    assert result.returncode == 0, result.log[-3000:]
    assert f"Selecting frictionalStressModel {model}" in result.log
    assert "\nEnd" in result.log
    assert result.steps >= STEPS
    assert not result.has_nan, "NaN in the solver log"
    # bounded solids fraction (tutorial alphaMax 0.62)
    assert -1e-6 <= result.alpha_min and result.alpha_max <= 0.62 + 0.01, (result.alpha_min, result.alpha_max)


def test_packaged_solver_rejects_bad_alpha_limits(foam_env, tmp_path):
    case = bed.prepare(tmp_path, "GuoBoyce", bed.DELTA_T, foam_env, alpha_min_friction=0.7)
    result = bed.run(case, foam_env, timeout=300)
    assert result.returncode != 0
    assert "alphaMinFriction (0.7)" in result.log and "alphaMax (0.62)" in result.log
    assert "turbulenceProperties.particles" in result.log
