"""vibroBed: tests of vibratedTwoPhaseEulerFoam, libvibroBedFrameMotion and the
bedMonitor function object on small cases generated from the stock
fluidisedBed tutorial.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from tfm_cases import (BedCase, bed_monitor, frame_motion, gas_density,
                       prepare, run_solver, sinusoidal,
                       tutorial_dir, write_case)
from vibrobed.readers import read_internal_field

pytestmark = pytest.mark.foam

G = 9.81


def test_frame_motion_unit_app(run_foam, tmp_path):
    """The C++ unit test asserts x, v, a of none/sinusoidal/table."""
    proc = run_foam(["testFrameMotion"], cwd=tmp_path, log="log.test",
                    check=False)
    assert proc.returncode == 0, proc.stdout[-3000:]
    m = re.search(r"testFrameMotion: (\d+) passed, (\d+) failed", proc.stdout)
    assert m and int(m.group(1)) >= 90 and int(m.group(2)) == 0


def _short_tutorial(dst: Path, env, end_time: float) -> Path:
    shutil.copytree(tutorial_dir(env), dst)
    cd = dst / "system" / "controlDict"
    text = cd.read_text()
    for key, val in [("endTime", end_time), ("writeInterval", end_time),
                     ("writePrecision", 17)]:
        text = re.sub(rf"^{key}\s+[^;]+;", f"{key} {val};", text, flags=re.M)
    cd.write_text(text)
    return dst


def test_frame_none_reproduces_stock(foam_env, run_foam, tmp_path):
    """With no frame motion the solver reproduces /usr/bin/twoPhaseEulerFoam
    on its fluidisedBed tutorial (20 steps) to round-off."""
    end = 0.004  # 20 steps of 2e-4
    stock = _short_tutorial(tmp_path / "stock", foam_env, end)
    run_foam(["blockMesh"], cwd=stock, log="log.blockMesh")
    run_foam(["setFields"], cwd=stock, log="log.setFields")
    ours = tmp_path / "ours"
    shutil.copytree(stock, ours)
    (ours / "constant" / "frameMotionProperties").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary;"
        " object frameMotionProperties; }\nframeMotion none;\n")
    run_foam("twoPhaseEulerFoam", cwd=stock, log="log.stock")
    run_foam("vibratedTwoPhaseEulerFoam", cwd=ours, log="log.ours")
    for name in ["alpha.particles", "U.air", "U.particles", "p", "p_rgh"]:
        a = read_internal_field(stock / "0.004" / name)
        b = read_internal_field(ours / "0.004" / name)
        assert a.shape == b.shape
        scale = max(np.abs(a).max(), 1e-30)
        err = np.abs(a - b).max() / scale
        # measured: 0 for alpha and p, ~1e-33 relative for U (round-off
        # of near-zero components); 17 significant digits are written
        assert err <= 1e-14, f"{name}: relative max difference {err:g}"


def test_gas_column_hydrostatic_in_vibrating_frame(foam_env, run_foam,
                                                   tmp_path):
    """Pure-air column (1 x 50 cells, H = 0.5 m) shaken at 5 Hz, 4.5 mm:
    p_bottom - p_top = rho_g H |g_eff(t)| at every phase of the cycle."""
    H, f, A = 0.5, 5.0, 4.5e-3
    case = write_case(tmp_path / "column", foam_env, BedCase(
        width=0.01, height=H, nx=1, ny=50, bed_height=None,
        inlet_velocity=0.0, end_time=0.25, delta_t=5e-4,
        frame=sinusoidal(A, f), min_steps_per_period=100, bed_monitor=True,
        solve_energy=False))   # isothermal: rho_g = p M/(R T) at T = 600 K
    prepare(case, run_foam, bed=False)
    run_solver(case, run_foam)
    bm, fm = bed_monitor(case), frame_motion(case)
    np.testing.assert_allclose(bm["t"], fm["t"], rtol=1e-9)
    g_eff = -fm["gEff"][:, 1]           # along -e_up, > 0 for Gamma < 1
    w = 2 * np.pi * f
    np.testing.assert_allclose(g_eff, G - A * w**2 * np.sin(w * fm["t"]),
                               rtol=1e-9)
    rho = gas_density(foam_env)
    # after the start-up acoustic transient (uniform p -> hydrostatic),
    # which decays to < 0.2 % of rho H g by t = 0.05 s
    keep = bm["t"] > 0.05
    expected = rho * H * g_eff[keep]
    err = np.abs(bm["dp"][keep] - expected) / (rho * H * G)
    # stated tolerance: 0.5 % of the static rho_g H g (measured 0.2 %)
    assert err.max() < 0.005, f"max error {err.max():.3g} of rho H g"
    # several phases covered: g_eff spans most of g (1 +- Gamma)
    gamma = A * w**2 / G
    assert g_eff[keep].max() > G * (1 + 0.9 * gamma)
    assert g_eff[keep].min() < G * (1 - 0.9 * gamma)


def _small_bed(env, dst: Path, end_time: float, f: float = 10.0,
               A: float = 2e-3) -> Path:
    return write_case(dst, env, BedCase(
        width=0.05, height=0.15, nx=10, ny=30, bed_height=0.05,
        inlet_velocity=0.1, end_time=end_time, delta_t=2e-4,
        frame=sinusoidal(A, f), min_steps_per_period=100, bed_monitor=True,
        solve_energy=False))


def _amplitude_at(t: np.ndarray, y: np.ndarray, freq: float) -> float:
    """Least-squares amplitude of a sinusoid of frequency freq in y(t)
    (mean and linear trend removed together)."""
    w = 2 * np.pi * freq
    M = np.column_stack([np.ones_like(t), t, np.sin(w * t), np.cos(w * t)])
    c, *_ = np.linalg.lstsq(M, y, rcond=None)
    return float(np.hypot(c[2], c[3]))


def test_bed_pressure_drop_oscillates_at_driving_frequency(foam_env,
                                                           run_foam,
                                                           tmp_path):
    """A 5 cm bed shaken at 10 Hz, 2 mm (Gamma = 0.8): the bedMonitor
    pressure drop's strongest periodic component is at 10 Hz."""
    f = 10.0
    case = _small_bed(foam_env, tmp_path / "bed", end_time=0.4, f=f)
    prepare(case, run_foam)
    run_solver(case, run_foam)
    bm = bed_monitor(case)
    keep = bm["t"] > 0.1                 # skip the start-up period
    t, dp = bm["t"][keep], bm["dp"][keep]
    # scan from 5 Hz (1.5 cycles in the 0.3 s window) to 40 Hz
    freqs = np.arange(5.0, 40.0, 0.5)
    amps = np.array([_amplitude_at(t, dp, fr) for fr in freqs])
    peak = freqs[np.argmax(amps)]
    assert abs(peak - f) <= 1.0, f"peak at {peak} Hz, amplitudes {amps}"
    # the bed weight per area is rho_p alpha h g ~ 675 Pa; its vibrated
    # part is of order Gamma times that: demand a clear oscillation
    a_f = _amplitude_at(t, dp, f)
    assert a_f > 0.1 * np.mean(dp), (a_f, np.mean(dp))


@pytest.mark.mpi
def test_serial_and_two_ranks_agree_and_mass_conserved(foam_env, run_foam,
                                                       tmp_path):
    """Reduced vibrated bed, 100 steps: serial and 2-rank bedMonitor series
    agree; the solids mass is conserved."""
    runs = {}
    for n in (1, 2):
        case = _small_bed(foam_env, tmp_path / f"np{n}", end_time=0.02)
        prepare(case, run_foam, np_ranks=n)
        run_solver(case, run_foam, np_ranks=n)
        runs[n] = bed_monitor(case)
    s, p = runs[1], runs[2]
    assert len(s["t"]) == len(p["t"]) and len(s["t"]) >= 100
    dp_scale = np.mean(np.abs(s["dp"]))
    dp_err = np.abs(s["dp"] - p["dp"]).max() / dp_scale
    # stated tolerance: 0.1 % of the mean pressure drop (linear-solver
    # residuals differ with the partition; measured 2e-7)
    assert dp_err < 1e-3, f"dp serial vs 2 ranks: {dp_err:.3g}"
    np.testing.assert_allclose(p["Ms"], s["Ms"], rtol=1e-6)
    for r in (s, p):
        drift = np.abs(r["Ms"] - r["Ms"][0]).max() / r["Ms"][0]
        # stated tolerance: 1e-6 relative (measured 3e-7 over 250 steps)
        assert drift < 1e-6, f"solids mass drift {drift:.3g}"


def test_explicit_frictional_pressure_gradient_option(foam_env, run_foam,
                                                      tmp_path):
    """frictionalPressureGradient explicit (GuoBoyce, kinetic theory) on the
    reduced vibrated bed, 100 steps: it runs, conserves the solids, acts
    (the solution differs from implicit) and stays close to implicit for a
    bed that starts at rest (gamma-dot ~ 0, so the added term is small)."""
    lib = Path(foam_env["FOAM_USER_LIBBIN"]) / \
        "libvibroBedFrictionalStressModels.so"
    if not lib.exists():
        pytest.skip("libvibroBedFrictionalStressModels not built")
    res = {}
    for mode in ("implicit", "explicit"):
        case = write_case(tmp_path / mode, foam_env, BedCase(
            width=0.05, height=0.15, nx=10, ny=30, bed_height=0.05,
            alpha_bed=0.58, inlet_velocity=0.064, d_p=238e-6, end_time=0.02,
            delta_t=2e-4, frame=sinusoidal(4.5e-3, 5.0), bed_monitor=True,
            solve_energy=False, kinetic_theory="GuoBoyce", alpha_max=0.63,
            extra_libs=["libvibroBedFrictionalStressModels.so"]))
        fv = case / "system" / "fvSolution"
        fv.write_text(re.sub(r"(PIMPLE\s*\{)",
                             rf"\g<1>\n    frictionalPressureGradient {mode};",
                             fv.read_text(), count=1))
        prepare(case, run_foam)
        proc = run_solver(case, run_foam)
        if mode == "explicit":
            assert "Explicit frictional pressure gradient on phase " \
                   "particles" in proc.stdout
        res[mode] = bed_monitor(case)
    imp, exp = res["implicit"], res["explicit"]
    for r in (imp, exp):
        assert np.abs(r["Ms"] - r["Ms"][0]).max() / r["Ms"][0] < 1e-6
    diff = np.abs(exp["dp"] - imp["dp"]).max() / np.mean(imp["dp"])
    assert 0 < diff < 0.1, f"explicit vs implicit dp: {diff:.3g}"
