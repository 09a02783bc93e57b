"""Generator: seeded perturbation of the initial bed and inlet, and the numerics switches."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from vibrobed_cases import generator, params, perturbation

DEM_EXAMPLE = Path(__file__).resolve().parents[2] / "cases" / "examples" / "vibratedBedCfdDem.toml"

BASE = {
    "case": {"title": "perturbation test"},
    "flow": {"U_Umf": 1.4, "Umf": 0.0448},
    "mesh": {"cell_size": "8 mm"},
    "run": {"ranks": 1, "analyse": False},
}


def _case(**sections):
    raw = {**BASE, **sections}
    return params.from_raw(raw)


def _list(text: str, kind: str) -> np.ndarray:
    body = re.search(rf"nonuniform List<{kind}>\s*(\d+)\s*\((.*?)\n\s*\);", text, re.S)
    assert body, f"no nonuniform List<{kind}> in the file"
    numbers = np.array([float(x) for x in re.findall(r"[-+0-9.eE]+", body.group(2))])
    return numbers if kind == "scalar" else numbers.reshape(-1, 3)


def test_default_two_fluid_case_is_the_one_that_bubbles_at_the_papers_gas_flow():
    # left out, the numerics and the seed are those on which the bed bubbles at 1.4 U_mf:
    # momentum on faces, the relative-velocity limit where both phases are, a seeded bed
    files = generator.case_files(_case())
    assert re.search(r"faceMomentum\s+yes;", files["system/fvSolution"])
    assert re.search(r"UrCourantMinAlpha\s+0.01;", files["system/controlDict"])
    alpha = _list(files["0.orig/alpha.particles"], "scalar")
    bed = alpha[alpha > 0]
    assert np.abs(bed - 0.58).max() <= 0.02 + 1e-6 and bed.std() > 0.005
    assert "boxToCell" not in files["system/setFieldsDict"]
    assert "nonuniform" not in files["0.orig/U.air"]      # the inlet stays uniform


def test_default_mesh_is_two_millimetres():
    case = params.from_raw({"case": {"title": "defaults"}})
    assert params.cell_size(case.values["mesh"]["cell_size"], case.values["particles"]["d_p"]) \
        == pytest.approx(0.002)
    assert case.resolved["cells"][:2] == [100, 175]


def test_upstream_formulation_and_a_uniform_bed_on_request():
    files = generator.case_files(_case(numerics={"face_momentum": False, "ur_courant_min_alpha": 0},
                                       perturbation={"alpha_amplitude": 0}))
    assert "nonuniform" not in files["0.orig/alpha.particles"]
    assert "nonuniform" not in files["0.orig/U.air"]
    assert "boxToCell" in files["system/setFieldsDict"]
    assert "faceMomentum" not in files["system/fvSolution"]
    assert "UrCourantMinAlpha" not in files["system/controlDict"]


def test_cfd_dem_takes_no_seeded_bed_and_no_two_fluid_numerics_by_default():
    case = params.load(DEM_EXAMPLE)
    assert case.values["perturbation"]["alpha_amplitude"] == 0.0
    assert "numerics" not in case.values
    assert not any(w.startswith("numerics") for w in case.warnings)
    # written in the file, the two-fluid numerics are dropped with a warning
    told = params.load(DEM_EXAMPLE, ["numerics.face_momentum=true"])
    assert "numerics" not in told.values
    assert any(w.startswith("numerics: ignored") for w in told.warnings)


def test_seeded_bed_fills_the_setfields_rows_with_noise_of_the_amplitude():
    case = _case(perturbation={"alpha_amplitude": 0.02, "seed": 7})
    files = generator.case_files(case)
    alpha = _list(files["0.orig/alpha.particles"], "scalar")
    nx, ny, nz = case.resolved["cells"]
    assert alpha.size == nx * ny * nz
    rows = round(case.resolved["bed_height_mesh"] / (case.values["bed"]["height"] / ny))
    grid = alpha.reshape(nz, ny, nx)
    assert np.all(grid[:, :rows] > 0) and np.all(grid[:, rows:] == 0)  # the same rows setFields fills
    bed = grid[:, :rows]
    assert np.abs(bed - 0.58).max() <= 0.02 + 1e-6
    assert bed.std() == pytest.approx(0.02 / np.sqrt(3), rel=0.15)  # uniform noise on [-a, a]
    assert abs(bed.mean() - 0.58) < 3 * 0.02 / np.sqrt(3 * bed.size)
    # the bed written cell by cell must not be overwritten by setFields
    assert "boxToCell" not in files["system/setFieldsDict"]
    assert "defaultFieldValues ();" in files["system/setFieldsDict"]


def test_seed_reproduces_and_changes_the_case():
    one = generator.case_files(_case(perturbation={"alpha_amplitude": 0.02, "seed": 1}))
    again = generator.case_files(_case(perturbation={"alpha_amplitude": 0.02, "seed": 1}))
    other = generator.case_files(_case(perturbation={"alpha_amplitude": 0.02, "seed": 2}))
    assert one["0.orig/alpha.particles"] == again["0.orig/alpha.particles"]
    assert one["0.orig/alpha.particles"] != other["0.orig/alpha.particles"]


def test_inlet_keeps_its_mean_and_amplitude():
    case = _case(perturbation={"inlet_amplitude": 0.1, "seed": 3})
    files = generator.case_files(case)
    inlet = _list(files["0.orig/U.air"], "vector")
    nx, _, nz = case.resolved["cells"]
    assert inlet.shape == (nx * nz, 3)
    assert np.all(inlet[:, [0, 2]] == 0)
    assert inlet[:, 1].mean() == pytest.approx(case.resolved["U"], rel=1e-5)
    ratio = inlet[:, 1] / case.resolved["U"]
    assert ratio.min() > 0.85 and ratio.max() < 1.15 and ratio.std() > 0.03
    # the inlet stream is independent of the bed stream: adding bed noise leaves the inlet alone
    both = generator.case_files(_case(perturbation={"inlet_amplitude": 0.1, "alpha_amplitude": 0.02,
                                                     "seed": 3}))
    assert both["0.orig/U.air"] == files["0.orig/U.air"]


def test_numerics_switches_reach_the_dictionaries():
    files = generator.case_files(_case(numerics={"face_momentum": True, "ur_courant_min_alpha": 1e-3}))
    assert re.search(r"faceMomentum\s+yes;", files["system/fvSolution"])
    assert re.search(r"UrCourantMinAlpha\s+0.001;", files["system/controlDict"])


@pytest.mark.parametrize("section,key,value", [
    ("perturbation", "alpha_amplitude", 0.5),
    ("perturbation", "inlet_amplitude", -0.1),
    ("numerics", "ur_courant_min_alpha", 0.7),
])
def test_out_of_range_values_are_refused_naming_the_key(section, key, value):
    with pytest.raises(params.ParamError, match=f"{section}.{key}"):
        _case(**{section: {key: value}})


def test_cfd_dem_inlet_takes_the_seeded_noise_with_its_mean():
    case = params.load(DEM_EXAMPLE, ["perturbation.inlet_amplitude=0.2", "perturbation.seed=4"])
    files = generator.case_files(case)
    inlet = _list(files["0/U"], "vector")
    nx, _, nz = case.resolved["cells"]
    assert inlet.shape == (nx * nz, 3) and np.all(inlet[:, [0, 2]] == 0)
    assert inlet[:, 1].mean() == pytest.approx(case.resolved["U"], rel=1e-5)
    ratio = inlet[:, 1] / case.resolved["U"]
    assert ratio.min() > 0.7 and ratio.max() < 1.3 and ratio.std() > 0.05
    # the same faces and weights as a two-fluid case of the same mesh and seed
    weights = perturbation.inlet_weights(case.values, case.resolved)
    assert np.allclose(ratio, weights, rtol=1e-5)
    uniform = generator.case_files(params.load(DEM_EXAMPLE))
    assert "nonuniform" not in uniform["0/U"]


def test_cfd_dem_refuses_an_initial_bed_perturbation_naming_the_key():
    with pytest.raises(params.ParamError, match="perturbation.alpha_amplitude"):
        params.load(DEM_EXAMPLE, ["perturbation.alpha_amplitude=0.02"])


@pytest.mark.parametrize("example", [None, DEM_EXAMPLE])
def test_an_oscillating_inlet_refuses_the_inlet_noise_naming_the_key(example):
    sections = {"inlet_oscillation": {"mean": 1.92, "amplitude": 1.25},
                "perturbation": {"inlet_amplitude": 0.1}}
    with pytest.raises(params.ParamError, match="perturbation.inlet_amplitude"):
        if example is None:
            _case(**sections)
        else:
            params.load(example, ["inlet_oscillation.mean=1.92", "inlet_oscillation.amplitude=1.25",
                                  "perturbation.inlet_amplitude=0.1"])
    # either alone is a valid case, and so is a steady inlet at the mean (amplitude 0) with noise
    _case(inlet_oscillation=sections["inlet_oscillation"])
    _case(perturbation=sections["perturbation"])
    steady = _case(inlet_oscillation={"mean": 1.92, "amplitude": 0.0},
                   perturbation=sections["perturbation"])
    inlet = _list(generator.case_files(steady)["0.orig/U.air"], "vector")
    assert inlet[:, 1].mean() == pytest.approx(steady.resolved["U"], rel=1e-5)
    assert steady.resolved["U"] == pytest.approx(1.92 * steady.resolved["Umf"])
