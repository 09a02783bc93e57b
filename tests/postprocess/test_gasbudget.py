"""vibroBed tests: the emulsion's packing and the bubbles' share of the excess gas (vibrobed.gasbudget).

License: GPL-3.0-or-later
"""

import json

import numpy as np
import pytest

from synthetic import bed_frame
from vibrobed import cli
from vibrobed.errors import VibrobedError
from vibrobed.frames import GREY_LEVEL, Frame, PixelGrid
from vibrobed.gasbudget import BedProperties, PhaseFractions, emulsion_flow, gas_budget
from vibrobed.theory import ergun_pressure_gradient

# the slab's bed: 238 um glass in air, U_mf 0.05243 m/s measured at a packing of 0.606
BED = BedProperties(d_p=238e-6, rho_p=2500.0, rho_g=1.2, mu_g=1.8e-5, U=0.0718, U_mf=0.05243, alpha_mf=0.606)
GRID = PixelGrid(0.0, 0.2, 0.0, 0.1, 1e-3)


def _weight_bearing_flow(alpha: float) -> float:
    """U at which Ergun's pressure gradient equals the buoyant weight of a bed at ``alpha`` (bisection)."""
    weight = alpha * (BED.rho_p - BED.rho_g) * 9.81
    lo, hi = 1e-6, 1.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if ergun_pressure_gradient(mid, BED.d_p, 1 - alpha, BED.rho_g, BED.mu_g) < weight:
            lo = mid
        else:
            hi = mid
    return mid


def test_emulsion_flow_is_u_mf_at_the_packing_of_u_mf_and_grows_as_the_emulsion_expands():
    assert emulsion_flow(BED.alpha_mf, BED) == pytest.approx(BED.U_mf, rel=1e-12)
    ratio = _weight_bearing_flow(0.585) / _weight_bearing_flow(0.606)
    assert emulsion_flow(0.585, BED) == pytest.approx(ratio * BED.U_mf, rel=1e-6)
    assert 1.15 < ratio < 1.25                       # 2 % of packing: a fifth more gas
    assert emulsion_flow(0.62, BED) < BED.U_mf


def test_a_two_phase_bed_sends_all_the_excess_into_bubbles_and_an_expanded_one_none():
    at_mf = gas_budget({"emulsion_alpha": {"mean": 0.606}, "bubble_fraction": {"mean": 0.05}}, BED, u_b=0.33)
    assert at_mf.bubble_share == pytest.approx(1.0)
    assert at_mf.visible_bubble_flow == pytest.approx(0.05 * 0.33)
    assert at_mf.visible_share == pytest.approx(0.05 * 0.33 / (BED.U - BED.U_mf))
    # the packing at which the emulsion passes all of U: nothing left for bubbles
    alphas = np.linspace(0.55, 0.606, 2000)
    expanded = alphas[np.argmin([abs(emulsion_flow(a, BED) - BED.U) for a in alphas])]
    budget = gas_budget({"emulsion_alpha": {"mean": float(expanded)}, "bubble_fraction": {"mean": None}}, BED)
    assert budget.bubble_share == pytest.approx(0.0, abs=0.01)
    assert budget.visible_bubble_flow is None


def test_no_excess_gas_or_no_emulsion_is_an_error():
    with pytest.raises(VibrobedError, match="not above U_mf"):
        gas_budget({"emulsion_alpha": {"mean": 0.6}}, BedProperties(**{**BED.__dict__, "U": 0.05}))
    with pytest.raises(VibrobedError, match="no emulsion"):
        gas_budget({"emulsion_alpha": {"mean": None}}, BED)
    with pytest.raises(VibrobedError, match="alpha_mf"):
        emulsion_flow(0.6, BedProperties(**{**BED.__dict__, "alpha_mf": 1.2}))


def test_phase_fractions_of_a_bed_with_bubbles_and_grey_rims():
    # bubbles of 20 mm with a 2 mm grey rim (gas fraction 0.6: neither emulsion nor bubble)
    centres = np.array([[0.05, 0.05], [0.15, 0.05]])
    rims = bed_frame(GRID, centres, 0.024, 0.0, bed_height=1.0, bed_alpha=0.6)
    rims.data[rims.data == 0.0] = 0.4
    holes = bed_frame(GRID, centres, 0.020, 0.0, bed_height=1.0, bed_alpha=0.6)
    data = np.minimum(rims.data, holes.data)
    phases = PhaseFractions(spin_up=0.5)
    for t in (0.0, 0.6, 0.7):                      # the first is in the spin-up
        phases.push(Frame(data.copy(), t, GRID))
    phases.push(Frame(data.copy(), 0.8, GRID, quantity=GREY_LEVEL))   # a camera frame: not a solids fraction
    summary = phases.summary()
    assert summary["emulsion_alpha"]["count"] == 2
    assert summary["emulsion_alpha"]["mean"] == pytest.approx(0.6)
    area = 2 * np.pi * 0.010**2 / (0.2 * 0.1)
    assert summary["bubble_fraction"]["mean"] == pytest.approx(area, rel=0.05)
    rim = 2 * np.pi * (0.012**2 - 0.010**2) / (0.2 * 0.1)
    assert summary["grey_fraction"]["mean"] == pytest.approx(rim, rel=0.1)


def _case(tmp_path, phases=True):
    case = tmp_path / "case"
    (case / "analysis").mkdir(parents=True)
    (case / "params.toml").write_text(
        "[particles]\nd_p = 0.000238\nrho_p = 2500.0\n[gas]\nrho_g = 1.2\nmu_g = 1.8e-05\n[flow]\nsphericity = 1.0\n")
    (case / "vibrobed-case.json").write_text(json.dumps({"resolved": {"U": 0.0718, "Umf": 0.05243}}))
    summary = {"bubbles": {"u_b": {"mean": 0.33}}}
    if phases:
        summary["phases"] = {"emulsion_alpha": {"mean": 0.595, "count": 250}, "bubble_fraction": {"mean": 0.02}}
    (case / "analysis" / "summary.json").write_text(json.dumps(summary))
    return case


def test_command_prints_and_writes_the_budget_of_an_analysed_case(tmp_path, capsys):
    case = _case(tmp_path)
    assert cli.main(["gas-budget", str(case), "--alpha-mf", "0.606", "--json", str(tmp_path / "b.json")]) == 0
    out = capsys.readouterr().out
    written = json.loads((tmp_path / "b.json").read_text())
    expected = (0.0718 - emulsion_flow(0.595, BED)) / (0.0718 - 0.05243)
    assert written["bubble_share"] == pytest.approx(expected)
    assert f"left for the bubbles: {expected:.2f} of the excess" in out
    assert written["visible_bubble_flow"] == pytest.approx(0.02 * 0.33)


def test_command_on_an_old_analysis_says_to_analyse_again(tmp_path, capsys):
    case = _case(tmp_path, phases=False)
    assert cli.main(["gas-budget", str(case), "--alpha-mf", "0.606"]) != 0
    assert "analyse the run again" in capsys.readouterr().err
