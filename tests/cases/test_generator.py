"""vibroBed: the case generator writes what the scene needs, and only that.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from vibrobed_cases import load
from vibrobed_cases.generator import case_files, write_case

EXAMPLE = Path(__file__).resolve().parents[2] / "cases" / "examples" / "vibratedBed.toml"
OSC = ["inlet_oscillation.mean=1.92", "inlet_oscillation.amplitude=1.25"]


def files(*overrides: str) -> dict[str, str]:
    return case_files(load(EXAMPLE, list(overrides)))


def entry(text: str, key: str) -> str:
    m = re.search(rf"^\s*{re.escape(key)}\s+([^;]+);", text, re.M)
    assert m, f"{key} not found"
    return m.group(1).strip()


def test_vibrated_case_dictionaries():
    f = files()
    fm = f["constant/frameMotionProperties"]
    assert entry(fm, "frameMotion") == "sinusoidal"
    assert float(entry(fm, "amplitude")) == 4.5e-3 and float(entry(fm, "frequency")) == 5
    cd = f["system/controlDict"]
    assert entry(cd, "application") == "vibratedTwoPhaseEulerFoam"
    assert float(entry(cd, "minStepsPerPeriod")) == 200
    assert float(entry(cd, "maxDeltaT")) == pytest.approx(1e-3)
    assert entry(cd, "adjustTimeStep") == "yes"
    vtk = cd[cd.index("vtkWrite\n"):]
    assert entry(vtk, "fields") == "(alpha.particles)"
    assert entry(vtk, "writeControl") == "adjustableRunTime"
    assert float(entry(vtk, "writeInterval")) == pytest.approx(0.2 / 20)
    assert "bedMonitor" in cd and "libvibroBedFrictionalStressModels.so" in cd
    tp = f["constant/turbulenceProperties.particles"]
    assert entry(tp, "frictionalStressModel") == "GuoBoyce" and "GuoBoyceCoeffs" in tp
    assert float(entry(tp, "alphaMax")) == 0.63 and float(entry(tp, "alphaMinFriction")) == 0.5
    assert "solveEnergy         no" in f["system/fvSolution"]
    assert entry(f["system/decomposeParDict"], "numberOfSubdomains") == "2"
    assert "runParallel $(getApplication)" in f["Allrun"]
    assert "Gamma = 0.4527" in cd and "Wen-Yu" in cd        # resolved values in the header


def test_blockmesh_cells_and_2d_3d_patches():
    f2 = files()
    assert "(100 175 1)" in f2["system/blockMeshDict"]          # 2 mm: 0.20 x 0.35 m
    for name, text in f2.items():
        if name.startswith("0.orig/"):
            assert "frontAndBack" in text and "empty" in text, name
    f3 = files("bed.geometry='3D'", "mesh.cell_size='2.5 mm'")
    assert "(80 140 4)" in f3["system/blockMeshDict"]
    assert all("frontAndBack" not in t for n, t in f3.items() if n.startswith(("0.orig", "system")))


def test_particle_walls_no_slip_slip_or_johnson_jackson_and_the_gas_keeps_no_slip():
    def walls(text: str) -> str:
        return re.search(r"^    walls\s*\{(.*?)^    \}", text, re.M | re.S).group(1)
    assert entry(walls(files()["0.orig/U.particles"]), "type") == "noSlip"
    assert entry(walls(files("bed.particle_walls='slip'")["0.orig/U.particles"]), "type") == "slip"
    jj = files("bed.geometry='3D'", "bed.particle_walls='JohnsonJackson'", "bed.specularity=0.05")
    assert entry(walls(jj["0.orig/U.particles"]), "type") == "JohnsonJacksonParticleSlip"
    assert float(entry(walls(jj["0.orig/U.particles"]), "specularityCoefficient")) == 0.05
    assert entry(walls(jj["0.orig/U.air"]), "type") == "noSlip"
    with pytest.raises(Exception, match="particle_walls"):
        files("bed.particle_walls='sticky'")
    with pytest.raises(Exception, match="specularity"):
        files("bed.specularity=2")


def test_free_bubbling_and_oscillation_variants():
    free = files("vibration.amplitude=0")
    assert entry(free["constant/frameMotionProperties"], "frameMotion") == "none"
    assert "sinusoidalCoeffs" not in free["constant/frameMotionProperties"]
    assert "sine" not in free["0.orig/U.air"]
    assert "interstitialInletVelocity" in free["0.orig/U.air"]
    osc = files("vibration.amplitude=0", *OSC)
    u = osc["0.orig/U.air"]
    assert "uniformFixedValue" in u and entry(u, "uniformValue") == "sine"
    umf = load(EXAMPLE).resolved["Umf"]
    assert float(entry(u, "amplitude")) == pytest.approx(1.25 * umf, rel=1e-8)
    assert entry(u, "level") == f"(0 {float(entry(u, 'level').split()[1])} 0)"
    assert float(entry(u, "level").split()[1]) == pytest.approx(1.92 * umf, rel=1e-8)
    assert float(entry(u, "frequency")) == 5


def test_serial_stock_solver_and_stock_friction():
    f = files("run.ranks=1", "run.application='twoPhaseEulerFoam'",
              "friction.model='JohnsonJackson'", "friction.coefficients={}",
              "run.bed_monitor=false")
    assert "system/decomposeParDict" not in f
    assert "runParallel" not in f["Allrun"] and "runApplication $(getApplication)" in f["Allrun"]
    cd = f["system/controlDict"]
    assert "libs" not in cd.split("functions")[0] and "bedMonitor" not in cd
    assert "solveEnergy" not in f["system/fvSolution"]
    tp = f["constant/turbulenceProperties.particles"]
    assert float(entry(tp, "Fr")) == 0.05 and float(entry(tp, "alphaDeltaMin")) == 0.05


def test_friction_coefficients_override():
    tp = files("friction.coefficients={phi=30.0, muMax=50}")["constant/turbulenceProperties.particles"]
    block = tp[tp.index("GuoBoyceCoeffs"):]
    assert float(entry(block, "phi")) == 30 and float(entry(block, "muMax")) == 50


def test_recorded_parameters_and_regeneration(tmp_path):
    case = tmp_path / "case"
    write_case(load(EXAMPLE, ["vibration.frequency=6"]), case)
    rec = json.loads((case / "vibrobed-case.json").read_text())
    assert rec["parameters"]["vibration"]["frequency"] == 6
    assert rec["resolved"]["Umf_source"] == "Wen-Yu correlation"
    assert rec["resolved"]["Gamma"] == pytest.approx(4.5e-3 * (2 * 3.141592653589793 * 6) ** 2 / 9.81)
    assert os.access(case / "Allrun", os.X_OK) and os.access(case / "Allclean", os.X_OK)
    # the case's own params.toml regenerates exactly the same case
    again = case_files(load(case / "params.toml"))
    for rel, text in again.items():
        assert (case / rel).read_text() == text, rel
    # a serial regeneration drops the decomposeParDict it no longer needs
    write_case(load(case / "params.toml", ["run.ranks=1"]), case)
    assert not (case / "system" / "decomposeParDict").exists()


def test_refuses_to_overwrite_a_foreign_folder(tmp_path):
    (tmp_path / "x").mkdir()
    (tmp_path / "x" / "notes.txt").write_text("mine")
    with pytest.raises(FileExistsError):
        write_case(load(EXAMPLE), tmp_path / "x")


@pytest.mark.foam
@pytest.mark.parametrize("variant", [[], ["vibration.amplitude=0", *OSC], ["bed.geometry='3D'"]])
def test_openfoam_reads_every_dictionary(tmp_path, variant, run_foam):
    """foamDictionary parses each generated file; blockMesh + setFields make the bed."""
    case = tmp_path / "c"
    write_case(load(EXAMPLE, [*variant, "mesh.cell_size='10 mm'", "bed.thickness=0.02"]), case)
    shutil.copytree(case / "0.orig", case / "0")
    script = "; ".join(
        [f"foamDictionary -keywords {f} > /dev/null || exit 1"
         for f in ("system/controlDict", "system/fvSchemes", "system/fvSolution",
                   "constant/phaseProperties", "constant/frameMotionProperties",
                   "constant/turbulenceProperties.particles", "0/U.air", "0/alpha.particles")]
        + ["foamDictionary system/controlDict -entry writeFormat -set ascii > /dev/null",
           "blockMesh > log.blockMesh 2>&1 || exit 1", "setFields > log.setFields 2>&1 || exit 1",
           "foamDictionary -entry internalField 0/alpha.particles | head -c 20000"])
    proc = run_foam(script, cwd=case)
    values = [float(x) for x in re.findall(r"^(?:\d+(?:\.\d*)?(?:e-?\d+)?)$", proc.stdout, re.M)]
    # 20 x 35 cells, h0 = 0.1 m = 10 rows of 10 mm at alpha_init +- 0.02 (the default seed,
    # kept through setFields), the rest empty
    nz = 2 if "bed.geometry='3D'" in variant else 1
    assert values[0] == len(values) - 1 == 20 * 35 * nz      # List<scalar> size, then values
    grid = np.array(values[1:]).reshape(nz, 35, 20)
    bed, freeboard = grid[:, :10], grid[:, 10:]
    assert np.all(np.abs(bed - 0.58) <= 0.02 + 1e-6) and bed.std() > 0.005
    assert np.all(freeboard == 0)


@pytest.mark.foam
@pytest.mark.parametrize("variant", [["vibration.amplitude=0", *OSC], [*OSC],
                                     ["bed.geometry='3D'", "bed.thickness=0.02"],
                                     ["bed.geometry='3D'", "bed.thickness=0.02",
                                      "bed.particle_walls='JohnsonJackson'", "bed.specularity=0.05"]],
                         ids=["gas-oscillation", "vibration+oscillation", "thin-3D", "thin-3D-JohnsonJackson"])
def test_variants_run_a_few_steps(tmp_path, variant, run_foam):
    """The variants the tutorials do not cover start and step with the solver."""
    case = tmp_path / "c"
    write_case(load(EXAMPLE, [*variant, "bed.width=0.05", "bed.height=0.1", "bed.h0=0.04",
                              "mesh.cell_size='5 mm'", "time.end_periods=0.05", "run.ranks=1",
                              "run.analyse=false"]), case)
    run_foam("./Allrun", cwd=case, log="log.Allrun", timeout=600)
    log = (case / "log.vibratedTwoPhaseEulerFoam").read_text()
    assert "FOAM FATAL" not in log and not re.search(r"\bnan\b", log, re.I)
    assert re.search(r"^End\s*$", log, re.M)
    mon = next(p for p in (case / "postProcessing" / "bedMonitor").rglob("*.dat")
               if p.stat().st_size)
    rows = [l.split() for l in mon.read_text().splitlines() if not l.startswith("#")]
    cols = [l for l in mon.read_text().splitlines() if l.startswith("# Time")][0][1:].split()
    mass = [float(r[cols.index("Ms")]) for r in rows]
    expected = load(case / "params.toml").resolved["solids_mass"]
    assert mass[0] == pytest.approx(expected, rel=1e-3)
    assert max(abs(m / mass[0] - 1) for m in mass) < 1e-5


@pytest.mark.foam
@pytest.mark.mpi
def test_two_rank_run_ending_between_write_times_succeeds(tmp_path, run_foam):
    """A 2-rank case whose end is not a write time (nothing new to reconstruct) and that skips
    the analysis still ends with exit status 0: the run itself succeeded."""
    case = tmp_path / "c"
    write_case(load(EXAMPLE, ["bed.width=0.05", "bed.height=0.1", "bed.h0=0.04",
                              "mesh.cell_size='5 mm'", "time.end_periods=0.05",
                              "time.write_periods=1", "run.ranks=2", "run.analyse=false"]), case)
    proc = run_foam("./Allrun", cwd=case, log="log.Allrun", timeout=600)
    assert proc.returncode == 0
    log = (case / "log.vibratedTwoPhaseEulerFoam").read_text()
    assert re.search(r"^End\s*$", log, re.M)
    assert (case / "log.reconstructPar").is_file()
