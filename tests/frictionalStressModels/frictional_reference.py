"""Independent reference values of the frictional-stress models (SPEC §3).

Written from the formulas in /work/shared/SPEC.md §3.1-3.3 (not from the C++),
so that the unit tests compare two implementations. SI units throughout.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DELTA = 0.01           # alpha_max - delta: start of the upper branch
SCHAEFFER_C = 1e24     # [Pa]
SCHAEFFER_M = 10.0
N_COMPACTION = 1.03
TRANSITION = 1e4       # slope of the atan transition factor
MU_MAX = 100.0         # [Pa s]
RATE_MIN = 1e-12       # floor of zeta and gammaDot in denominators [1/s]


@dataclass(frozen=True)
class State:
    divU: float
    SS: float          # S:S
    gammaDot: float    # sqrt(2 S:S)
    zeta: float        # sqrt(Theta/d^2 + S:S)
    d: float
    rho: float


def state(G: np.ndarray, Theta: float, d: float, rho: float) -> State:
    """State from the velocity gradient G_ij = du_i/dx_j."""
    D = 0.5 * (G + G.T)
    tr = float(np.trace(D))
    SS = max(float(np.sum(D * D)) - tr * tr / 3.0, 0.0)
    return State(tr, SS, math.sqrt(2 * SS), math.sqrt(Theta / d**2 + SS), d, rho)


def gradient(gamma_dot: float, div_u: float) -> np.ndarray:
    """Simple shear du_x/dy = gammaDot plus an isotropic expansion div_u."""
    G = np.eye(3) * div_u / 3.0
    G[0, 1] = gamma_dot
    return G


# --- critical-state pressures P_c and dP_c/dalpha (frozen strain rate) -------

def pc_guo_boyce(a: float, s: State, a_minf: float, a_max: float) -> tuple[float, float]:
    if a <= a_minf:
        return 0.0, 0.0
    K = s.rho * ((a_max - a_minf) * s.gammaDot * s.d) ** 2
    if a <= a_max - DELTA:
        x = TRANSITION * (a - a_minf)
        nt = 2 / math.pi * math.atan(x)
        gap = a_max - a
        return (K * nt / gap**2,
                K * ((2 / math.pi) * TRANSITION / (1 + x * x) / gap**2 + 2 * nt / gap**3))
    e = a - a_max + DELTA
    return K / DELTA**2 + SCHAEFFER_C * e**SCHAEFFER_M, SCHAEFFER_C * SCHAEFFER_M * e ** (SCHAEFFER_M - 1)


def pc_srivastava_sundaresan(a: float, s: State, a_minf: float, a_max: float,
                             Fr: float = 0.05, r: float = 2.0, p: float = 5.0) -> tuple[float, float]:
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


def pc_schaeffer(a: float, s: State, a_minf: float, a_max: float) -> tuple[float, float]:
    if a <= a_max:
        return 0.0, 0.0
    e = a - a_max
    return SCHAEFFER_C * e**SCHAEFFER_M, SCHAEFFER_C * SCHAEFFER_M * e ** (SCHAEFFER_M - 1)


CRITICAL = {
    "GuoBoyce": pc_guo_boyce,
    "SrivastavaSundaresan": pc_srivastava_sundaresan,
    "SchaefferAlphaMax": pc_schaeffer,
}


# --- P_f, P_f', mu_f -------------------------------------------------------

def values(model: str, a: float, s: State, a_minf: float, a_max: float,
           phi_deg: float = 28.5) -> dict[str, float]:
    """Pc, Pf, PfPrime, muf [Pa s], nuf = muf/(rho alpha) [m^2/s], ratio."""
    sin_phi = math.sin(math.radians(phi_deg))
    pc, pc_prime = CRITICAL[model](a, s, a_minf, a_max)
    if model == "SchaefferAlphaMax":
        ratio, capped = 1.0, False
        pf = pc
        mu = pf * sin_phi / max(s.gammaDot, RATE_MIN) if pf > 0 else 0.0
    else:
        n = math.sqrt(3) / (2 * sin_phi) if s.divU >= 0 else N_COMPACTION
        zeta = max(s.zeta, RATE_MIN)
        X = s.divU / (math.sqrt(2) * n * sin_phi * zeta)
        capped = False
        if X >= 1:
            ratio = 0.0
        else:
            ratio = (1 - X) ** (n - 1)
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
