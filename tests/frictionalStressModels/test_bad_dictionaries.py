"""Bad model dictionaries stop with a clear message naming the entry."""
from __future__ import annotations

import pytest

from foam_apps import foam

pytestmark = pytest.mark.foam

GOOD = {
    "GuoBoyce": "GuoBoyceCoeffs { phi 28.5; }",
    "SrivastavaSundaresan": "SrivastavaSundaresanCoeffs { Fr 0.05; r 2; s 5; phi 28.5; }",
    "SchaefferAlphaMax": "SchaefferAlphaMaxCoeffs { phi 28.5; }",
}

# (model, alphaMinFriction, alphaMax, coefficient block, extra flags, expected text)
BAD = {
    "missing_phi": ("GuoBoyce", 0.5, 0.63, "GuoBoyceCoeffs { delta 0.01; }", [],
                    ["Entry 'phi' not found", "GuoBoyceCoeffs"]),
    "missing_Fr": ("SrivastavaSundaresan", 0.5, 0.63, "SrivastavaSundaresanCoeffs { r 2; s 5; phi 28.5; }", [],
                   ["Entry 'Fr' not found"]),
    "alphaMinFriction_above_alphaMax": ("GuoBoyce", 0.65, 0.63, GOOD["GuoBoyce"], [],
                                        ["alphaMinFriction (0.65)", "alphaMax (0.63)"]),
    "alphaMinFriction_equal_alphaMax": ("SchaefferAlphaMax", 0.63, 0.63, GOOD["SchaefferAlphaMax"], [],
                                        ["alphaMinFriction (0.63)", "smaller than alphaMax"]),
    "gap_below_delta": ("SrivastavaSundaresan", 0.625, 0.63, GOOD["SrivastavaSundaresan"], [],
                        ["alphaMinFriction (0.625)", "by more than 0.01"]),
    "phi_above_90": ("SchaefferAlphaMax", 0.5, 0.63, "SchaefferAlphaMaxCoeffs { phi 95; }", [],
                     ["Entry 'phi' = 95", "out of range", "0 < phi < 90"]),
    "phi_negative": ("GuoBoyce", 0.5, 0.63, "GuoBoyceCoeffs { phi -5; }", [],
                     ["Entry 'phi' = -5", "0 < phi < 60"]),
    "delta_negative": ("GuoBoyce", 0.5, 0.63, "GuoBoyceCoeffs { phi 28.5; delta -0.01; }", [],
                       ["Entry 'delta' = -0.01", "out of range"]),
    "exponent_negative": ("GuoBoyce", 0.5, 0.63, "GuoBoyceCoeffs { phi 28.5; schaefferExponent -10; }", [],
                          ["Entry 'schaefferExponent' = -10"]),
    "strainRate_unknown": ("GuoBoyce", 0.5, 0.63, "GuoBoyceCoeffs { phi 28.5; strainRate staggered; }",
                           [], ["Entry 'strainRate' = staggered", "cellCentred", "faceAveraged"]),
    "negative_d": ("SrivastavaSundaresan", 0.5, 0.63, GOOD["SrivastavaSundaresan"], ["-d", "-2.38e-4"],
                   ["particle diameter d", "must be positive", "phaseProperties"]),
}


@pytest.mark.parametrize("name", list(BAD))
def test_bad_dictionary_stops_with_message(foam_env, tmp_path, name):
    model, a_minf, a_max, coeffs, flags, expected = BAD[name]
    dict_file = tmp_path / "modelDict"
    dict_file.write_text(f"frictionalStressModel {model};\nalphaMax {a_max};\n"
                         f"alphaMinFriction {a_minf};\n{coeffs}\n")
    proc = foam(["testFrictionalStressModels", "-dict", str(dict_file), "-alphas", "(0.55 0.6)",
                 "-gradU", "(0 1 0 0 0 0 0 0 0)", "-output", str(tmp_path / "out.csv"),
                 "-workDir", str(tmp_path / "work")] + flags, tmp_path, foam_env)
    assert proc.returncode != 0, proc.stdout[-2000:]
    assert "FOAM FATAL" in proc.stdout
    for text in expected:
        assert text in proc.stdout, f"{text!r} missing from:\n{proc.stdout[-2000:]}"


@pytest.mark.parametrize("model", list(GOOD))
def test_good_dictionary_runs(foam_env, tmp_path, model):
    """The control: the same set-up with a valid dictionary passes."""
    dict_file = tmp_path / "modelDict"
    dict_file.write_text(f"frictionalStressModel {model};\nalphaMax 0.63;\n"
                         f"alphaMinFriction 0.5;\n{GOOD[model]}\n")
    proc = foam(["testFrictionalStressModels", "-dict", str(dict_file), "-alphas", "(0.55 0.6)",
                 "-gradU", "(0 1 0 0 0 0 0 0 0)", "-output", str(tmp_path / "out.csv"),
                 "-workDir", str(tmp_path / "work")], tmp_path, foam_env)
    assert proc.returncode == 0 and "PASSED" in proc.stdout, proc.stdout[-2000:]
