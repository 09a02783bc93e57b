"""Nothing lost: vibratedTwoPhaseEulerFoam restarted from its last written time continues the run
as if it had not been interrupted (frame-motion phase, time-step state and fields restored).

Continuous 0 -> 2t against 0 -> t, then restart t -> 2t (startFrom latestTime), on a generated
reduced bed (vibrobed/stability/base.toml, 8 x 16 cells, Gamma = 1.51 so that the frame phase
matters).  Fields are written in ASCII with 17 digits for the comparison.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from vibrobed.readers import read_bed_monitor, read_frame_motion, read_internal_field
from vibrobed.stability.scenes import REDUCED_BASE

pytestmark = pytest.mark.foam

BASE = REDUCED_BASE                  # the stability suite's reduced bed (package data)
T_HALF = 0.06   # s, restart time (0.3 periods: the frame is accelerating downwards)
# Field difference / field range allowed after the restart.  Not bit-identical: upstream
# twoPhaseEulerFoam keeps state it does not write; the solver rebuilds what it can on a restart
# (applications/solvers/vibratedTwoPhaseEulerFoam/restoreRestartState.H).  Measured on this case:
# 3e-3 (Theta), 1.3e-3 (U.particles), 4e-4 (alpha) before that fix; 3e-4, 1.2e-4, 7e-5 after.
RTOL = 1e-3


def set_entry(dict_path: Path, key: str, value: str) -> None:
    text, n = re.subn(rf"^{key}\s+[^;]*;", f"{key} {value};", dict_path.read_text(), flags=re.M)
    assert n == 1, f"{key} not in {dict_path}"
    dict_path.write_text(text)


def frame_rows(case: Path) -> np.ndarray:
    """Every row of the frame-motion log, restarts joined (vibrobed.readers)."""
    return np.column_stack(list(read_frame_motion(case).values()))


def test_restart_continues_like_the_uninterrupted_run(run_foam, tmp_path):
    cont = tmp_path / "continuous"
    run_foam(["vibrobed-case", "new", str(BASE), "-o", str(cont), "--set", "run.ranks=1",
              "--set", "vibration.amplitude=0.015", "--set", "time.end_periods=0.6",
              "--set", "time.write_periods=0.3"], cwd=tmp_path)
    ctrl = cont / "system" / "controlDict"
    set_entry(ctrl, "writeFormat", "ascii")
    set_entry(ctrl, "writePrecision", "17")
    split = tmp_path / "restarted"
    shutil.copytree(cont, split)
    run_foam("./Allrun", cwd=cont)

    # first half, then a restart from the last written time
    set_entry(split / "system" / "controlDict", "endTime", str(T_HALF))
    run_foam("./Allrun", cwd=split)
    assert (split / str(T_HALF)).is_dir() and not (split / "0.12").exists()
    set_entry(split / "system" / "controlDict", "endTime", "0.12")
    set_entry(split / "system" / "controlDict", "startFrom", "latestTime")
    proc = run_foam(["vibratedTwoPhaseEulerFoam"], cwd=split, log="log.restart")
    assert "Starting time loop" in proc.stdout and "\nEnd" in proc.stdout

    # the same time steps after the restart (time-step state restored)
    t_cont = [float(t) for t in re.findall(r"^Time = (\S+)$",
                                           (cont / "log.vibratedTwoPhaseEulerFoam").read_text(), re.M)]
    t_rest = [float(t) for t in re.findall(r"^Time = (\S+)$", proc.stdout, re.M)]
    tail = [t for t in t_cont if t > T_HALF + 1e-12]
    assert len(t_rest) == len(tail)
    np.testing.assert_allclose(t_rest, tail, rtol=1e-9)
    # the frame phase: displacement and g_eff at the restarted steps match the continuous run
    fc, fr = frame_rows(cont), frame_rows(split)
    fc = fc[fc[:, 0] > T_HALF + 1e-12]
    fr = fr[fr[:, 0] > T_HALF + 1e-12]
    np.testing.assert_allclose(fr[:, 1:], fc[:, 1:], rtol=1e-9, atol=1e-12)

    # fields at the end agree to RTOL of their range
    worst = {}
    for field in ("alpha.particles", "U.air", "U.particles", "p", "p_rgh", "Theta.particles"):
        a = read_internal_field(cont / "0.12" / field)
        b = read_internal_field(split / "0.12" / field)
        scale = max(np.ptp(a), np.abs(a).max() * 1e-12, 1e-30)
        worst[field] = np.abs(a - b).max() / scale
    print("restart: max |difference| / range:", worst)
    assert max(worst.values()) <= RTOL, worst
    # the bed monitor of the restart continues the same mass
    ms = read_bed_monitor(split)["Ms"]          # the restart folder's rows come last
    ms0 = read_bed_monitor(cont)["Ms"]
    assert ms[-1] == pytest.approx(ms0[-1], rel=1e-6)
    assert "rebuilding the phase turbulence coefficients" in proc.stdout
