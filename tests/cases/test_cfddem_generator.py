"""vibroBed: case.solver = "cfd-dem" writes a vibratedCfdDemFoam case from the same parameters.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from vibrobed_cases import ParamError, load
from vibrobed_cases.generator import case_files, write_case
from vibrobed_cases.sweep import load_sweep

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "cases" / "examples" / "vibratedBed.toml"
DEM_EXAMPLE = REPO / "cases" / "examples" / "vibratedBedCfdDem.toml"
TUTORIAL = REPO / "tutorials" / "vibratedCfdDemFoam" / "vibratedBed2D"
LATTICE_TUTORIAL = REPO / "tutorials" / "vibratedCfdDemFoam" / "latticeBed"
DEM = ["case.solver='cfd-dem'", "vibration.start=0.1"]
SMALL = ["bed.width=0.04", "bed.height=0.08", "bed.h0=0.0168", "bed.thickness=0.004"]

DEM_FILES = {"0/U", "0/p", "0/voidfraction", "constant/couplingProperties",
             "constant/transportProperties", "constant/frameMotionProperties", "constant/g",
             "system/blockMeshDict", "system/controlDict", "system/fvSchemes",
             "system/fvSolution", "system/decomposeParDict", "in.liggghts",
             "in.liggghts.restart", "Allrun", "Allclean", "params.toml", "vibrobed-case.json"}


def entry(text: str, key: str) -> str:
    m = re.search(rf"^\s*{re.escape(key)}\s+([^;\n]+);", text, re.M)
    assert m, f"{key} not found"
    return m.group(1).strip()


def liggghts(text: str, command: str) -> list[str]:
    """Arguments of the first LIGGGHTS line starting with `command`."""
    for line in text.splitlines():
        if line.startswith(command + " "):
            return line[len(command) + 1:].split()
    raise AssertionError(f"no '{command}' in the LIGGGHTS script")


def dem(*overrides: str):
    return load(EXAMPLE, [*DEM, *SMALL, *overrides])


def problems(*overrides: str) -> list[str]:
    with pytest.raises(ParamError) as err:
        load(EXAMPLE, list(overrides))
    return err.value.problems


# --------------------------------------------------------------------- files
def test_dem_case_has_dem_files_and_no_tfm_files():
    f = case_files(dem())
    assert set(f) == DEM_FILES
    tfm = case_files(load(EXAMPLE))
    assert not any(n.startswith("0/") or "liggghts" in n or "coupling" in n for n in tfm)
    assert "0.orig/alpha.particles" in tfm and "constant/phaseProperties" in tfm
    cd = f["system/controlDict"]
    assert entry(cd, "application") == "vibratedCfdDemFoam"
    assert "libvibroBedFrictionalStressModels" not in cd
    # the bed monitor reads the solids fraction as 1 - voidfraction and the kinematic p
    mon = cd[cd.index("    bedMonitor\n"):]
    assert entry(mon, "alpha") == "voidfraction" and entry(mon, "alphaIsGasFraction") == "true"
    assert float(entry(mon, "rhoInf")) == pytest.approx(1.2)
    assert float(entry(mon, "rhoValue")) == pytest.approx(2500.0)
    assert "bedMonitor" not in case_files(dem("run.bed_monitor=false"))["system/controlDict"]
    vtk = cd[cd.index("vtkWrite\n"):]
    assert entry(vtk, "fields") == "(voidfraction)"
    assert float(entry(vtk, "writeInterval")) == pytest.approx(0.2 / 20)
    assert "setFields" not in f["Allrun"] and "runParallel $(getApplication)" in f["Allrun"]
    assert "--field voidfraction --field-is-gas-fraction" in f["Allrun"]
    # the one frameMotion dictionary both sides read, as for the two-fluid model (the
    # header's title names each case's own overrides, so it is left out of the comparison)
    def body(text: str) -> list[str]:
        return [ln for ln in text.splitlines() if "vibroBed case file" not in ln]
    assert body(f["constant/frameMotionProperties"]) == body(case_files(
        load(EXAMPLE, ["vibration.start=0.1", *SMALL]))["constant/frameMotionProperties"])
    serial = case_files(dem("run.ranks=1"))
    assert "system/decomposeParDict" not in serial and "runParallel" not in serial["Allrun"]


def test_dem_section_is_dropped_from_a_two_fluid_case():
    params = load(EXAMPLE, ["dem.coarse_graining=2"])
    assert "dem" not in params.values and "dem" not in params.resolved
    assert any(w.startswith("dem: ignored") for w in params.warnings)
    assert "\n[dem]\n" not in case_files(params)["params.toml"]


def test_gas_side_and_coupling_entries():
    params = dem("flow.U_Umf=1.39")
    r, f = params.resolved, case_files(params)
    u = f["0/U"]
    assert entry(u[u.index("inlet"):], "type") == "fixedValue"
    assert float(entry(u, "value").split()[2]) == pytest.approx(r["U"], rel=1e-9)
    assert r["U"] == pytest.approx(1.39 * r["Umf"])
    assert "fixedValue" in f["0/voidfraction"].split("inlet")[1].split("}")[0]
    tp = f["constant/transportProperties"]
    assert float(entry(tp, "nu").split()[-1]) == pytest.approx(1.8e-5 / 1.2)
    cp = f["constant/couplingProperties"]
    assert entry(cp, "couplingInterval") == "50" and entry(cp, "voidFractionModel") == "divided"
    assert entry(cp, "dragModel") == "GidaspowErgunWenYu"
    assert float(entry(cp, "coarseGrainingFactor")) == 4
    assert float(entry(cp, "particleDumpInterval")) == pytest.approx(0.2 / 8)
    other = case_files(dem("dem.void_fraction='centre'", "dem.drag='Beetstra'",
                           "dem.dumps_per_period=0"))["constant/couplingProperties"]
    assert entry(other, "voidFractionModel") == "centre" and "dividedCoeffs" not in other
    assert entry(other, "dragModel") == "Beetstra" and float(entry(other, "particleDumpInterval")) == 0


def test_oscillating_inlet_in_a_dem_case():
    params = dem("vibration.amplitude=0", "inlet_oscillation.mean=1.92",
                 "inlet_oscillation.amplitude=1.25")
    u = case_files(params)["0/U"]
    assert entry(u, "uniformValue") == "sine"
    assert float(entry(u, "amplitude")) == pytest.approx(1.25 * params.resolved["Umf"])
    assert params.resolved["variant"] == "gas oscillation"


# ------------------------------------------------------------ resolved values
def test_parcels_lattice_and_time_steps_are_resolved():
    params = dem("dem.coarse_graining=4", "dem.lattice_spacing=1.02", "dem.rayleigh_fraction=0.2")
    r, d = params.resolved, params.resolved["dem"]
    d_parcel = 4 * 238e-6
    assert d["d_parcel"] == pytest.approx(d_parcel) and d["particles_per_parcel"] == 64
    a = 1.02 * d_parcel
    nx, nz = math.floor(0.04 / a), math.floor(0.004 / a)
    assert d["lattice_counts"][0] == nx == 41 and d["lattice_counts"][2] == nz == 4
    v_parcel = math.pi / 6 * d_parcel**3
    target = 0.58 * 0.04 * 0.0168 * 0.004 / v_parcel
    # whole layers: within half a layer of the solids asked for
    assert abs(d["n_parcels"] - target) <= nx * nz / 2
    assert d["n_parcels"] == math.prod(d["lattice_counts"])
    assert r["solids_mass"] == pytest.approx(d["n_parcels"] * v_parcel * 2500)
    # Rayleigh time of a parcel (glass, E = 5 MPa, nu = 0.3)
    shear = 5e6 / (2 * 1.3)
    t_r = math.pi * d_parcel / 2 * math.sqrt(2500 / shear) / (0.1631 * 0.3 + 0.8766)
    assert d["rayleigh_time"] == pytest.approx(t_r, rel=1e-12)
    # the DEM step: within the fraction, and a whole number of CFD steps per frame
    assert d["dt"] <= 0.2 * t_r
    frame = r["frame_interval"]
    assert d["cfd_dt"] == pytest.approx(50 * d["dt"], rel=1e-12)
    assert d["steps_per_frame"] * d["cfd_dt"] == pytest.approx(frame, rel=1e-12)
    # ... and the largest such step: one step fewer per frame would break the limit
    assert frame / (d["steps_per_frame"] - 1) > 50 * 0.2 * t_r
    f = case_files(params)
    script = f["in.liggghts"]
    assert float(liggghts(script, "timestep")[0]) == pytest.approx(d["dt"], rel=1e-9)
    assert float(liggghts(script, "lattice")[1]) == pytest.approx(a, rel=1e-9)
    assert liggghts(script, "set")[-4:] == ["diameter", f"{d_parcel:g}", "density", "2500"]
    assert liggghts(script, "fix cfd")[-3:] == ["couple_every", "50", "mpi"]
    assert "create_atoms" not in f["in.liggghts.restart"]
    assert "read_restart ${vibroBed_restartFile}" in f["in.liggghts.restart"]
    rec = json.loads(f["vibrobed-case.json"])
    assert rec["resolved"]["dem"]["n_parcels"] == d["n_parcels"]
    assert rec["parameters"]["dem"]["coarse_graining"] == 4


def test_min_steps_per_period_limits_the_cfd_step():
    d = dem("time.min_steps_per_period=1000").resolved["dem"]
    assert d["cfd_dt"] <= 0.2 / 1000 * (1 + 1e-12)
    assert d["steps_per_frame"] * d["cfd_dt"] == pytest.approx(0.2 / 20, rel=1e-12)


def test_thickness_in_parcels_and_3d_cells():
    params = dem("dem.thickness_parcels=8", "bed.geometry='3D'", "mesh.cell_size='2 mm'")
    r = params.resolved
    assert r["thickness"] == pytest.approx(8 * 4 * 238e-6)
    assert r["cells"][2] == round(r["thickness"] / 2e-3) == 4
    bm = case_files(params)["system/blockMeshDict"]
    assert f"(0 0 {r['thickness']:.10g})" in bm and "empty" not in bm


@pytest.mark.parametrize("overrides, key, words", [
    (["dem.poisson=0.5"], "dem.poisson", "< 0.5"),
    (["dem.drag='Stokes'"], "dem.drag", "must be one of"),
    (["dem.youngs=1e7"], "dem.youngs", "unknown key (did you mean 'youngs_modulus'?)"),
    (["dem.coupling_interval=0"], "dem.coupling_interval", ">= 1"),
    (["dem.coarse_graining=0.5"], "dem.coarse_graining", ">= 1"),
    (["dem.rayleigh_fraction=0.8"], "dem.rayleigh_fraction", "<= 0.5"),
    (["dem.void_fraction='smooth'"], "dem.void_fraction", "divided, centre"),
    (["mesh.cell_size='0.5 mm'"], "mesh.cell_size", "smaller than a parcel"),
    (["bed.thickness=0.0005"], "bed.thickness", "thinner than one lattice layer"),
    (["dem.thickness_parcels=1"], "dem.thickness_parcels", "thinner than one lattice layer"),
    (["bed.h0=0.075", "particles.alpha_init=0.6", "mesh.cell_size='2 mm'"], "bed.h0",
     "does not fit below bed.height"),
    (["vibration.start=0.05"], "vibration.start", "before the inserted bed has settled"),
])
def test_bad_dem_parameters_name_the_key(overrides, key, words):
    found = problems(*DEM, *SMALL, *overrides)
    assert any(p.startswith(key + ":") and words in p for p in found), found


def test_a_settled_start_or_no_settling_is_accepted():
    assert dem("vibration.start=0.0", "dem.settling_time=0").resolved["frameMotion"] == "sinusoidal"
    assert dem("vibration.amplitude=0", "vibration.start=0").resolved["frameMotion"] == "none"


# ----------------------------------------------------- regeneration, Fig. 4B
def test_dem_case_regenerates_from_its_params(tmp_path):
    case = tmp_path / "c"
    write_case(dem("dem.coarse_graining=5"), case)
    again = case_files(load(case / "params.toml"))
    assert set(again) == {p.relative_to(case).as_posix() for p in case.rglob("*") if p.is_file()}
    for rel, text in again.items():
        assert (case / rel).read_text() == text, rel
    # switching the same folder to the two-fluid model removes every DEM file
    write_case(load(case / "params.toml", ["case.solver='tfm'"]), case)
    assert not (case / "in.liggghts").exists() and not (case / "0" / "voidfraction").exists()
    assert (case / "0.orig" / "alpha.particles").exists()


def assert_regenerates_without_difference(tutorial: Path) -> dict[str, str]:
    """The committed tutorial is exactly what its params.toml generates; returns the files."""
    files = case_files(load(tutorial / "params.toml"))
    for rel, text in files.items():
        assert (tutorial / rel).exists(), f"{rel} missing"
        assert (tutorial / rel).read_text() == text, f"{rel} differs from the template"
    for sub in ("0", "constant", "system"):
        for path in (tutorial / sub).rglob("*"):
            if path.is_file():
                assert path.relative_to(tutorial).as_posix() in files, f"stray file {path}"
    return files


def test_cfddem_tutorial_regenerates_without_difference():
    assert_regenerates_without_difference(TUTORIAL)
    params = load(TUTORIAL / "params.toml")
    # the scene of the hand-made tutorial it replaces: 3444 parcels of 0.952 mm, 1e-5 s DEM
    # steps, 50 per CFD step, 5 Hz, 8 mm from 0.1 s, frames every T/8; U = 1.39 x the Umf
    # measured for these parcels in vibratedCfdDemFoam (vibrobed-case umf), not a correlation
    r, d = params.resolved, params.resolved["dem"]
    assert d["n_parcels"] == 3444 and d["d_parcel"] == pytest.approx(0.952e-3)
    assert d["dt"] == pytest.approx(1e-5, rel=1e-12) and d["cfd_dt"] == pytest.approx(5e-4)
    assert r["frame_interval"] == pytest.approx(0.025) and r["period"] == pytest.approx(0.2)
    assert r["Gamma"] == pytest.approx(0.805, abs=1e-3) and r["cells"] == [10, 20, 1]
    assert r["Umf"] == pytest.approx(0.1117) and r["Umf_source"] == "measured value"
    assert r["U_Umf"] == 1.39


def test_lattice_tutorial_is_the_papers_bed():
    files = assert_regenerates_without_difference(LATTICE_TUTORIAL)
    r = load(LATTICE_TUTORIAL / "params.toml").resolved
    d = r["dem"]
    # the paper's bed width and depth with the small tutorial's parcels and walls
    assert r["cells"] == [50, 62, 1] and d["n_parcels"] == 102500
    assert d["d_parcel"] == pytest.approx(0.952e-3) and d["dt"] == pytest.approx(1e-5, rel=1e-12)
    assert r["Umf"] == pytest.approx(0.1117) and r["U_Umf"] == 1.39
    assert r["Gamma"] == pytest.approx(0.805, abs=1e-3) and r["period"] == pytest.approx(0.2)
    # the walls' friction (type 2) that keeps the bed from sloshing at f/2
    friction = liggghts(files["in.liggghts"], "fix m4 all property/global coefficientFriction")
    assert friction[1:] == ["2", "0.5", "0.5", "0.5", "0.5"]
    # the analysis correlates only after the lattice has locked in, with 0.7 voids
    allrun = files["Allrun"]
    assert "-v s=6.5" in allrun and "--threshold 0.7" in allrun
    assert "VIBROBED_END_PERIODS:-12" in allrun


def test_the_four_fig4b_cases_as_cfd_dem():
    sweep = load_sweep(REPO / "cases" / "examples" / "sweep-fig4b.toml", DEM)
    variants = [c.params.resolved["variant"] for c in sweep.cases]
    assert variants == ["free bubbling", "vibration", "gas oscillation",
                        "vibration + gas oscillation"]
    for c in sweep.cases:
        f = case_files(c.params)
        assert "in.liggghts" in f and "0.orig/U.air" not in f
        assert ("sine" in f["0/U"]) == (c.params.resolved["inlet_oscillation"] is not None)
        fm = entry(f["constant/frameMotionProperties"], "frameMotion")
        assert fm == ("sinusoidal" if c.params.values["vibration"]["amplitude"] > 0 else "none")


def test_dem_example_file_is_valid():
    params = load(DEM_EXAMPLE)
    assert params.values["case"]["solver"] == "cfd-dem" and "dem" in params.resolved
