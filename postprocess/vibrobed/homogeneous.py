"""vibroBed: is the homogeneously expanded bed stable?  Wave speeds of the two-fluid closures.

A gas-fluidized bed above U_mf either expands homogeneously or bubbles.  For
the two-fluid model the answer follows from the linear stability of the
uniform state (Jackson 1963; Wallis 1969; Jackson 2000, ch. 5): a 1D voidage
perturbation exp(ikz + st) of a bed at solids fraction a obeys

    s^2 + s (1/tau + nu k^2) + i k u_k/tau + k^2 u_e^2 = 0

with
    U_h(a)  the superficial gas velocity that suspends the bed at a (drag = buoyant weight),
    u_k = -a dU_h/da                      kinematic (continuity) wave speed,
    u_e = sqrt(E / rho_p),  E = dP_s/da   elastic (dynamic) wave speed of the
                                          particle pressure P_s (kinetic + frictional),
    tau = a rho_p / (d(beta u_r)/dU)      drag relaxation time,
    nu  = mu_s / (a rho_p)                kinematic particle viscosity.

The bed is stable (expands homogeneously) when u_e > u_k (Wallis' criterion).
With u_e = 0 and nu = 0 the growth rate grows without bound as sqrt(k): the
most unstable wave is the shortest one the mesh carries, so the outcome
depends on the cell size.  A particle viscosity selects a finite wavelength.

Everything here is evaluated on the uniform state, where the strain rate is
zero: a strain-rate dependent pressure (Guo-Boyce's P_c ~ gammaDot^2) then
contributes nothing unless a representative strain rate is given.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import closures
from .errors import VibrobedError
from .theory import GRAVITY

FRICTIONAL_MODELS = tuple(closures.CRITICAL_PRESSURE)


@dataclass(frozen=True)
class BedMaterial:
    """Particles, gas and the closures of a two-fluid case (SI units)."""

    d_p: float = 238e-6
    rho_p: float = 2500.0
    rho_g: float = 1.2
    mu_g: float = 1.8e-5
    alpha_max: float = 0.63
    alpha_min_friction: float = 0.5
    restitution: float = 0.9
    phi_deg: float = 28.5
    model: str = "GuoBoyce"
    strain_rate: float = 0.0  # representative gammaDot for strain-rate dependent P_c [1/s]
    theta: float = 0.0  # granular temperature of the uniform state [m^2/s^2]
    g: float = GRAVITY

    def __post_init__(self) -> None:
        if self.model not in FRICTIONAL_MODELS:
            raise VibrobedError(f"unknown frictional model '{self.model}' (one of {', '.join(FRICTIONAL_MODELS)})")
        if not 0 < self.alpha_min_friction < self.alpha_max < 1:
            raise VibrobedError("need 0 < alpha_min_friction < alpha_max < 1")
        for name in ("d_p", "rho_p", "rho_g", "mu_g", "g"):
            if getattr(self, name) <= 0:
                raise VibrobedError(f"{name} must be positive")
        if self.strain_rate < 0 or self.theta < 0:
            raise VibrobedError("strain_rate and theta must not be negative")


def drag_force(material: BedMaterial, alpha: float, superficial_u: float) -> float:
    """Drag per unit bed volume [N/m^3] on resting particles at superficial gas velocity U."""
    eps = 1.0 - alpha
    slip = superficial_u / eps
    return closures.gidaspow_drag(alpha, slip, material.d_p, material.rho_g, material.mu_g) * slip


def suspension_velocity(material: BedMaterial, alpha: float) -> float:
    """U_h(a): superficial velocity whose drag carries the buoyant weight of a bed at a [m/s]."""
    if not 0 < alpha < 1:
        raise VibrobedError(f"solids fraction must lie in (0, 1), got {alpha}")
    weight = alpha * (1 - alpha) * (material.rho_p - material.rho_g) * material.g
    low, high = 0.0, 1.0
    while drag_force(material, alpha, high) < weight:
        high *= 2.0
        if high > 1e4:
            raise VibrobedError("no suspension velocity below 1e4 m/s")
    for _ in range(80):  # drag grows monotonically with U: bisection
        mid = 0.5 * (low + high)
        if drag_force(material, alpha, mid) < weight:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)


def particle_pressure(material: BedMaterial, alpha: float) -> float:
    """Kinetic + frictional particle pressure of the uniform state [Pa]."""
    state = closures.strain_state(closures.shear_gradient(material.strain_rate, 0.0), material.theta,
                                  material.d_p, material.rho_p)
    frictional = closures.frictional_values(material.model, alpha, state, material.alpha_min_friction,
                                            material.alpha_max, material.phi_deg)["Pf"]
    kinetic = closures.kinetic_pressure(alpha, material.theta, material.rho_p, material.restitution,
                                        material.alpha_max, material.alpha_min_friction)
    return float(kinetic + frictional)


def _derivative(function, x: float, step: float) -> float:
    return (function(x + step) - function(x - step)) / (2 * step)


@dataclass(frozen=True)
class WaveSpeeds:
    alpha: float
    superficial_u: float  # U_h [m/s]
    u_k: float  # kinematic wave speed [m/s]
    u_e: float  # elastic wave speed [m/s]
    elastic_modulus: float  # dP_s/da [Pa]
    tau: float  # drag relaxation time [s]

    @property
    def stable(self) -> bool:
        return self.u_e > self.u_k


def wave_speeds(material: BedMaterial, alpha: float, step: float = 1e-5) -> WaveSpeeds:
    """u_k, u_e and tau of the uniform bed at solids fraction a."""
    u_h = suspension_velocity(material, alpha)
    u_k = -alpha * _derivative(lambda a: suspension_velocity(material, a), alpha, step)
    modulus = max(_derivative(lambda a: particle_pressure(material, a), alpha, step), 0.0)
    d_drag_du = _derivative(lambda u: drag_force(material, alpha, u), u_h, max(1e-6, 1e-4 * u_h))
    return WaveSpeeds(alpha, u_h, u_k, math.sqrt(modulus / material.rho_p), modulus,
                      alpha * material.rho_p / d_drag_du)


def growth_rate(speeds: WaveSpeeds, wavenumber: np.ndarray, nu: float = 0.0) -> np.ndarray:
    """Largest real part of s(k) of the dispersion relation [1/s] (vectorised over k)."""
    k = np.asarray(wavenumber, dtype=float)
    b = 1.0 / speeds.tau + nu * k**2
    c = 1j * k * speeds.u_k / speeds.tau + k**2 * speeds.u_e**2
    root = np.sqrt(b**2 - 4 * c + 0j)
    return np.maximum(((-b + root) / 2).real, ((-b - root) / 2).real)


def most_unstable_wavelength(speeds: WaveSpeeds, nu: float, shortest: float = 1e-4,
                             longest: float = 1.0) -> tuple[float, float]:
    """(wavelength [m], growth rate [1/s]) of the fastest mode between shortest and longest."""
    wavelengths = np.geomspace(shortest, longest, 600)
    rates = growth_rate(speeds, 2 * np.pi / wavelengths, nu)
    best = int(np.argmax(rates))
    return float(wavelengths[best]), float(rates[best])


@dataclass(frozen=True)
class BubblingOnset:
    alpha_pack: float  # where the settled bed's particle pressure carries its weight
    umf: float  # U_h at alpha_pack [m/s]
    alpha_onset: float | None  # densest alpha at which the uniform bed is unstable (None: stable to alpha_minf... 0.3)
    u_onset: float | None  # U_h there [m/s]

    @property
    def onset_ratio(self) -> float | None:
        return None if self.u_onset is None else self.u_onset / self.umf


def packed_fraction(material: BedMaterial, bed_height: float) -> float:
    """Solids fraction at which the particle pressure carries the weight of a settled bed of height h."""
    def excess(a: float) -> float:
        return particle_pressure(material, a) - (material.rho_p - material.rho_g) * material.g * a * bed_height
    low, high = material.alpha_min_friction, material.alpha_max + 0.05
    if excess(high) < 0:
        return high
    for _ in range(80):
        mid = 0.5 * (low + high)
        if excess(mid) < 0:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)


def bubbling_onset(material: BedMaterial, bed_height: float = 0.1, alpha_low: float = 0.3,
                   resolution: float = 5e-4) -> BubblingOnset:
    """Scan from the packed state downwards for the first alpha where u_e < u_k (Wallis)."""
    alpha_pack = packed_fraction(material, bed_height)
    umf = suspension_velocity(material, alpha_pack)
    for alpha in np.arange(alpha_pack - resolution, alpha_low, -resolution):
        speeds = wave_speeds(material, float(alpha))
        if not speeds.stable:
            return BubblingOnset(alpha_pack, umf, float(alpha), speeds.superficial_u)
    return BubblingOnset(alpha_pack, umf, None, None)


def table(material: BedMaterial, alphas: np.ndarray, umf: float,
          viscosity: float = 0.0) -> list[dict[str, float | bool]]:
    """Rows of alpha, U_h/U_mf, u_k, u_e, stable, fastest wavelength and growth rate.

    ``viscosity`` is the particle-phase dynamic viscosity mu_s [Pa s]; nu = mu_s/(alpha rho_p).
    """
    rows = []
    for alpha in alphas:
        speeds = wave_speeds(material, float(alpha))
        nu = viscosity / (float(alpha) * material.rho_p)
        wavelength, rate = most_unstable_wavelength(speeds, nu)
        rows.append({
            "alpha": float(alpha), "U": speeds.superficial_u, "U_Umf": speeds.superficial_u / umf,
            "u_k": speeds.u_k, "u_e": speeds.u_e, "dPs_dalpha": speeds.elastic_modulus, "tau": speeds.tau,
            "stable": speeds.stable, "fastest_wavelength": wavelength, "fastest_growth_rate": rate,
        })
    return rows


# --- command line: vibrobed wave-speeds -------------------------------------------

def add_parser(sub) -> None:
    """Register ``vibrobed wave-speeds`` on the subcommand table of the main parser."""
    from pathlib import Path

    p = sub.add_parser(
        "wave-speeds", help="linear stability of the homogeneous bed for the two-fluid closures",
        description="Kinematic and elastic wave speeds of the uniformly expanded bed (Wallis' criterion), the "
                    "onset of instability in U/U_mf and the fastest-growing voidage wave, for the drag, kinetic "
                    "theory and frictional closures of vibratedTwoPhaseEulerFoam.")
    p.add_argument("--model", default="GuoBoyce", choices=FRICTIONAL_MODELS, help="frictional stress model")
    p.add_argument("--dp", type=float, default=238e-6, help="particle diameter [m] (default 238e-6)")
    p.add_argument("--rhop", type=float, default=2500.0, help="particle density [kg/m3] (default 2500)")
    p.add_argument("--rhog", type=float, default=1.2, help="gas density [kg/m3] (default 1.2)")
    p.add_argument("--mug", type=float, default=1.8e-5, help="gas viscosity [Pa s] (default 1.8e-5)")
    p.add_argument("--alpha-max", type=float, default=0.63, help="alphaMax (default 0.63)")
    p.add_argument("--alpha-min-friction", type=float, default=0.5, help="alphaMinFriction (default 0.5)")
    p.add_argument("--strain-rate", type=float, default=0.0,
                   help="representative strain rate for strain-rate dependent P_c [1/s] (default 0: uniform bed)")
    p.add_argument("--theta", type=float, default=0.0, help="granular temperature [m2/s2] (default 0)")
    p.add_argument("--viscosity", type=float, default=0.0,
                   help="particle-phase dynamic viscosity for the fastest wavelength [Pa s] (default 0)")
    p.add_argument("--h0", type=float, default=0.1, help="settled bed height for the packed state [m]")
    p.add_argument("--json", type=Path, help="also write the table and onset as JSON here")
    p.set_defaults(handler=cmd_wave_speeds)


def cmd_wave_speeds(args) -> int:
    from .report import write_json

    material = BedMaterial(d_p=args.dp, rho_p=args.rhop, rho_g=args.rhog, mu_g=args.mug,
                           alpha_max=args.alpha_max, alpha_min_friction=args.alpha_min_friction,
                           model=args.model, strain_rate=args.strain_rate, theta=args.theta)
    onset = bubbling_onset(material, args.h0)
    alphas = np.round(np.arange(onset.alpha_pack, 0.449, -0.01), 4)
    rows = table(material, alphas, onset.umf, args.viscosity)
    print(f"{args.model}: settled bed at alpha = {onset.alpha_pack:.4f}, U_mf = {onset.umf:.4f} m/s (Gidaspow drag)")
    if onset.alpha_onset is None:
        print("uniform bed stable (u_e > u_k) down to alpha = 0.3")
    else:
        print(f"uniform bed unstable (u_e < u_k) from alpha = {onset.alpha_onset:.4f}, "
              f"U = {onset.u_onset:.4f} m/s = {onset.onset_ratio:.3f} U_mf")
    print(f"{'alpha':>7} {'U/Umf':>6} {'u_k m/s':>8} {'u_e m/s':>9} {'stable':>6} "
          f"{'lambda mm':>9} {'growth 1/s':>10}")
    for row in rows:
        print(f"{row['alpha']:7.4f} {row['U_Umf']:6.3f} {row['u_k']:8.4f} {row['u_e']:9.3g} "
              f"{'yes' if row['stable'] else 'no':>6} {1e3 * row['fastest_wavelength']:9.2f} "
              f"{row['fastest_growth_rate']:10.1f}")
    if args.json:
        write_json(args.json, {"material": material.__dict__, "onset": {**onset.__dict__,
                                                                        "onset_ratio": onset.onset_ratio},
                               "viscosity": args.viscosity, "rows": rows})
    return 0
