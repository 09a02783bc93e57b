"""vibroBed tests: `vibrobed design` against the paper's Table 1 and Eqs. 1-8.

License: GPL-3.0-or-later
"""

import json
import math

import pytest

from vibrobed import theory
from vibrobed.cli import main
from vibrobed.design import DesignInputs, best_map_point, recommend, structure_fade_height
from vibrobed.errors import VibrobedError

PAPER_BED = DesignInputs(d_p=238e-6, rho_p=2500.0, h0=0.1, width=0.2)


def _value(design, key):
    return design.quantities[key].value


@pytest.mark.parametrize("row", range(5))
def test_table1_model_columns_to_the_printed_digits(row):
    """Particles in the middle of each Table 1 class: D_b of that row, and u_b*, h_1,c*, f_r,c* as printed."""
    d_low, d_high, rho = theory.TABLE1_PARTICLES[row]
    design = recommend(DesignInputs(d_p=math.sqrt(d_low * d_high), rho_p=rho, h0=0.1, width=0.2))
    printed = theory.PAPER_TABLE1[row]
    assert design.quantities["D_b"].basis == "experiment"
    assert round(1000 * _value(design, "D_b")) == printed["D_b"]
    assert round(_value(design, "u_b_star"), 2) == pytest.approx(printed["u_b_star"])
    assert round(1000 * _value(design, "h_1c_star")) == printed["h_1c_star"]
    assert round(_value(design, "f_rc_star_table1"), 2) == pytest.approx(printed["f_rc_star"])


def test_coefficients_of_eqs_7_and_8():
    design = recommend(PAPER_BED)
    assert _value(design, "C3") == pytest.approx(0.3341, abs=5e-5)
    assert _value(design, "C2") == pytest.approx(2.023, abs=5e-4)
    assert _value(design, "h_1c_star") == pytest.approx(2.023 * _value(design, "D_b"), rel=3e-4)


def test_paper_bed_uses_eq2_at_the_critical_height():
    design = recommend(PAPER_BED)
    d_b = _value(design, "D_b")
    h1c = 2.0230 * d_b
    expected = 0.3341 * math.sqrt(9.81 / h1c)  # Eq. 2 written with C3
    assert _value(design, "frequency") == pytest.approx(expected, rel=5e-4)
    assert "Eq. 2" in design.quantities["frequency"].source
    # lambda_V = u_b*/f = h_1,c* + D_b at the self-consistent critical height (Eq. 5)
    assert _value(design, "lambda_V") == pytest.approx(h1c + d_b, rel=5e-4)
    # the paper's amplitude and its vibration strength
    assert _value(design, "amplitude") == 4.5e-3
    omega = 2 * math.pi * _value(design, "frequency")
    assert _value(design, "Gamma") == pytest.approx(4.5e-3 * omega**2 / 9.81)
    assert _value(design, "Gamma") < 1
    # U/U_mf 1.4 of the Wen-Yu U_mf (0.046 m/s for 238 um glass in air)
    assert _value(design, "U_mf") == pytest.approx(0.0462, abs=5e-4)
    assert _value(design, "U") == pytest.approx(1.4 * _value(design, "U_mf"))


def test_shallow_bed_uses_eq1_with_h0_and_is_continuous_at_the_critical_height():
    shallow = recommend(DesignInputs(d_p=238e-6, rho_p=2500.0, h0=0.02, width=0.2))
    assert _value(shallow, "frequency") == pytest.approx(0.3341 * math.sqrt(9.81 / 0.02), rel=2e-4)
    assert "Eq. 1" in shallow.quantities["frequency"].source
    h1c = _value(shallow, "h_1c_star")
    below = recommend(DesignInputs(d_p=238e-6, rho_p=2500.0, h0=h1c * (1 - 1e-9), width=0.2))
    above = recommend(DesignInputs(d_p=238e-6, rho_p=2500.0, h0=h1c * (1 + 1e-9), width=0.2))
    assert _value(below, "frequency") == pytest.approx(_value(above, "frequency"), rel=1e-8)
    # taller beds: the frequency no longer changes
    assert _value(recommend(DesignInputs(238e-6, 2500.0, 0.3, 0.2)), "frequency") == \
        pytest.approx(_value(recommend(PAPER_BED), "frequency"))


def test_amplitude_is_reduced_when_4_5_mm_would_lift_the_bed_off():
    design = recommend(DesignInputs(d_p=238e-6, rho_p=2500.0, h0=0.01, width=0.2))
    assert 4.5e-3 * (2 * math.pi * _value(design, "frequency")) ** 2 / 9.81 > 1
    assert _value(design, "Gamma") < 1
    assert _value(design, "Gamma") == pytest.approx(4.5e-3 * (2 * math.pi * 5) ** 2 / 9.81)
    assert design.quantities["amplitude"].basis == "assumption"
    forced = recommend(DesignInputs(d_p=238e-6, rho_p=2500.0, h0=0.01, width=0.2, amplitude=8e-3))
    assert _value(forced, "Gamma") > 1 and any("lifts off" in n for n in forced.notes)
    # 500 um, 6000 kg/m3 in a 2 cm bed: 7.4 Hz, 4.5 mm gives Gamma 0.99 -- kept, with a note
    close = recommend(DesignInputs(d_p=500e-6, rho_p=6000.0, h0=0.02, width=0.4))
    assert 0.9 < _value(close, "Gamma") < 1 and _value(close, "amplitude") == 4.5e-3
    assert any("close to lift-off" in n for n in close.notes)
    assert not any("lift-off" in n for n in recommend(PAPER_BED).notes)


def test_given_inputs_replace_the_defaults_and_say_so():
    design = recommend(DesignInputs(d_p=238e-6, rho_p=2500.0, h0=0.1, width=0.4, umf=0.0448, d_b=0.03,
                                    lambda_h=0.05))
    assert design.quantities["D_b"].basis == "input" and _value(design, "D_b") == 0.03
    assert _value(design, "u_b_star") == pytest.approx(0.71 * math.sqrt(9.81 * 0.03))
    assert design.quantities["U_mf"].basis == "input" and _value(design, "U") == pytest.approx(1.4 * 0.0448)
    assert _value(design, "bubbles_per_row") == pytest.approx(0.4 / 0.05)
    assert "f_rc_star_table1" not in design.quantities


def test_far_particles_are_flagged():
    design = recommend(DesignInputs(d_p=3e-3, rho_p=1000.0, h0=0.1, width=0.2))
    assert any("far from every particle class" in n for n in design.notes)


def _map(points, bands=None):
    return {"points": points, "criterion": {"min_contrast": 0.3, "min_bubbles_per_row": 2}, "bands": bands or []}


def test_map_comparison_takes_the_frequency_of_the_highest_r2t():
    points = [{"case": f"f{f}", "frequency": f, "amplitude": 4.5e-3, "r_2T": r, "lambda_H": lh}
              for f, r, lh in ((3.0, 0.2, 0.05), (5.0, 0.8, 0.066), (7.0, 0.5, 0.04), (6.0, None, None))]
    structure_map = _map(points)
    assert best_map_point(structure_map)["frequency"] == 5.0
    design = recommend(PAPER_BED, structure_map)
    assert _value(design, "frequency_map") == 5.0
    assert design.quantities["frequency_map"].basis == "map"
    assert _value(design, "frequency_map_vs_model") == pytest.approx(5.0 - _value(design, "frequency"))
    assert design.quantities["lambda_H"].basis == "map" and _value(design, "lambda_H") == 0.066


def test_fade_height_from_banded_profiles():
    bands = [{"case": "a", "bands": [{"height": h, "contrast": c} for h, c in
                                     ((0.01, 0.1), (0.03, 0.5), (0.05, 0.4), (0.07, 0.2), (0.09, 0.1))]},
             {"case": "b", "bands": [{"height": 0.02, "contrast": 0.1}]}]
    assert structure_fade_height(_map([], bands))["height"] == 0.07
    assert structure_fade_height(_map([], [{"case": "c", "bands": [{"height": 0.01, "contrast": 0.1}]}])) is None


def test_bad_inputs_are_refused():
    with pytest.raises(VibrobedError):
        recommend(DesignInputs(d_p=238e-6, rho_p=2500.0, h0=0.0, width=0.2))
    with pytest.raises(VibrobedError):
        recommend(DesignInputs(d_p=238e-6, rho_p=2500.0, h0=0.1, width=0.2, eps_s=1.2))


def test_cli_json_to_stdout_and_exit_codes(capsys, tmp_path):
    assert main(["design", "--dp", "238e-6", "--rhop", "2500", "--h0", "0.1", "--width", "0.2", "--json", "-"]) == 0
    content = json.loads(capsys.readouterr().out)
    q = content["quantities"]
    assert q["frequency"]["basis"] == "model" and q["frequency"]["unit"] == "Hz"
    assert q["U_mf"]["basis"] == "correlation"
    assert content["inputs"]["h0"] == 0.1
    assert main(["design", "--dp", "238e-6", "--rhop", "2500", "--h0", "-0.1", "--width", "0.2"]) == 1
    bad_map = tmp_path / "map.json"
    bad_map.write_text("{}")
    assert main(["design", "--dp", "238e-6", "--rhop", "2500", "--h0", "0.1", "--width", "0.2",
                 "--map", str(bad_map)]) == 1
    with pytest.raises(SystemExit) as stop:
        main(["design", "--dp", "238e-6"])
    assert stop.value.code == 2
    out = tmp_path / "design.json"
    assert main(["design", "--dp", "238e-6", "--rhop", "2500", "--h0", "0.1", "--width", "0.2",
                 "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "[model]" in printed and "[experiment]" in printed
    assert json.loads(out.read_text())["quantities"]["D_b"]["value"] == pytest.approx(0.02004)
