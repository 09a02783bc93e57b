"""vibroBed: tests of ``vibrobed-case umf`` (Umf measured in the solver).

The fit on synthetic pressure-drop curves (exact, noisy, never fluidized),
the velocity ladder, the generated column, and one real ladder of
vibratedTwoPhaseEulerFoam runs whose Umf is compared with the Ergun equation.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import csv
import json
import math
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from vibrobed import theory
from vibrobed_cases import load
from vibrobed_cases.umf import (DEFAULT_LADDER, UmfError, application, column, fit_umf,
                                make_runs, parse_velocities, _column_files)

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "cases" / "examples" / "vibratedBed.toml"
DEM_EXAMPLE = REPO / "cases" / "examples" / "vibratedBedCfdDem.toml"
TUTORIAL = REPO / "tutorials" / "vibratedTwoPhaseEulerFoam" / "vibratedBed2D" / "params.toml"

D_P, RHO_P, RHO_G, MU_G = 238e-6, 2500.0, 1.2, 1.8e-5


def _ergun_curve(u: np.ndarray, eps: float, h: float) -> np.ndarray:
    return h * (150 * (1 - eps) ** 2 * MU_G * u / (eps**3 * D_P**2)
                + 1.75 * (1 - eps) * RHO_G * u**2 / (eps**3 * D_P))


def _bed(eps: float = 0.42, h: float = 0.06) -> tuple[float, float]:
    """Bed weight per area and the Ergun Umf of a packed bed of voidage eps."""
    weight = (RHO_P - RHO_G) * (1 - eps) * theory.GRAVITY * h
    return weight, theory.ergun_umf(D_P, RHO_P, RHO_G, MU_G, eps)


# ---------------------------------------------------------------------------
# the fit
# ---------------------------------------------------------------------------
def test_fit_recovers_a_known_umf_exactly():
    weight, umf = _bed()
    u = np.array([0.2, 0.4, 0.6, 0.8, 0.9, 1.2, 1.5, 2.0]) * umf
    dp = np.minimum(_ergun_curve(u, 0.42, 0.06), weight)
    fit = fit_umf(u, dp, weight)
    assert fit.umf == pytest.approx(umf, rel=1e-6)
    assert fit.packed == [0, 1, 2, 3, 4] and fit.plateau == [5, 6, 7]
    assert fit.plateau_ratio == pytest.approx(1.0) and not fit.warnings
    # the linear branch through the origin misses the small inertial term only
    lin = fit_umf(u, dp, weight, branch="linear")
    assert lin.b == 0 and lin.umf == pytest.approx(umf, rel=0.03) and lin.umf > umf


def test_fit_of_noisy_data_in_any_order():
    weight, umf = _bed(0.40, 0.10)
    rng = np.random.default_rng(7)
    u = np.array([0.25, 0.5, 0.7, 0.85, 1.1, 1.3, 1.6, 1.9]) * umf
    dp = np.minimum(_ergun_curve(u, 0.40, 0.10), weight) * (1 + 0.02 * rng.standard_normal(8))
    order = rng.permutation(8)
    fit = fit_umf(u[order], dp[order], weight)
    assert fit.umf == pytest.approx(umf, rel=0.04)
    assert sorted(u[order][fit.plateau]) == pytest.approx(sorted(u[4:]))
    assert fit.plateau_ratio == pytest.approx(1.0, abs=0.03)


def test_plateau_below_the_bed_weight_is_reported():
    # a bed of which 7 % of the weight rests on the distributor once fluidized
    weight, umf = _bed()
    u = np.array([0.2, 0.5, 0.8, 1.0, 1.3, 1.6]) * umf
    dp = np.minimum(_ergun_curve(u, 0.42, 0.06), 0.93 * weight)
    fit = fit_umf(u, dp, weight)
    assert fit.umf == pytest.approx(umf, rel=1e-6)
    assert fit.plateau_ratio == pytest.approx(0.93)
    assert fit.umf_plateau == pytest.approx(fit.invert(0.93 * weight)) and fit.umf_plateau < umf
    assert any("0.930 x the bed weight" in w for w in fit.warnings)


def test_a_bed_that_never_fluidizes_is_rejected():
    weight, umf = _bed()
    u = np.array([0.2, 0.4, 0.6, 0.75]) * umf
    dp = _ergun_curve(u, 0.42, 0.06)            # packed all the way: dp < 0.8 weight
    with pytest.raises(UmfError, match="never fluidized.*add higher velocities"):
        fit_umf(u, dp, weight)
    # close to the weight but still on the packed branch: no plateau either
    u = np.array([0.3, 0.5, 0.7, 0.9]) * umf
    with pytest.raises(UmfError, match="still follows the packed-bed branch"):
        fit_umf(u, _ergun_curve(u, 0.42, 0.06), weight)


def test_a_plateau_held_low_by_the_walls_names_the_tolerance_that_accepts_it():
    # a narrow column whose walls carry 18 % of the fluidized bed: the default
    # tolerance (15 %) refuses it, and the error says why and what accepts it
    weight, umf = _bed()
    u = np.array([0.3, 0.6, 1.2, 1.5, 1.8]) * umf
    dp = np.minimum(_ergun_curve(u, 0.42, 0.06), 0.82 * weight)
    with pytest.raises(UmfError, match=r"carry 0\.820 x the bed weight.*below the 0\.85.*"
                                       r"--plateau-tolerance 0\.19") as refused:
        fit_umf(u, dp, weight)
    assert "still follows" not in str(refused.value)
    fit = fit_umf(u, dp, weight, plateau_tolerance=0.19)
    assert fit.umf == pytest.approx(umf, rel=1e-6)
    assert fit.plateau == [2, 3, 4] and fit.plateau_ratio == pytest.approx(0.82)
    with pytest.raises(UmfError, match="must be in \\(0, 1\\)"):
        fit_umf(u, dp, weight, plateau_tolerance=1.2)


def test_too_few_packed_runs_are_rejected():
    weight, umf = _bed()
    u = np.array([1.2, 1.5]) * umf
    with pytest.raises(UmfError, match="at least 3"):
        fit_umf(u, np.full(2, weight), weight)
    with pytest.raises(UmfError, match="weight per area must be > 0"):
        fit_umf(u, np.full(2, 1.0), 0.0)


# ---------------------------------------------------------------------------
# velocities and the column
# ---------------------------------------------------------------------------
def test_velocities_in_umf_units_or_metres_per_second():
    assert parse_velocities("0.5, 1, 2", 0.04, 0.06) == pytest.approx([0.02, 0.04, 0.08])
    assert parse_velocities("0.05,0.01 m/s", 0.04, 0.06) == pytest.approx([0.01, 0.05])
    assert parse_velocities(None, 0.04, 0.06) == pytest.approx(
        [x * 0.06 for x in DEFAULT_LADDER], abs=1e-6)
    for bad in ("fast", "0.5,-1", ""):
        with pytest.raises(UmfError, match="--velocities"):
            parse_velocities(bad, 0.04, 0.06)


def test_column_is_the_same_bed_narrow_and_still(tmp_path):
    base = load(TUTORIAL)
    col = column(TUTORIAL, ["flow.U_Umf=2"], cells_wide=6, duration=3.0)
    runs = make_runs(col, [0.02, 0.05], tmp_path)
    v, r = runs[0].params.values, runs[0].params.resolved
    for section in ("particles", "gas", "friction"):
        assert v[section] == base.values[section], section
    assert v["bed"]["h0"] == base.values["bed"]["h0"]
    assert r["cell_size"] == base.resolved["cell_size"] and r["cells"][0] == 6
    assert v["bed"]["height"] >= 2 * v["bed"]["h0"] - 1e-12
    assert r["frameMotion"] == "none" and r["inlet_oscillation"] is None
    assert v["run"]["ranks"] == 1 and r["end_time"] == pytest.approx(3.0)
    assert [run.params.resolved["U"] for run in runs] == pytest.approx([0.02, 0.05])
    assert runs[0].digest != runs[1].digest
    files = _column_files(runs[0].params)
    assert "vtkWrite" not in files["system/controlDict"]
    assert "bedMonitor" in files["system/controlDict"]
    assert "writeFormat     ascii;" in files["system/controlDict"]
    assert "system/decomposeParDict" not in files
    # the Ergun reference is at the initial packing, the weight that of the bed
    p = base.values["particles"]
    assert col.umf_ergun_bed == pytest.approx(
        theory.ergun_umf(p["d_p"], p["rho_p"], 1.2, 1.8e-5, 1 - p["alpha_init"]))
    h0 = base.values["bed"]["h0"]
    assert col.weight == pytest.approx((p["rho_p"] - 1.2) * p["alpha_init"] * theory.GRAVITY * h0)


def test_a_thin_3d_two_fluid_bed_keeps_its_front_and_back_walls_in_the_column(tmp_path):
    # the two-fluid bed's walls exist only on its 3D mesh: a one-cell column would drop them
    sets = ["bed.geometry=3D", "bed.thickness=0.012", "mesh.cell_size=0.004"]
    col = column(TUTORIAL, sets, cells_wide=6, duration=1.0)
    params = make_runs(col, [0.05], tmp_path)[0].params
    assert params.values["bed"]["geometry"] == "3D"
    assert params.resolved["cells"][0] == 6 and params.resolved["cells"][2] == 3
    mesh = _column_files(params)["system/blockMeshDict"]
    assert "empty" not in mesh
    flat = make_runs(column(TUTORIAL, sets[1:], cells_wide=6, duration=1.0), [0.05],
                     tmp_path / "flat")[0].params
    assert flat.resolved["cells"][2] == 1 and "empty" in _column_files(flat)["system/blockMeshDict"]


def test_cfddem_column_keeps_the_parcels_and_reads_the_void_fraction(tmp_path):
    base = load(DEM_EXAMPLE)
    col = column(DEM_EXAMPLE, [], cells_wide=8, duration=0.5)
    runs = make_runs(col, [0.05, 0.1], tmp_path)
    v, r = runs[0].params.values, runs[0].params.resolved
    assert v["case"]["solver"] == "cfd-dem" and application(runs[0].params) == "vibratedCfdDemFoam"
    # the same parcels (size, contacts, drag) in a narrower slab of the same depth and h0
    for key in ("coarse_graining", "youngs_modulus", "friction", "drag", "void_fraction"):
        assert v["dem"][key] == base.values["dem"][key], key
    assert v["dem"]["dumps_per_period"] == 0
    assert v["bed"]["h0"] == base.values["bed"]["h0"] and r["cells"][0] == 8
    assert r["thickness"] == pytest.approx(base.resolved["thickness"])
    assert r["dem"]["n_parcels"] < base.resolved["dem"]["n_parcels"]
    assert r["frameMotion"] == "none" and v["run"]["ranks"] == 1
    files = _column_files(runs[0].params)
    cd = files["system/controlDict"]
    assert "vtkWrite" not in cd and "writeFormat     ascii;" in cd
    mon = cd[cd.index("bedMonitor\n"):]
    assert "alphaIsGasFraction  true;" in mon and "voidfraction" in mon
    assert re.search(r"^particleDumpInterval\s+0;", files["constant/couplingProperties"], re.M)


def test_voidage_mf_default_is_the_initial_packing():
    e = load(EXAMPLE, ['flow.Umf="ergun"'])
    assert e.values["flow"]["voidage_mf"] == "bed"
    assert e.resolved["Umf"] == pytest.approx(theory.ergun_umf(D_P, RHO_P, RHO_G, MU_G, 0.42))
    assert "1 - particles.alpha_init" in e.resolved["Umf_source"]
    f = load(EXAMPLE, ['flow.Umf="ergun"', "flow.voidage_mf=0.45", "particles.alpha_init=0.5"])
    assert f.resolved["Umf"] == pytest.approx(theory.ergun_umf(D_P, RHO_P, RHO_G, MU_G, 0.45))
    # Wen-Yu stays the default source, and ignores the voidage
    assert load(EXAMPLE).resolved["Umf_source"] == "Wen-Yu correlation"


# ---------------------------------------------------------------------------
# the solver's own Umf
# ---------------------------------------------------------------------------
@pytest.mark.foam
@pytest.mark.slow
def test_umf_measured_in_the_solver_agrees_with_ergun(tmp_path, foam_env):
    """Four serial runs of a 5 x 20 column (h0 = 40 mm, 4 mm cells), 1.5 s each.

    alpha_init = 0.62 is close to the packing the GuoBoyce bed settles to under
    its weight (0.626 at the tutorial's 0.58), so the bed keeps its initial
    voidage and the Ergun Umf at 1 - alpha_init is the drag law's prediction.
    Tolerance 15 %: the bed surface lies inside one cell (1 of the 10 in h0)
    whose drag is not the packed bed's, and part of the weight rests on the
    distributor through the frictional stress once the bed expands (the
    plateau reaches about 0.9 x the weight).
    """
    out = tmp_path / "umf"
    cmd = ["nice", "-n", "10", "vibrobed-case", "umf", str(EXAMPLE),
           "--set", "bed.h0=0.04", "--set", "particles.alpha_init=0.62",
           "--cells-wide", "5", "--duration", "1.5",
           "--velocities", "0.015,0.03,0.06,0.075 m/s", "-o", str(out)]
    proc = subprocess.run(cmd, env=foam_env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    summary = json.loads((out / "umf.json").read_text())
    ergun = theory.ergun_umf(D_P, RHO_P, RHO_G, MU_G, 1 - 0.62)
    assert summary["Umf_ergun_alpha_init"] == pytest.approx(ergun)
    assert summary["Umf"] == pytest.approx(ergun, rel=0.15), summary
    # the drag on the packed branch is Ergun's at the packing the bed has
    assert summary["alpha_packed"] == pytest.approx(0.62, abs=0.01)
    assert summary["Umf_plateau"] == pytest.approx(summary["Umf_ergun_packed"], rel=0.15)
    assert 0.8 < summary["plateau_ratio"] <= 1.02
    assert summary["packed_runs"] == pytest.approx([0.015, 0.03])
    # the line a user pastes, and the table
    line = [ln for ln in proc.stdout.splitlines() if ln.startswith("Umf = ")]
    assert line and line[0].startswith(f"Umf = {summary['Umf']:.4g}  # measured in "
                                       "vibratedTwoPhaseEulerFoam")
    assert line[0].endswith("4 runs")
    rows = list(csv.DictReader(open(out / "umf.csv")))
    assert [float(r["U"]) for r in rows] == pytest.approx([0.015, 0.03, 0.06, 0.075])
    ratios = [float(r["dp_over_weight"]) for r in rows]
    assert ratios[0] < ratios[1] < 0.8 < ratios[2]
    assert (out / "umf.png").stat().st_size > 10_000
    # resumable: nothing runs again, the same Umf comes out
    again = subprocess.run(cmd, env=foam_env, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0 and "4 finished earlier, 0 to run" in again.stdout
    assert json.loads((out / "umf.json").read_text())["Umf"] == summary["Umf"]


@pytest.mark.foam
@pytest.mark.slow
def test_umf_of_a_cfddem_column_is_measured_in_vibratedCfdDemFoam(tmp_path, foam_env):
    """Four serial runs of the CFD-DEM example's parcels in an 8-cell column, 0.5 s each.

    The coarse-grained parcels settle looser than alpha_init (about 0.55), so the
    column's Umf lies above Ergun at 1 - alpha_init; its packed branch is linear in U
    (Darcy regime) and within 25 % of Ergun at the packing the runs have (the
    Gidaspow drag of the parcels is Ergun's; the rest is the looser packing at
    the side walls, where the gas bypasses the bed).
    """
    out = tmp_path / "umf"
    cmd = ["nice", "-n", "10", "vibrobed-case", "umf", str(DEM_EXAMPLE), "--cells-wide", "8",
           "--duration", "0.5", "--velocities", "0.03,0.06,0.14,0.18 m/s", "-o", str(out)]
    proc = subprocess.run(cmd, env=foam_env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    s = json.loads((out / "umf.json").read_text())
    assert s["application"] == "vibratedCfdDemFoam"
    assert s["line"].startswith(f"Umf = {s['Umf']:.4g}  # measured in vibratedCfdDemFoam")
    assert s["packed_runs"] == pytest.approx([0.03, 0.06])
    assert 0.5 < s["alpha_packed"] < 0.58
    assert s["Umf"] > s["Umf_ergun_alpha_init"]
    assert s["Umf_plateau"] == pytest.approx(s["Umf_ergun_packed"], rel=0.25), s
    slow, fast = (r for r in s["data"][:2])
    assert fast["dp"] / slow["dp"] == pytest.approx(2.0, rel=0.1)
    # the pressure tap is the first row of cell centres: the weight below it is taken off
    assert all(0 < r["weight_below_tap"] < 0.2 * (r["weight"] + r["weight_below_tap"])
               for r in s["data"])


def test_missing_solver_is_a_clear_error(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PATH", "/usr/bin:/bin")
    from vibrobed_cases.cli import main
    with pytest.raises(SystemExit):
        main(["umf", str(EXAMPLE), "--jobs", "3"])
    rc = main(["umf", str(EXAMPLE), "--velocities", "0.5,1.5", "-o", str(tmp_path / "u")])
    assert rc == 1
    assert "vibratedTwoPhaseEulerFoam not found on PATH" in capsys.readouterr().err


@pytest.mark.foam
def test_failed_run_names_its_log(tmp_path, foam_env):
    fake = tmp_path / "bin"
    fake.mkdir()
    solver = fake / "vibratedTwoPhaseEulerFoam"
    solver.write_text("#!/bin/sh\necho '--> FOAM FATAL ERROR: test solver'\nexit 1\n")
    solver.chmod(0o755)
    env = dict(foam_env, PATH=f"{fake}:{foam_env['PATH']}")
    out = tmp_path / "umf"
    proc = subprocess.run(["vibrobed-case", "umf", str(EXAMPLE), "--velocities", "0.5,1.5",
                           "-o", str(out)], env=env, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 1
    log = out / "U-0.023097" / "log.vibratedTwoPhaseEulerFoam"
    assert f"see {log}" in proc.stderr and log.exists()
    assert "failed (exit 1)" in proc.stdout
    assert not (out / "U-0.023097" / ".vibrobed-sweep-done").exists()
