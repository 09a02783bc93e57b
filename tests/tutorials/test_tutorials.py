"""vibroBed: the committed TFM tutorials regenerate identically and run on 2 ranks.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from shortened_run import run_shortened
from vibrobed.readers import read_bed_monitor
from vibrobed_cases import load
from vibrobed_cases.generator import case_files

REPO = Path(__file__).resolve().parents[2]
TUTORIALS = REPO / "tutorials" / "vibratedTwoPhaseEulerFoam"
NAMES = ["vibratedBed2D", "freeBubbling2D", "latticeSlab"]
# shortened runs (VIBROBED_END_PERIODS): the 62 500-cell slab for 2 periods (a few minutes)
PERIODS = {"vibratedBed2D": 3, "freeBubbling2D": 3, "latticeSlab": 2}


@pytest.mark.parametrize("name", NAMES)
def test_tutorial_regenerates_without_difference(name):
    case = TUTORIALS / name
    files = case_files(load(case / "params.toml"))
    for rel, text in files.items():
        assert (case / rel).exists(), f"{name}/{rel} missing"
        assert (case / rel).read_text() == text, f"{name}/{rel} differs from the template"
    listed = set(files)
    for sub in ("0.orig", "constant", "system"):
        for path in (case / sub).rglob("*"):
            if path.is_file():
                assert path.relative_to(case).as_posix() in listed, f"stray file {path}"


def test_tutorials_are_the_advertised_scenes():
    vib = load(TUTORIALS / "vibratedBed2D" / "params.toml")
    free = load(TUTORIALS / "freeBubbling2D" / "params.toml")
    assert vib.values["vibration"]["frequency"] == 5.0
    assert vib.values["vibration"]["amplitude"] == 4.5e-3
    assert vib.resolved["frameMotion"] == "sinusoidal"
    # the operating point of docs/reports/validation.md: U = 0.15 m/s, the lowest tried gas flow
    # at which this two-fluid bed bubbles, over the Umf measured in the solver (vibrobed-case umf)
    assert vib.resolved["Umf_source"] == "measured value"
    assert vib.values["flow"]["Umf"] == pytest.approx(0.0448, rel=0.02)
    assert vib.resolved["U"] == pytest.approx(0.15, rel=0.01)
    assert vib.values["bed"]["h0"] == 0.1 and vib.values["bed"]["width"] == 0.2
    assert vib.values["friction"]["model"] == "GuoBoyce"
    assert free.resolved["frameMotion"] == "none"
    # the same bed otherwise
    for section in ("particles", "gas", "bed", "flow", "friction", "mesh", "time", "run"):
        assert vib.values[section] == free.values[section], section


def test_lattice_slab_is_the_validation_slab_case_on_two_ranks():
    # the tutorial that shows the two-fluid lattice is the Guo-Boyce run of the validation's
    # slab profile (docs/reports/slab/validation.md), every parameter but the title and ranks
    from vibrobed.validation import driver as drv
    run = next(r for r in drv.expand(drv.SCENES, "slab", ["ladder"]) if r.model == "GuoBoyce" and r.cell_mm == 2.0)
    base = REPO / drv.tomllib.loads(drv.SCENES.read_text())["base"]
    ref = load(base, [f"{k}={drv.json.dumps(v)}" for k, v in run.overrides.items()])
    tut = load(TUTORIALS / "latticeSlab" / "params.toml")
    for section, values in tut.values.items():
        for key, value in values.items():
            if (section, key) in (("case", "title"), ("run", "ranks")):
                continue
            assert ref.values[section][key] == value, f"{section}.{key}"
    assert tut.values["run"]["ranks"] == 2
    assert tut.resolved["U"] == pytest.approx(1.37 * 0.05243, rel=1e-6)
    assert tut.values["friction"]["coefficients"]["delta"] == 0.03
    assert tut.resolved["cells"] == [100, 125, 5]


@pytest.mark.foam
@pytest.mark.mpi
@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_tutorial_runs_on_two_ranks(name, foam_case, run_foam, foam_env):
    case = foam_case(TUTORIALS / name)
    params = load(case / "params.toml")
    T = params.resolved["period"]
    periods = PERIODS[name]
    run_shortened(case, run_foam, "vibratedTwoPhaseEulerFoam", periods, T)

    # frames of alpha.particles at k T/N, nothing else in them
    series = list((case / "postProcessing" / "vtkWrite").glob("*.series"))
    assert len(series) == 1
    frames = json.loads(series[0].read_text())["files"]
    n = params.values["time"]["frames_per_period"]
    got = np.array([f["time"] for f in frames])
    want = np.arange(1, periods * n + 1) * T / n
    assert got.shape == want.shape and np.allclose(got, want, rtol=0, atol=1e-9 * T)
    text = (case / "postProcessing" / "vtkWrite" / frames[-1]["name"]).read_text(errors="replace")
    assert "internal.vtu" in text

    # solids mass conserved; the gas carries the bed weight once fluidized
    bm = read_bed_monitor(case)
    mass = bm["Ms"]
    assert mass[0] == pytest.approx(params.resolved["solids_mass"], rel=1e-3)
    assert np.max(np.abs(mass / mass[0] - 1)) < 1e-4
    late = bm["Time"] > (periods - 1) * T
    weight = params.resolved["solids_mass"] * 9.81 / (
        params.values["bed"]["width"] * params.values["bed"]["thickness"])
    assert np.mean(bm["dp"][late]) == pytest.approx(weight, rel=0.2)

    # the vibration the solver applied
    fm = next((case / "postProcessing" / "frameMotion").rglob("*.dat"))
    motion = np.loadtxt(fm, comments="#")
    A = params.values["vibration"]["amplitude"]
    if A > 0:
        assert np.max(np.abs(motion[:, 2])) == pytest.approx(A, rel=0.02)
    else:
        assert np.max(np.abs(motion[:, 1:4])) == 0

    if shutil.which("vibrobed", path=foam_env.get("PATH")):
        summary = case / "analysis" / "summary.json"
        assert summary.exists(), (case / "log.vibrobed").read_text()[-2000:]
        assert json.loads(summary.read_text())
