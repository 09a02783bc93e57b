"""vibroBed: parameter-file validation and resolved quantities of vibrobed_cases.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

from vibrobed_cases import ParamError, from_raw, load
from vibrobed import theory
from vibrobed_cases.cli import main

EXAMPLE = Path(__file__).resolve().parents[2] / "cases" / "examples" / "vibratedBed.toml"


def problems_of(raw: dict, overrides: list[str] | None = None) -> list[str]:
    with pytest.raises(ParamError) as info:
        from_raw(raw, overrides)
    return info.value.problems


# --- rejected parameter files: the message names the key ---------------------------------
@pytest.mark.parametrize("raw, key, words", [
    ({"vibration": {"amplitud": 4.5e-3}}, "vibration.amplitud", "unknown key"),
    ({"vibratio": {"amplitude": 4.5e-3}}, "vibratio", "unknown section"),
    ({"vibration": {"amplitude": -1e-3}}, "vibration.amplitude", "negative"),
    ({"flow": {"U_Umf": 0}}, "flow.U_Umf", "> 0"),
    ({"flow": {"U_Umf": -1.4}}, "flow.U_Umf", "> 0"),
    ({"mesh": {"cell_size": "50 mm"}}, "mesh.cell_size", "coarser than the bed"),
    ({"mesh": {"cell_size": 0.3}}, "mesh.cell_size", "coarser than the bed"),
    ({"vibration": {"frequency": "five"}}, "vibration.frequency", "expected a number"),
    ({"run": {"ranks": 2.5}}, "run.ranks", "expected an integer"),
    ({"run": {"bed_monitor": "yes"}}, "run.bed_monitor", "expected a boolean"),
    ({"vibration": {"frequency": True}}, "vibration.frequency", "boolean"),
    ({"friction": {"model": "Gidaspow"}}, "friction.model", "must be one of"),
    ({"friction": {"coefficients": {"Fr": 0.05}}}, "friction.coefficients.Fr", "unknown coeff"),
    ({"friction": {"coefficients": {"phi": "steep"}}}, "friction.coefficients.phi",
     "expected a number"),
    ({"flow": {"Umf": "guess"}}, "flow.Umf", "wen-yu"),
    ({"flow": {"Umf": -0.05}}, "flow.Umf", "> 0"),
    ({"bed": {"h0": 0.5}}, "bed.h0", "lower than"),
    ({"particles": {"alpha_init": 0.65}}, "particles.alpha_init", "above"),
    ({"case": {"solver": "cfd-dem"}}, "vibration.start", "before the inserted bed has settled"),
    ({"case": {"solver": "cfd-dem"}, "vibration": {"start": 0.1}, "dem": {"coarse_graining": 30}},
     "dem.coarse_graining", "<= 20"),
    ({"vibration": {"direction": [0, 1]}}, "vibration.direction", "3 numbers"),
    ({"mesh": {"cell_size": "4 furlongs"}}, "mesh.cell_size", "mm"),
    ({"inlet_oscillation": {"mean": 1.0, "amplitude": 1.5}}, "inlet_oscillation.amplitude",
     "exceeds"),
])
def test_bad_parameters_name_the_key(raw, key, words):
    problems = problems_of(raw)
    assert any(p.startswith(key + ":") and words in p for p in problems), problems


def test_all_problems_reported_at_once():
    problems = problems_of({"vibration": {"amplitude": -1.0, "frequency": -5.0},
                            "flow": {"U_Umf": 0.0}})
    keys = {p.split(":")[0] for p in problems}
    assert {"vibration.amplitude", "vibration.frequency", "flow.U_Umf"} <= keys


def test_cli_rejects_without_traceback(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[vibration]\namplitude = -0.0045\n[flow]\nU_Umf = 0\nfoo = 1\n")
    assert main(["check", str(bad)]) == 1                   # bad data: exit 1
    err = capsys.readouterr().err
    assert "vibration.amplitude" in err and "flow.U_Umf" in err and "flow.foo" in err
    assert "Traceback" not in err
    # the console script too, as a separate process
    proc = subprocess.run([sys.executable, "-m", "vibrobed_cases.cli", "new", str(bad),
                           "-o", str(tmp_path / "c")], capture_output=True, text=True)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert "vibration.amplitude" in proc.stderr
    assert not (tmp_path / "c").exists()


def test_broken_toml_is_reported(tmp_path, capsys):
    bad = tmp_path / "broken.toml"
    bad.write_text("[vibration\nfrequency = 5\n")
    assert main(["check", str(bad)]) == 1
    assert "not valid TOML" in capsys.readouterr().err


def test_set_override_is_validated_and_applied():
    p = load(EXAMPLE, ["vibration.frequency=7", "mesh.cell_size='10 d_p'"])
    assert p.values["vibration"]["frequency"] == 7.0
    assert math.isclose(p.resolved["cell_size"], 10 * 238e-6)
    problems = problems_of({}, ["vibration.amplitude=-2e-3"])
    assert problems[0].startswith("vibration.amplitude:")


def test_overrides_are_named_in_the_copied_title():
    # the file's title says "5 Hz"; a case made with --set vibration.frequency=5.5 must not
    # claim 5 Hz alone in its Allrun and dictionary headers
    plain = load(EXAMPLE)
    p = load(EXAMPLE, ["vibration.frequency=5.5", "bed.h0=0.1", "vibration.frequency=6",
                       "slurm.time=30"])
    assert p.values["case"]["title"] == (
        f"{plain.values['case']['title']} [set: vibration.frequency=6.0, bed.h0=0.1]")
    own = load(EXAMPLE, ["vibration.frequency=5.5", "case.title='5.5 Hz run'"])
    assert own.values["case"]["title"] == "5.5 Hz run"
    assert load(EXAMPLE, []).values["case"]["title"] == plain.values["case"]["title"]


# --- resolved quantities -----------------------------------------------------------------
def test_wen_yu_umf_for_238um_glass_in_air():
    umf = theory.wen_yu_umf(238e-6, 2500.0, 1.2, 1.8e-5)
    assert abs(umf - 0.046) / 0.046 < 0.03
    # independent check of the correlation: Re_mf from Ar by hand
    ar = 1.2 * (2500 - 1.2) * 9.81 * (238e-6) ** 3 / (1.8e-5) ** 2
    re = math.sqrt(33.7**2 + 0.0408 * ar) - 33.7
    assert math.isclose(umf * 1.2 * 238e-6 / 1.8e-5, re, rel_tol=1e-12)


def test_ergun_umf_balances_bed_weight():
    eps, d, rp, rg, mu = 0.4, 238e-6, 2500.0, 1.2, 1.8e-5
    u = theory.ergun_umf(d, rp, rg, mu, eps)
    dp_per_l = 150 * (1 - eps) ** 2 / eps**3 * mu * u / d**2 + 1.75 * (1 - eps) / eps**3 * rg * u**2 / d
    weight = (1 - eps) * (rp - rg) * 9.81
    assert math.isclose(dp_per_l, weight, rel_tol=1e-9)


def test_resolved_parameters_of_the_paper_case():
    p = load(EXAMPLE)
    r = p.resolved
    assert math.isclose(r["Gamma"], 4.5e-3 * (2 * math.pi * 5) ** 2 / 9.81, rel_tol=1e-12)
    assert abs(r["Gamma"] - 0.45) < 0.005                      # docs/physics.md §2: 0.45 at 4.5 mm
    assert abs(load(EXAMPLE, ["vibration.amplitude=8e-3"]).resolved["Gamma"] - 0.80) < 0.01
    # docs/physics.md §4 Eq. 1 at h0 = 0.1 m, eps_s = 0.63
    assert math.isclose(r["f_r_star"], math.sqrt(9.81 / 0.1 * 1.63 / 0.37) / (2 * math.pi),
                        rel_tol=1e-12)
    assert abs(r["f_r_star"] - 3.31) < 0.01
    assert r["Umf_source"] == "Wen-Yu correlation"
    assert math.isclose(r["U"], 1.4 * r["Umf"], rel_tol=1e-12)
    assert math.isclose(r["max_deltaT"], 0.2 / 200)
    assert math.isclose(r["frame_interval"], 0.01)
    assert r["cells"] == [100, 175, 1] and r["n_cells"] == 17500   # 2 mm cells
    assert r["frameMotion"] == "sinusoidal" and r["variant"] == "vibration"
    # perfect gas at p_ref has the requested density
    T = r["gas_temperature"]
    assert math.isclose(1e5 * 28.9 / (8314.47 * T), 1.2, rel_tol=1e-12)


def test_umf_sources_are_recorded():
    assert load(EXAMPLE, ["flow.Umf=0.05"]).resolved["Umf_source"] == "measured value"
    assert math.isclose(load(EXAMPLE, ["flow.Umf=0.05"]).resolved["U"], 0.07)
    assert load(EXAMPLE, ["flow.Umf='ergun'"]).resolved["Umf_source"].startswith("Ergun")


def test_four_variants_of_fig4b():
    osc = ["inlet_oscillation.mean=1.92", "inlet_oscillation.amplitude=1.25"]
    assert load(EXAMPLE, ["vibration.amplitude=0"]).resolved["variant"] == "free bubbling"
    assert load(EXAMPLE, ["vibration.amplitude=0"]).resolved["frameMotion"] == "none"
    assert load(EXAMPLE).resolved["variant"] == "vibration"
    g = load(EXAMPLE, ["vibration.amplitude=0", *osc]).resolved
    assert g["variant"] == "gas oscillation"
    assert math.isclose(g["inlet_oscillation"]["U_mean"], 1.92 * g["Umf"])
    assert math.isclose(g["inlet_oscillation"]["U_amplitude"], 1.25 * g["Umf"])
    assert g["inlet_oscillation"]["frequency"] == 5.0
    assert load(EXAMPLE, osc).resolved["variant"] == "vibration + gas oscillation"


def test_zero_oscillation_amplitude_is_a_steady_inlet_at_the_mean():
    r = load(EXAMPLE, ["inlet_oscillation.mean=1.92", "inlet_oscillation.amplitude=0"]).resolved
    assert r["inlet_oscillation"] is None and r["variant"] == "vibration"
    assert math.isclose(r["U"], 1.92 * r["Umf"])


def test_reference_page_matches_the_schema():
    from vibrobed_cases.schema import markdown_reference
    page = (EXAMPLE.parents[2] / "docs" / "cases" / "parameters.md").read_text()
    assert markdown_reference().strip() in page, "regenerate docs/cases/parameters.md " \
        "(vibrobed-case schema)"


def test_example_file_is_the_default_operating_point():
    from vibrobed_cases.schema import defaults
    p = load(EXAMPLE)
    d = defaults()
    for section in ("particles", "gas", "bed", "flow", "vibration", "mesh", "run"):
        assert p.values[section] == d[section], section
