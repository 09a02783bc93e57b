"""vibroBed: the granular-temperature choice of [kinetic_theory] -- the algebraic (equilibrium)
form by default, and a transport equation that the solver really solves when asked.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from vibrobed.readers import read_internal_field
from vibrobed_cases import load
from vibrobed_cases.generator import case_files, write_case
from vibrobed_cases.params import ParamError

EXAMPLE = Path(__file__).resolve().parents[2] / "cases" / "examples" / "vibratedBed.toml"
TRANSPORT = "kinetic_theory.granular_temperature='transport'"


def _entry(text: str, key: str) -> str:
    m = re.search(rf"^\s*{re.escape(key)}\s+([^;]+);", text, re.M)
    assert m, f"{key} not found"
    return m.group(1).strip()


def test_algebraic_by_default_and_no_theta_scheme():
    f = case_files(load(EXAMPLE))
    assert _entry(f["constant/turbulenceProperties.particles"], "equilibrium") == "on"
    assert "Theta" not in f["system/fvSchemes"]


def test_transport_switches_equilibrium_off_and_adds_its_convection_scheme():
    f = case_files(load(EXAMPLE, [TRANSPORT]))
    assert _entry(f["constant/turbulenceProperties.particles"], "equilibrium") == "off"
    # the scheme the Theta equation asks for (default none: without it the solver stops)
    assert re.search(r'"div\\\(alphaRhoPhi\.\*,Theta\.\*\\\)"\s+Gauss', f["system/fvSchemes"])


def test_unknown_choice_is_refused_naming_the_key():
    with pytest.raises(ParamError, match="granular_temperature"):
        load(EXAMPLE, ["kinetic_theory.granular_temperature='pde'"])


@pytest.mark.foam
def test_transport_equation_is_solved_and_agitation_appears(tmp_path, run_foam):
    """A short vibrated run with the transport form: the solver solves for Theta and the
    granular temperature grows from its zero initial field inside the bed, finite everywhere."""
    case = tmp_path / "c"
    write_case(load(EXAMPLE, [TRANSPORT, "bed.width=0.05", "bed.height=0.1", "bed.h0=0.04",
                              "mesh.cell_size='5 mm'", "time.end_periods=0.25",
                              "time.write_periods=0.25", "run.ranks=1", "run.analyse=false",
                              "flow.U_Umf=2.0"]), case)
    run_foam("./Allrun", cwd=case, log="log.Allrun", timeout=600)
    log = (case / "log.vibratedTwoPhaseEulerFoam").read_text()
    assert "FOAM FATAL" not in log and not re.search(r"\bnan\b", log, re.I)
    assert re.search(r"^End\s*$", log, re.M)
    assert re.search(r"Solving for Theta\.particles", log)
    last = max((p for p in case.iterdir() if re.fullmatch(r"[0-9.e-]+", p.name) and p.name != "0"),
               key=lambda p: float(p.name))
    theta = np.asarray(read_internal_field(last / "Theta.particles"), dtype=float)
    alpha = np.asarray(read_internal_field(last / "alpha.particles"), dtype=float)
    bed = alpha > 0.3
    assert np.all(np.isfinite(theta)) and theta.min() >= 0.0
    assert bed.any() and theta[bed].max() > 1e-8
