"""Homogeneous-bed stability estimate (vibrobed.homogeneous) against closed-form answers."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from vibrobed import closures, homogeneous
from vibrobed.cli import main
from vibrobed.errors import VibrobedError


def test_suspension_velocity_matches_the_viscous_ergun_limit():
    # 50 um particles: Re_p << 1, the Ergun inertial term is negligible, so
    # 150 a^2 mu/(eps d^2) * U/eps = a eps (rho_p - rho_g) g  gives U = eps^3 drho g d^2 / (150 a mu)
    material = homogeneous.BedMaterial(d_p=50e-6)
    for alpha in (0.45, 0.55, 0.6):
        eps = 1 - alpha
        expected = eps**3 * (2500 - 1.2) * 9.81 * 50e-6**2 / (150 * alpha * 1.8e-5)
        assert homogeneous.suspension_velocity(material, alpha) == pytest.approx(expected, rel=2e-3)


def test_kinematic_wave_speed_of_the_viscous_limit():
    # U ~ eps^3/alpha  =>  u_k = -alpha dU/dalpha = U (3 alpha/eps + 1)
    material = homogeneous.BedMaterial(d_p=50e-6)
    speeds = homogeneous.wave_speeds(material, 0.55)
    assert speeds.u_k == pytest.approx(speeds.superficial_u * (3 * 0.55 / 0.45 + 1), rel=5e-3)


def test_elastic_wave_speed_is_the_srivastava_sundaresan_slope():
    material = homogeneous.BedMaterial(model="SrivastavaSundaresan")
    alpha, a_minf, a_max = 0.56, 0.5, 0.63
    slope = 0.05 * (2 * (alpha - a_minf) / (a_max - alpha) ** 5 + 5 * (alpha - a_minf) ** 2 / (a_max - alpha) ** 6)
    speeds = homogeneous.wave_speeds(material, alpha)
    assert speeds.elastic_modulus == pytest.approx(slope, rel=1e-4)
    assert speeds.u_e == pytest.approx(math.sqrt(slope / 2500), rel=1e-4)


def test_dispersion_roots_and_limits():
    material = homogeneous.BedMaterial()
    speeds = homogeneous.wave_speeds(material, 0.59)
    assert speeds.u_e == 0.0  # no rate-independent pressure below alpha_max - delta
    k = np.array([100.0, 1e3, 1e4, 4e4])
    rate = homogeneous.growth_rate(speeds, k)
    # the returned rate is the real part of a root of s^2 + s/tau + i k u_k/tau = 0
    for kk, s_real in zip(k, rate):
        roots = np.roots([1.0, 1.0 / speeds.tau, 1j * kk * speeds.u_k / speeds.tau])
        assert s_real == pytest.approx(max(roots.real), rel=1e-9)
    assert np.all(np.diff(rate) > 0)  # ill-posed without pressure or viscosity: shorter grows faster
    # short waves: Re s -> sqrt(k u_k/(2 tau)) - 1/(2 tau), unbounded like sqrt(k)
    asymptote = math.sqrt(k[3] * speeds.u_k / (2 * speeds.tau)) - 0.5 / speeds.tau
    assert rate[3] == pytest.approx(asymptote, rel=0.02)
    # a viscosity selects a finite fastest wavelength, longer for a larger viscosity
    short, _ = homogeneous.most_unstable_wavelength(speeds, nu=1e-5)
    long, _ = homogeneous.most_unstable_wavelength(speeds, nu=3e-4)
    assert 1e-4 < short < long < 0.1


def test_a_stable_bed_damps_every_wave():
    material = homogeneous.BedMaterial(model="SrivastavaSundaresan")
    speeds = homogeneous.wave_speeds(material, 0.57)
    assert speeds.stable
    assert np.all(homogeneous.growth_rate(speeds, np.geomspace(1, 1e5, 50)) < 0)


@pytest.mark.parametrize("model", ["GuoBoyce", "SrivastavaSundaresan", "SchaefferAlphaMax"])
def test_onset_brackets_the_wallis_criterion(model):
    material = homogeneous.BedMaterial(model=model)
    onset = homogeneous.bubbling_onset(material, resolution=5e-4)
    assert onset.alpha_onset is not None and onset.alpha_onset < onset.alpha_pack
    assert not homogeneous.wave_speeds(material, onset.alpha_onset).stable
    assert homogeneous.wave_speeds(material, onset.alpha_onset + 5e-4).stable
    # the packed bed carries its weight: P_s(alpha_pack) = drho g alpha h
    weight = (2500 - 1.2) * 9.81 * onset.alpha_pack * 0.1
    assert homogeneous.particle_pressure(material, onset.alpha_pack) == pytest.approx(weight, rel=1e-3)


def test_only_a_rate_independent_pressure_delays_the_onset():
    guo = homogeneous.bubbling_onset(homogeneous.BedMaterial(model="GuoBoyce"))
    ss = homogeneous.bubbling_onset(homogeneous.BedMaterial(model="SrivastavaSundaresan"))
    assert guo.onset_ratio < 1.1  # P_c ~ gammaDot^2 vanishes in the uniform state
    assert ss.onset_ratio > 1.3  # Fr (a - a_minf)^2/(a_max - a)^5 holds the bed up


def test_bad_material_is_refused():
    with pytest.raises(VibrobedError):
        homogeneous.BedMaterial(model="nonsense")
    with pytest.raises(VibrobedError):
        homogeneous.BedMaterial(alpha_min_friction=0.7)


def test_closure_drag_switches_continuously_enough_at_eps_08():
    below = closures.gidaspow_drag(0.2001, 0.5, 238e-6, 1.2, 1.8e-5)
    above = closures.gidaspow_drag(0.1999, 0.5, 238e-6, 1.2, 1.8e-5)
    assert 0.5 < below / above < 2.0  # Gidaspow's switch is discontinuous but of order one


def test_cli_prints_the_onset_and_writes_json(tmp_path, capsys):
    out = tmp_path / "waves.json"
    assert main(["wave-speeds", "--model", "GuoBoyce", "--viscosity", "0.5", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "unstable (u_e < u_k)" in text and "U_mf" in text
    data = json.loads(out.read_text())
    assert data["onset"]["onset_ratio"] < 1.1 and len(data["rows"]) > 5
