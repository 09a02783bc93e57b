"""vibroBed: both solvers log the container-frame motion through libvibroBedFrameMotion's
frameMotionLog: the same frameMotionProperties and time steps give the same
postProcessing/frameMotion/0/frameMotion.dat, with the documented 13 columns at the new
time level of every step.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from vibrobed.readers import read_frame_motion
from vibrobed.stability.cfddem_case import CfdDemCase

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "solvers"))
from tfm_cases import BedCase, prepare, run_solver, write_case  # noqa: E402

pytestmark = pytest.mark.foam

G = 9.81
# 100 Hz, switched on at t0 = 0.3 ms and ramped over 0.2 periods (2 ms): the 15 steps of
# 0.2 ms cover the frame at rest, the ramp and the full amplitude (no step on a switch)
A, F, T0, RAMP = 1e-4, 100.0, 3e-4, 0.2
FRAME = dict(amplitude=A, frequency=F, phase=0.3, direction="(0 1 0)", startTime=T0,
             rampPeriods=RAMP)
DT, STEPS = 2e-4, 15


def _frame_log(case: Path) -> tuple[list[str], list[str]]:
    lines = (case / "postProcessing" / "frameMotion" / "0" / "frameMotion.dat"
             ).read_text().splitlines()
    return ([ln for ln in lines if ln.startswith("#")],
            [ln for ln in lines if ln.strip() and not ln.startswith("#")])


def _expected(t: np.ndarray) -> dict[str, np.ndarray]:
    """x, v, a along y of the ramped sine (the ramp's derivative included)."""
    w = 2 * math.pi * F
    tau = np.clip(t - T0, 0.0, None)
    t_ramp = RAMP / F
    r = np.minimum(tau / t_ramp, 1.0)
    dr = np.where(tau < t_ramp, 1.0 / t_ramp, 0.0)
    arg = w * tau + FRAME["phase"]
    on = t >= T0
    x = np.where(on, A * r * np.sin(arg), 0.0)
    v = np.where(on, A * (dr * np.sin(arg) + r * w * np.cos(arg)), 0.0)
    a = np.where(on, A * (2 * dr * w * np.cos(arg) - r * w * w * np.sin(arg)), 0.0)
    return {"x": x, "v": v, "a": a}


def test_both_solvers_write_the_same_frame_motion_log(cfddem_run, tmp_path, foam_env,
                                                      run_foam):
    # CFD-DEM: one resting particle; CFD step = 20 DEM steps of 1e-5 s = 2e-4 s exactly
    cfd_dem, _ = cfddem_run(CfdDemCase(
        size=(2e-3, 20e-3, 2e-3), cells=(1, 10, 1), closed_bottom=True,
        single=(1e-3, 10e-3, 1e-3), lattice_spacing=0, floor=0.0, integrate=False,
        dt_dem=1e-5, coupling_interval=20, end_time=STEPS * DT, write_interval=1.0,
        neighbor_skin=2e-3, frame=FRAME), name="cfdDem")
    # two-fluid: the stock fluidisedBed re-meshed small, gas only, the same steps
    frame = "frameMotion sinusoidal;\nsinusoidalCoeffs\n{\n" + "".join(
        f"    {k} {v};\n" for k, v in FRAME.items()) + "}"
    tfm = write_case(tmp_path / "tfm", foam_env, BedCase(
        width=0.02, height=0.05, nx=2, ny=5, bed_height=None, end_time=STEPS * DT,
        delta_t=DT, frame=frame))
    prepare(tfm, run_foam, bed=False)
    run_solver(tfm, run_foam)

    head_dem, rows_dem = _frame_log(cfd_dem)
    head_tfm, rows_tfm = _frame_log(tfm)
    assert head_dem == head_tfm
    assert head_dem[-1].split()[1:14] == [
        "t", "x_x", "x_y", "x_z", "v_x", "v_y", "v_z", "a_x", "a_y", "a_z",
        "gEff_x", "gEff_y", "gEff_z"]
    assert len(rows_dem) == STEPS
    # the same file, to the last printed digit
    assert rows_dem == rows_tfm

    # the numbers, read by column name (vibrobed.readers)
    fm = read_frame_motion(cfd_dem)
    assert len(fm["t"]) == STEPS
    t = fm["t"]
    # new time level of every step: t = (n + 1) dt
    assert np.allclose(t, DT * np.arange(1, STEPS + 1), rtol=1e-12, atol=0)
    exp = _expected(t)
    scale = {"x": A, "v": A * 2 * math.pi * F, "a": A * (2 * math.pi * F) ** 2}
    for k in ("x", "v", "a"):
        assert np.allclose(fm[f"{k}_y"], exp[k], rtol=0, atol=1e-9 * scale[k]), k
    moving = np.column_stack([fm[f"{k}_{c}"] for k in "xva" for c in "xyz"])
    # at rest before t0, moving after it (the sample covers both)
    assert np.all(moving[t < T0] == 0) and np.abs(fm["a_y"][t > T0]).max() > 0.5 * scale["a"]
    # only y moves; g_eff = g - a
    assert all(np.all(fm[f"{k}_{c}"] == 0) for k in ("x", "v", "a", "gEff") for c in "xz")
    assert np.allclose(fm["gEff_y"], -G - fm["a_y"], rtol=0, atol=1e-9 * scale["a"])
