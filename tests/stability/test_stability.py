"""vibroBed stability suite, reduced scenes: every scene x frictional model must
survive (bounded alpha, solids mass kept, no NaN/Inf, time step above its floor) or stop with a
message naming the cause.  Every scene runs decomposed on 2 MPI ranks (scenes.DEFAULT_RANKS);
one test checks that the decomposition does not change the answer.  The table of the last
complete run is docs/reports/stability.md.

License: GPL-3.0-or-later
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from vibrobed.readers import read_bed_monitor
from vibrobed.stability import scenes

pytestmark = [pytest.mark.foam, pytest.mark.mpi]


def _run(stability_results, tmp_path, scene, model, **kw):
    """Run one cell, or reuse this session's run of it (its case folder is kept by pytest)."""
    if not kw and (scene, model) in stability_results:
        r = stability_results[(scene, model)]
        if Path(r.case).is_dir():
            return r
    r = scenes.run_scene(scene, model, tmp_path, **kw)
    if not kw:
        stability_results[(scene, model)] = r
    return r


@pytest.mark.parametrize("scene, model", scenes.cells(), ids=[f"{s}-{m}" for s, m in scenes.cells()])
def test_scene_survives_or_stops_clearly(stability_results, tmp_path, scene, model):
    r = _run(stability_results, tmp_path, scene, model)
    assert r.ranks == scenes.DEFAULT_RANKS
    assert r.status in (scenes.SURVIVED, scenes.STOPPED), f"{scene}/{model}: {r.reason}"
    if r.status == scenes.STOPPED:
        assert r.reason, "a stop must carry its FatalError text"
        # the message names the cause, not just a signal
        assert "alpha" in r.reason.lower() or "particle" in r.reason.lower() or \
            "void" in r.reason.lower(), r.reason
    if r.status == scenes.SURVIVED and model != "DEM":
        assert r.max_alpha <= scenes.ALPHA_EXCESS + max(0.64, 0.63)
        assert r.mass_error <= scenes.MASS_RTOL


@pytest.mark.parametrize("scene", [s.name for s in scenes.TFM_SCENES])
def test_the_generators_default_numerics_keep_every_verdict(stability_results, tmp_path, scene):
    """The formulation a generated case gets by default (momentum on faces, the relative-velocity
    Courant limit where both phases are, a seeded bed) is as robust as the upstream one the suite
    stresses: each scene ends as it does there (GuoBoyce)."""
    upstream = _run(stability_results, tmp_path, scene, "GuoBoyce")
    r = scenes.run_scene(scene, "GuoBoyce", tmp_path, formulation="defaults")
    fv = (Path(r.case) / "system" / "fvSolution").read_text()
    assert "faceMomentum        yes;" in fv and "faceMomentum" not in \
        (Path(upstream.case) / "system" / "fvSolution").read_text()
    assert r.status == upstream.status, f"{scene}: {r.reason}"
    if r.status == scenes.SURVIVED:
        assert r.max_alpha <= scenes.ALPHA_EXCESS + max(0.64, 0.63)
        assert r.mass_error <= scenes.MASS_RTOL
    else:
        assert r.reason


def test_an_unknown_formulation_is_refused_by_name(tmp_path):
    with pytest.raises(ValueError, match="formulation"):
        scenes.generate_command(scenes.ALL_SCENES["reference"], "GuoBoyce", tmp_path / "c",
                                formulation="fast")


def test_overpacked_bed_relaxes_with_the_1e24_pa_term(stability_results, tmp_path):
    """SchaefferAlphaMax's 1e24 Pa term must push a 0.64 packing back, not blow up."""
    r = _run(stability_results, tmp_path, "overpacked", "SchaefferAlphaMax")
    assert r.status == scenes.SURVIVED, r.reason
    assert r.max_alpha <= 0.64 + 1e-6                 # never packs further
    text = (Path(r.case) / "log.vibratedTwoPhaseEulerFoam").read_text()
    last_max = float(text.rsplit("Max(alpha.particles) = ", 1)[1].split()[0])
    assert last_max < 0.64                            # and relaxed below the initial packing


@pytest.mark.parametrize("model", scenes.MODELS)
def test_gamma_above_one_lifts_the_bed(stability_results, tmp_path, model):
    """Gamma = 1.51: in the free-flight phase the gas under the bed is sucked in, dp < 0."""
    r = _run(stability_results, tmp_path, "liftoff", model)
    assert r.status == scenes.SURVIVED, r.reason
    bm = read_bed_monitor(Path(r.case))
    dp = bm["dp"]
    assert dp.max() > 200.0                            # the bed's weight is carried by the gas
    assert dp.min() < -0.1 * dp.max()                  # lift-off: suction under the bed
    assert bm["hThreshold"].max() > bm["hThreshold"][0]   # the bed surface rises


def test_dem_overlap_relaxes_and_escape_loses_every_particle(stability_results, tmp_path):
    """Overlapping start: pushed apart (densest cell below the 0.718 lattice) with no particle
    lost; open top at 8 m/s: every particle leaves, is counted, and the gas run ends."""
    r = _run(stability_results, tmp_path, "dem-overlap", "DEM")
    assert r.status == scenes.SURVIVED, r.reason
    assert r.max_alpha < 0.718 and r.reason.startswith("0 particles left")
    r = _run(stability_results, tmp_path, "dem-escape", "DEM")
    assert r.status == scenes.SURVIVED, r.reason
    assert r.reason == "512 particles left, 0 remain" and r.mass_error == 0


@pytest.mark.parametrize("model", ["GuoBoyce", "SrivastavaSundaresan"])
def test_overpacked_bed_with_uncapped_friction_stops_naming_the_cause(stability_results,
                                                                      tmp_path, model):
    """alpha_0 = 0.64 > alpha_max with a model whose critical pressure diverges at alpha_max
    (P_f' = 5.1e9 Pa GuoBoyce, 3.7e9 Pa SrivastavaSundaresan there, all finite): the phase-fraction
    solve leaves [0, 1) in the first step; the solver must say so (checkAlphaBounds.H) instead of
    dying in the drag model with a floating-point exception."""
    r = _run(stability_results, tmp_path, "overpacked", model)
    assert r.status == scenes.STOPPED, r.reason
    assert r.steps == 1
    assert "alpha.particles left [0, 1)" in r.reason and "alphaMax 0.63" in r.reason


def test_guoboyce_bed_started_at_alpha_max_survives(tmp_path):
    """The stop message's remedy, 'an initial field below alphaMax', is enough for GuoBoyce: a bed
    started at alpha_max (P_f' = 1e7 Pa, as SchaefferAlphaMax at 0.64) runs, stays bounded and
    keeps its mass."""
    scene = scenes.Scene("at-alpha-max", "GuoBoyce bed started at alpha_max = 0.63",
                         {"particles.alpha_init": 0.63})
    r = scenes.run_tfm(scene, "GuoBoyce", tmp_path, ranks=scenes.DEFAULT_RANKS)
    assert r.status == scenes.SURVIVED, r.reason
    assert r.max_alpha <= 0.63 + scenes.ALPHA_EXCESS and r.mass_error <= scenes.MASS_RTOL


def test_a_slam_the_time_step_misses_stops_with_the_mid_run_remedy_which_works(tmp_path):
    """Gamma = 3.6 (A = 30 mm at 5 Hz) at Courant 5 and 10 steps a period: the bed's landing
    compacts it within one step and the implicit particle-pressure solve diverges after many
    sound steps.  The stop must say so, name maxCo and the steps per period and the restart;
    the same bed at Courant 0.1 must run through its landing."""
    slam = {"vibration.amplitude": 0.03, "time.max_co": 5.0, "time.min_steps_per_period": 10}
    r = scenes.run_tfm(scenes.Scene("slam", "Gamma 3.6 at Courant 5", slam), "GuoBoyce",
                       tmp_path / "co5", ranks=1, end_periods=1)
    assert r.status == scenes.STOPPED, r.reason
    stop = (Path(r.case) / "log.vibratedTwoPhaseEulerFoam").read_text().split("FOAM FATAL", 1)[1]
    assert "alpha.particles left [0, 1)" in stop
    assert "steps from a packing of at most 0.58" in stop
    assert "Lower maxCo" in stop and "startFrom latestTime" in stop
    assert "Initial packing" not in stop            # not the over-packed start's text
    remedy = dict(slam, **{"time.max_co": 0.1, "time.min_steps_per_period": 200})
    r = scenes.run_tfm(scenes.Scene("slam-remedy", "Gamma 3.6 at Courant 0.1", remedy),
                       "GuoBoyce", tmp_path / "co01", ranks=1, end_periods=1)
    assert r.status == scenes.SURVIVED, r.reason
    assert r.mass_error <= scenes.MASS_RTOL


def test_two_ranks_give_the_serial_answer(tmp_path):
    """The suite runs decomposed: lift-off (the most violent TFM scene) on 2 ranks must follow
    the serial run (pressure drop, solids mass, bed height at every step within 1e-4)."""
    runs = {}
    for n in (1, 2):
        r = scenes.run_scene("liftoff", "GuoBoyce", tmp_path / f"np{n}", ranks=n,
                             end_periods=0.3)
        assert r.ranks == n and r.status == scenes.SURVIVED, r.reason
        runs[n] = read_bed_monitor(Path(r.case))
    assert (Path(r.case) / "processor1").is_dir()
    serial, parallel = runs[1], runs[2]
    assert serial["Time"].shape == parallel["Time"].shape and serial["Time"].shape[0] > 50
    for col in ("dp", "Ms", "hInventory", "hThreshold"):
        scale = np.abs(serial[col]).max()
        assert np.allclose(parallel[col], serial[col], rtol=0, atol=1e-4 * scale), col
