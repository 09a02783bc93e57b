"""vibroBed: the two-fluid closures the toolkit implements, as plain Python.

One place for the constitutive formulas that the C++ libraries implement, so
that analyses (the homogeneous-bed stability estimate) and the tests of the C++
models share one independent implementation.  Written from the equations in
the literature, not from any code.  SI units; scalars in, scalars out.

Drag (Gidaspow 1994: Ergun 1952 below a gas fraction of 0.8, Wen & Yu 1966 above)

    eps_g <= 0.8:  beta = 150 a^2 mu/(eps_g d^2) + 1.75 a rho_g |u_r|/d
    eps_g >  0.8:  beta = 3/4 C_d a eps_g rho_g |u_r|/d eps_g^-2.65,
                   C_d = 24/Re (1 + 0.15 Re^0.687) (Re < 1000), 0.44 above,
                   Re = eps_g rho_g |u_r| d/mu

Kinetic theory (Lun et al. 1984 pressure, Sinclair & Jackson 1989 radial
distribution, evaluated at min(a, alpha_min_friction) as OpenFOAM v1912 does)

    p_kin = rho_p a Theta (1 + 2 (1 + e) a g0),  g0 = 1/(1 - (a/a_max)^(1/3))

Frictional critical-state pressures P_c (docs/models): Schaeffer (switched on at
a_max), Srivastava & Sundaresan (2003, Johnson & Jackson form, linear above
a_max - delta) and Guo & Boyce (the paper's dilation law); the dilatancy ratio
P_f/P_c and the frictional viscosity follow Srivastava & Sundaresan.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DELTA = 0.01  # a_max - delta: start of the upper (over-packing) branch
SCHAEFFER_C = 1e24  # [Pa]
SCHAEFFER_M = 10.0
N_COMPACTION = 1.03
TRANSITION = 1e4  # slope of Guo-Boyce's atan transition factor
MU_MAX = 100.0  # [Pa s] frictional-viscosity cap (as MFiX)
RATE_MIN = 1e-12  # floor of zeta and gammaDot in denominators [1/s]


# --- drag --------------------------------------------------------------------

def gidaspow_drag(alpha_s: float, slip: float, d_p: float, rho_g: float, mu_g: float) -> float:
    """Gidaspow's interphase momentum-exchange coefficient beta [kg/(m^3 s)]."""
    eps_g = 1.0 - alpha_s
    slip = abs(slip)
    if eps_g <= 0.8:
        return 150.0 * alpha_s**2 * mu_g / (eps_g * d_p**2) + 1.75 * alpha_s * rho_g * slip / d_p
    reynolds = max(eps_g * rho_g * slip * d_p / mu_g, 1e-12)
    cd = 24.0 / reynolds * (1.0 + 0.15 * reynolds**0.687) if reynolds < 1000.0 else 0.44
    return 0.75 * cd * alpha_s * eps_g * rho_g * slip / d_p * eps_g**-2.65


# --- kinetic theory ------------------------------------------------------------

def radial_distribution(alpha: float, alpha_max: float, alpha_min_friction: float | None = None) -> float:
    """Sinclair & Jackson g0; capped at alpha_min_friction when given (OpenFOAM v1912)."""
    a = alpha if alpha_min_friction is None else min(alpha, alpha_min_friction)
    return 1.0 / (1.0 - (a / alpha_max) ** (1.0 / 3.0))


def kinetic_pressure(alpha: float, theta: float, rho_p: float, e: float, alpha_max: float,
                     alpha_min_friction: float | None = None) -> float:
    """Lun et al. granular pressure [Pa] at granular temperature theta [m^2/s^2]."""
    g0 = radial_distribution(alpha, alpha_max, alpha_min_friction)
    return rho_p * alpha * theta * (1.0 + 2.0 * (1.0 + e) * alpha * g0)


# --- frictional stress ---------------------------------------------------------

@dataclass(frozen=True)
class StrainState:
    """Local deformation: div u, S:S, gammaDot = sqrt(2 S:S), zeta = sqrt(Theta/d^2 + S:S)."""

    divU: float
    SS: float
    gammaDot: float
    zeta: float
    d: float
    rho: float


def strain_state(grad_u: np.ndarray, theta: float, d: float, rho: float) -> StrainState:
    """State from the velocity gradient G_ij = du_i/dx_j."""
    rate = 0.5 * (grad_u + grad_u.T)
    trace = float(np.trace(rate))
    ss = max(float(np.sum(rate * rate)) - trace * trace / 3.0, 0.0)
    return StrainState(trace, ss, math.sqrt(2 * ss), math.sqrt(theta / d**2 + ss), d, rho)


def shear_gradient(gamma_dot: float, div_u: float) -> np.ndarray:
    """Simple shear du_x/dy = gammaDot plus an isotropic expansion div_u."""
    grad_u = np.eye(3) * div_u / 3.0
    grad_u[0, 1] = gamma_dot
    return grad_u


def pc_guo_boyce(a: float, s: StrainState, a_minf: float, a_max: float) -> tuple[float, float]:
    """Guo-Boyce critical-state pressure and its slope at frozen strain rate."""
    if a <= a_minf:
        return 0.0, 0.0
    k = s.rho * ((a_max - a_minf) * s.gammaDot * s.d) ** 2
    if a <= a_max - DELTA:
        x = TRANSITION * (a - a_minf)
        nt = 2 / math.pi * math.atan(x)
        gap = a_max - a
        return (k * nt / gap**2,
                k * ((2 / math.pi) * TRANSITION / (1 + x * x) / gap**2 + 2 * nt / gap**3))
    excess = a - a_max + DELTA
    return k / DELTA**2 + SCHAEFFER_C * excess**SCHAEFFER_M, SCHAEFFER_C * SCHAEFFER_M * excess ** (SCHAEFFER_M - 1)


def pc_srivastava_sundaresan(a: float, s: StrainState, a_minf: float, a_max: float,
                             Fr: float = 0.05, r: float = 2.0, p: float = 5.0) -> tuple[float, float]:
    """Johnson-Jackson form, continued linearly above a_max - delta."""
    def power(x: float) -> tuple[float, float]:
        return (Fr * (x - a_minf) ** r / (a_max - x) ** p,
                Fr * (r * (x - a_minf) ** (r - 1) / (a_max - x) ** p
                      + p * (x - a_minf) ** r / (a_max - x) ** (p + 1)))
    if a <= a_minf:
        return 0.0, 0.0
    a_s = a_max - DELTA
    if a <= a_s:
        return power(a)
    pc0, slope = power(a_s)
    return pc0 + slope * (a - a_s), slope


def pc_schaeffer(a: float, s: StrainState, a_minf: float, a_max: float) -> tuple[float, float]:
    """Schaeffer's over-packing pressure, switched on at a_max."""
    if a <= a_max:
        return 0.0, 0.0
    excess = a - a_max
    return SCHAEFFER_C * excess**SCHAEFFER_M, SCHAEFFER_C * SCHAEFFER_M * excess ** (SCHAEFFER_M - 1)


CRITICAL_PRESSURE = {
    "GuoBoyce": pc_guo_boyce,
    "SrivastavaSundaresan": pc_srivastava_sundaresan,
    "SchaefferAlphaMax": pc_schaeffer,
}


def frictional_values(model: str, a: float, s: StrainState, a_minf: float, a_max: float,
                      phi_deg: float = 28.5) -> dict[str, float | bool]:
    """Pc, Pf, PfPrime, muf [Pa s], nuf = muf/(rho a) [m^2/s], ratio Pf/Pc, capped."""
    sin_phi = math.sin(math.radians(phi_deg))
    pc, pc_prime = CRITICAL_PRESSURE[model](a, s, a_minf, a_max)
    capped = False
    if model == "SchaefferAlphaMax":
        ratio = 1.0
        pf = pc
        mu = pf * sin_phi / max(s.gammaDot, RATE_MIN) if pf > 0 else 0.0
    else:
        n = math.sqrt(3) / (2 * sin_phi) if s.divU >= 0 else N_COMPACTION
        zeta = max(s.zeta, RATE_MIN)
        x = s.divU / (math.sqrt(2) * n * sin_phi * zeta)
        if x >= 1:
            ratio = 0.0
        else:
            ratio = (1 - x) ** (n - 1)
            cap = (n / (n - 1)) ** (n - 1)
            if ratio > cap:
                ratio, capped = cap, True
        pf = ratio * pc
        if pf > 0 and not capped:
            mu = math.sqrt(2) * pf * sin_phi * (n - (n - 1) * ratio ** (1 / (n - 1))) / (2 * zeta)
        else:
            mu = 0.0
    mu = min(max(mu, 0.0), MU_MAX)
    return {
        "Pc": pc, "Pf": pf, "PfPrime": ratio * pc_prime, "muf": mu,
        "nuf": mu / (s.rho * a) if a > 0 else 0.0, "ratio": ratio, "capped": capped,
    }
