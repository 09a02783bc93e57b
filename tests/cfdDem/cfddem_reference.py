"""vibroBed tests/cfdDem: readers of probes and LIGGGHTS text dumps, and independent Python
forms of the drag laws the CFD-DEM tests compare the solver with.

The case writer is ``vibrobed.stability.cfddem_case`` (shared with the stability scenes and the
coupling benchmark); OpenFOAM fields are read with ``vibrobed.readers.read_internal_field``.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from vibrobed.theory import GRAVITY, ergun_pressure_gradient


# ---------------------------------------------------------------- readers
def read_probes(case: Path, field: str) -> tuple[np.ndarray, np.ndarray]:
    """Time and values (one column per probe) of probes/<t>/<field>, all restarts."""
    rows: dict[float, list[float]] = {}
    for path in sorted((Path(case) / "postProcessing" / "probes").glob(f"*/{field}")):
        for line in path.read_text().splitlines():
            if not line.strip() or line.startswith("#"):
                continue
            clean = line.replace("(", " ").replace(")", " ").split()
            rows[float(clean[0])] = [float(v) for v in clean[1:]]
    t = np.array(sorted(rows))
    return t, np.array([rows[k] for k in t])


def read_text_dump(path: Path) -> np.ndarray:
    """Rows (id x y z vx vy vz radius) of a LIGGGHTS 'dump custom' text file."""
    lines = Path(path).read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return np.array([[float(v) for v in l.split()] for l in lines[start:] if l.strip()])


def ergun_gradient(eps: float, u: float, d: float, mu: float = 1.8e-5, rho: float = 1.2) -> float:
    """Ergun pressure gradient [Pa/m] for superficial velocity u (vibrobed.theory)."""
    return float(ergun_pressure_gradient(u, d, eps, rho, mu))


def terminal_velocity(coeff, d: float, rho_p: float, eps: float = 1.0, rho: float = 1.2,
                      mu: float = 1.8e-5, g: float = GRAVITY) -> float:
    """Slip speed w where coeff(eps, d, w) * w = (rho_p - rho) g V (bisection)."""
    weight = (rho_p - rho) * g * math.pi / 6 * d**3
    lo, hi = 1e-9, 100.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if coeff(eps, d, mid, rho, mu) * mid > weight:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


# independent Python forms of the three drag laws, per-particle coefficient [kg/s]
def c_gidaspow(eps, d, w, rho, mu):
    vp = math.pi / 6 * d**3
    if eps < 0.8:
        return vp * (150 * (1 - eps) * mu / (eps * d * d) + 1.75 * rho * w / d)
    re = eps * rho * w * d / mu
    cd = 24 / re * (1 + 0.15 * re**0.687) if re < 1000 else 0.44
    return vp * 0.75 * cd * w * eps * rho / d * eps**-2.65


def c_difelice(eps, d, w, rho, mu):
    re = eps * rho * w * d / mu
    chi = 3.7 - 0.65 * math.exp(-0.5 * (1.5 - math.log10(re)) ** 2)
    cd = (0.63 + 4.8 / math.sqrt(re)) ** 2
    return 0.5 * cd * w * rho * math.pi * d * d / 4 * eps ** (2 - chi)


def c_beetstra(eps, d, w, rho, mu):
    phi = 1 - eps
    re = eps * rho * w * d / mu
    f = (10 * phi / eps**2 + eps**2 * (1 + 1.5 * math.sqrt(phi))
         + 0.413 * re / (24 * eps**2) * (1 / eps + 3 * phi * eps + 8.4 * re**-0.343)
         / (1 + 10 ** (3 * phi) * re ** (-0.5 * (1 + 4 * phi))))
    return 3 * math.pi * mu * d * eps * f


DRAG_LAWS = {"GidaspowErgunWenYu": c_gidaspow, "DiFelice": c_difelice, "Beetstra": c_beetstra}
