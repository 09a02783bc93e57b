"""vibroBed: closed-form quantities the case generator records.

Minimum fluidization velocity (Wen & Yu 1966; Ergun 1952), the vibration
strength Gamma = A (2 pi f)^2 / g (SPEC section 2) and the resonance frequency
of the analytical model, f_r* = (1/2 pi) sqrt(g/h (1 + eps)/(1 - eps)) (SPEC
section 4, Eq. 1).  Pure functions, SI units.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import math

G = 9.81                 # [m/s^2] gravitational acceleration used throughout
R_UNIVERSAL = 8314.47    # [J/(kmol K)]


def archimedes(d_p: float, rho_p: float, rho_g: float, mu_g: float, g: float = G) -> float:
    """Archimedes number Ar = rho_g (rho_p - rho_g) g d_p^3 / mu_g^2."""
    return rho_g * (rho_p - rho_g) * g * d_p**3 / mu_g**2


def umf_wen_yu(d_p: float, rho_p: float, rho_g: float, mu_g: float, g: float = G) -> float:
    """Wen-Yu: Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7, Umf = Re_mf mu_g / (rho_g d_p)."""
    ar = archimedes(d_p, rho_p, rho_g, mu_g, g)
    re_mf = math.sqrt(33.7**2 + 0.0408 * ar) - 33.7
    return re_mf * mu_g / (rho_g * d_p)


def umf_ergun(d_p: float, rho_p: float, rho_g: float, mu_g: float, voidage: float,
              sphericity: float = 1.0, g: float = G) -> float:
    """Ergun at incipient fluidization (bed weight = pressure drop), solved for Re_mf:

    1.75/(eps^3 phi) Re^2 + 150 (1 - eps)/(eps^3 phi^2) Re = Ar
    """
    ar = archimedes(d_p, rho_p, rho_g, mu_g, g)
    a = 1.75 / (voidage**3 * sphericity)
    b = 150.0 * (1.0 - voidage) / (voidage**3 * sphericity**2)
    re_mf = (-b + math.sqrt(b * b + 4.0 * a * ar)) / (2.0 * a)
    return re_mf * mu_g / (rho_g * d_p)


def gamma(amplitude: float, frequency: float, g: float = G) -> float:
    """Dimensionless vibration strength Gamma = A (2 pi f)^2 / g."""
    return amplitude * (2.0 * math.pi * frequency) ** 2 / g


def resonance_frequency(h: float, eps_s: float, g: float = G) -> float:
    """SPEC section 4 Eq. 1: f_r* = (1/2 pi) sqrt(g/h (1 + eps_s)/(1 - eps_s))."""
    return math.sqrt(g / h * (1.0 + eps_s) / (1.0 - eps_s)) / (2.0 * math.pi)


def gas_temperature(p: float, rho: float, molar_mass: float) -> float:
    """Temperature at which a perfect gas of molar mass [kg/kmol] has density rho at p."""
    return p * molar_mass / (R_UNIVERSAL * rho)
