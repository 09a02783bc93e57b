"""vibroBed stability suite, reduced scenes (SPEC section 7): every scene x frictional model must
survive (bounded alpha, solids mass kept, no NaN/Inf, time step above its floor) or stop with a
message naming the cause.  The table of the last complete run is docs/reports/stability.md.

License: GPL-3.0-or-later
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import scenes

pytestmark = pytest.mark.foam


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
    assert r.status in (scenes.SURVIVED, scenes.STOPPED), f"{scene}/{model}: {r.reason}"
    if r.status == scenes.STOPPED:
        assert r.reason, "a stop must carry its FatalError text"
        # the message names the cause, not just a signal
        assert "alpha" in r.reason.lower() or "particle" in r.reason.lower() or \
            "void" in r.reason.lower(), r.reason
    if r.status == scenes.SURVIVED and model != "DEM":
        assert r.max_alpha <= scenes.ALPHA_EXCESS + max(0.64, 0.63)
        assert r.mass_error <= scenes.MASS_RTOL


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
    bm = scenes.read_bed_monitor(Path(r.case))
    dp = bm[:, 3]
    assert dp.max() > 200.0                            # the bed's weight is carried by the gas
    assert dp.min() < -0.1 * dp.max()                  # lift-off: suction under the bed
    assert bm[:, 7].max() > bm[0, 7]                   # the bed surface rises


def test_dem_overlap_relaxes_and_escape_loses_every_particle(stability_results, tmp_path):
    """Overlapping start: pushed apart (densest cell below the 0.718 lattice) with no particle
    lost; open top at 8 m/s: every particle leaves, is counted, and the gas run ends."""
    r = _run(stability_results, tmp_path, "dem-overlap", "DEM")
    assert r.status == scenes.SURVIVED, r.reason
    assert r.max_alpha < 0.718 and r.reason.startswith("0 particles left")
    r = _run(stability_results, tmp_path, "dem-escape", "DEM")
    assert r.status == scenes.SURVIVED, r.reason
    assert r.reason == "512 particles left, 0 remain" and r.mass_error == 0


def test_overpacked_bed_with_uncapped_friction_stops_naming_the_cause(stability_results,
                                                                      tmp_path):
    """GuoBoyce above alpha_max: the implicit solids-pressure solve diverges; the solver must say
    so (checkAlphaBounds.H) instead of dying in the drag model with a floating-point exception."""
    r = _run(stability_results, tmp_path, "overpacked", "GuoBoyce")
    assert r.status == scenes.STOPPED, r.reason
    assert "alpha.particles left [0, 1)" in r.reason and "alphaMax 0.63" in r.reason


@pytest.mark.mpi
def test_liftoff_on_two_ranks(tmp_path):
    r = scenes.run_scene("liftoff", "GuoBoyce", tmp_path, ranks=2, end_periods=0.3)
    assert r.ranks == 2
    assert r.status == scenes.SURVIVED, r.reason
    assert r.mass_error <= scenes.MASS_RTOL and np.isfinite(r.max_alpha)
