"""vibroBed: what a CFD-DEM case (vibratedCfdDemFoam + LIGGGHTS) derives from the parameters.

``case.solver = "cfd-dem"`` turns the same parameter file into a
vibratedCfdDemFoam case; the ``[dem]`` section holds what only the particles
need.  This module checks those keys against the rest of the scene and
resolves the numbers the templates write:

* parcels of d_parcel = cg d_p (``dem.coarse_graining``); the drag uses d_p;
* the slab thickness (``bed.thickness`` or ``dem.thickness_parcels`` d_parcel);
* the initial bed: a simple-cubic lattice of spacing s d_parcel holding the
  solids of alpha_init W h0 thickness (whole layers), which settles during
  ``dem.settling_time``;
* the Rayleigh time of a parcel, t_R = pi r sqrt(rho_p/G) / (0.1631 nu + 0.8766),
  G = E / (2 (1 + nu)) (the form the solver's guard uses), and the DEM step:
  the largest dt <= rayleigh_fraction t_R whose CFD step (coupling_interval dt)
  also respects T/min_steps_per_period and divides the frame interval T/N
  exactly, so that every frame falls on a CFD step.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import math
from typing import Any

from .schema import SCHEMA


def defaults() -> dict[str, Any]:
    return {k: key.default for k, key in SCHEMA["dem"].keys.items()}


def is_dem(v: dict[str, dict[str, Any]]) -> bool:
    return v["case"]["solver"] == "cfd-dem"


def rayleigh_time(d: float, rho: float, youngs: float, poisson: float) -> float:
    """Rayleigh time of a sphere of diameter d (Li et al. 2005 form)."""
    shear = youngs / (2.0 * (1.0 + poisson))
    return math.pi * 0.5 * d * math.sqrt(rho / shear) / (0.1631 * poisson + 0.8766)


def _thickness(v: dict[str, dict[str, Any]]) -> float:
    dem = v["dem"]
    d_parcel = dem["coarse_graining"] * v["particles"]["d_p"]
    if dem["thickness_parcels"] is not None:
        return dem["thickness_parcels"] * d_parcel
    return v["bed"]["thickness"]


def _lattice(v: dict[str, dict[str, Any]]) -> dict[str, Any]:
    p, bed, dem = v["particles"], v["bed"], v["dem"]
    d_parcel = dem["coarse_graining"] * p["d_p"]
    a = dem["lattice_spacing"] * d_parcel
    th = _thickness(v)
    nx, nz = math.floor(bed["width"] / a), math.floor(th / a)
    vol = math.pi / 6.0 * d_parcel**3
    target = p["alpha_init"] * bed["width"] * bed["h0"] * th / vol
    ny = max(1, round(target / (nx * nz))) if nx and nz else 0
    return {"spacing": a, "counts": [nx, ny, nz], "height": ny * a, "target": target,
            "parcel_volume": vol, "d_parcel": d_parcel, "thickness": th}


def check(v: dict[str, dict[str, Any]], problems: list[str], cell: float | None) -> None:
    """Consistency of the [dem] keys with the scene (only for case.solver = 'cfd-dem')."""
    if not is_dem(v):
        return
    v.setdefault("dem", defaults())
    dem, bed, vib = v["dem"], v["bed"], v["vibration"]
    lat = _lattice(v)
    d_parcel, th = lat["d_parcel"], lat["thickness"]
    th_key = "dem.thickness_parcels" if dem["thickness_parcels"] is not None else "bed.thickness"
    if th < lat["spacing"]:
        problems.append(f"{th_key}: the slab ({th * 1e3:g} mm) is thinner than one lattice layer "
                        f"of parcels (dem.lattice_spacing x dem.coarse_graining x d_p = "
                        f"{lat['spacing'] * 1e3:g} mm)")
    if bed["width"] < lat["spacing"]:
        problems.append(f"bed.width: {bed['width'] * 1e3:g} mm holds no parcel of "
                        f"{d_parcel * 1e3:g} mm on the lattice")
    if cell is not None:
        if cell < d_parcel:
            problems.append(f"mesh.cell_size: {cell * 1e3:g} mm is smaller than a parcel "
                            f"(dem.coarse_graining x d_p = {d_parcel * 1e3:g} mm); the void "
                            "fraction needs cells at least one parcel wide")
        if bed["geometry"] == "3D" and cell > th:
            problems.append(f"mesh.cell_size: {cell * 1e3:g} mm is coarser than the 3D slab "
                            f"thickness {th * 1e3:g} mm ({th_key})")
    if lat["height"] >= bed["height"]:
        problems.append(f"bed.h0: the inserted lattice of {lat['counts'][1]} layers "
                        f"({lat['height'] * 1e3:g} mm) does not fit below bed.height "
                        f"({bed['height'] * 1e3:g} mm)")
    perturbation = v.get("perturbation")
    if perturbation is not None and perturbation["alpha_amplitude"] > 0:
        problems.append("perturbation.alpha_amplitude: a CFD-DEM bed has no initial solids "
                        "fraction to perturb (its parcels settle from a lattice); break the "
                        "symmetry with perturbation.inlet_amplitude")
    vibrated = vib.get("table") is not None or vib["amplitude"] > 0
    if vibrated and vib.get("table") is None and vib["start"] < dem["settling_time"]:
        problems.append(f"vibration.start: the vibration starts at {vib['start']:g} s, before the "
                        f"inserted bed has settled (dem.settling_time = {dem['settling_time']:g} "
                        f"s): set vibration.start >= {dem['settling_time']:g} or lower "
                        "dem.settling_time")


def finish(v: dict[str, dict[str, Any]], warnings: list[str],
           given: frozenset[str] = frozenset()) -> None:
    """Drop the section the other method does not use: [dem] from a two-fluid case, the
    two-fluid [numerics] from a CFD-DEM one (with a warning when the file ``given`` held it)."""
    if not is_dem(v) and "dem" in v:
        del v["dem"]
        warnings.append("dem: ignored (case.solver = 'tfm'); it applies to 'cfd-dem' only")
    if is_dem(v) and "numerics" in v:
        del v["numerics"]
        if "numerics" in given:
            warnings.append("numerics: ignored (case.solver = 'cfd-dem'); it applies to the "
                            "two-fluid solver only")
    if is_dem(v):
        if v["run"]["application"] != "vibratedTwoPhaseEulerFoam":
            warnings.append("run.application: ignored for case.solver = 'cfd-dem' "
                            "(the case runs vibratedCfdDemFoam)")
        spin = v["analysis"]["spin_up_periods"] / v["vibration"]["frequency"]
        if spin < v["dem"]["settling_time"]:
            warnings.append(f"analysis.spin_up_periods: {spin:g} s of spin-up is shorter than "
                            f"dem.settling_time = {v['dem']['settling_time']:g} s: the settling "
                            "bed enters the correlation")


#: above this many parcels the all-gather exchange and LIGGGHTS make a long run
MANY_PARCELS = 100_000


def resolve(v: dict[str, dict[str, Any]], r: dict[str, Any],
            warnings: list[str] | None = None) -> None:
    """Add the DEM quantities to the resolved parameters ``r`` (in place)."""
    p, bed, dem, tm = v["particles"], v["bed"], v["dem"], v["time"]
    lat = _lattice(v)
    d_parcel, th = lat["d_parcel"], lat["thickness"]
    nx, ny, nz = lat["counts"]
    n_parcels = nx * ny * nz
    cell = r["cell_size"]
    cells = [r["cells"][0], r["cells"][1],
             1 if bed["geometry"] == "2D" else max(1, round(th / cell))]
    t_r = rayleigh_time(d_parcel, p["rho_p"], dem["youngs_modulus"], dem["poisson"])
    frame = r["frame_interval"]
    dt_cfd_max = min(dem["coupling_interval"] * dem["rayleigh_fraction"] * t_r,
                     r["period"] / tm["min_steps_per_period"])
    # a whole number of CFD steps per frame; the 1e-9 keeps an exact fit exact
    steps_per_frame = max(1, math.ceil(frame / dt_cfd_max * (1 - 1e-9)))
    dt_cfd = frame / steps_per_frame
    dt_dem = dt_cfd / dem["coupling_interval"]
    solids = n_parcels * lat["parcel_volume"]
    restitution = dem["restitution"] if dem["restitution"] is not None else p["restitution"]
    if warnings is not None and n_parcels > MANY_PARCELS:
        warnings.append(f"dem: {n_parcels} parcels: a long run on this machine (reduce the bed, "
                        "or raise dem.coarse_graining)")
    r.update({
        "cells": cells,
        "n_cells": cells[0] * cells[1] * cells[2],
        "thickness": th,
        "solids_mass": p["rho_p"] * solids,
        "dem": {
            "d_parcel": d_parcel,
            "particles_per_parcel": dem["coarse_graining"] ** 3,
            "thickness_parcels": th / d_parcel,
            "thickness_cells": cells[2],
            "cell_size_parcels": cell / d_parcel,
            "lattice_spacing": lat["spacing"],
            "lattice_counts": [nx, ny, nz],
            "lattice_height": lat["height"],
            "lattice_solids_fraction": math.pi / 6.0 / dem["lattice_spacing"] ** 3,
            "n_parcels": n_parcels,
            "n_parcels_target": lat["target"],
            "h0_settled": solids / (p["alpha_init"] * bed["width"] * th),
            "restitution": restitution,
            "rayleigh_time": t_r,
            "dt": dt_dem,
            "dt_rayleigh": dt_dem / t_r,
            "cfd_dt": dt_cfd,
            "steps_per_frame": steps_per_frame,
            "steps_per_period": round(r["period"] / dt_cfd),
            "dump_interval": (r["period"] / dem["dumps_per_period"]
                              if dem["dumps_per_period"] else 0.0),
            "neighbor_skin": 0.2 * d_parcel,
            "nu_g": v["gas"]["mu_g"] / v["gas"]["rho_g"],
        },
    })
