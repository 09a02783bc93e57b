"""vibroBed: particle (DEM) fields binned onto the analysis pixel grid.

LIGGGHTS ``compute stress/atom`` gives per particle the stress tensor times a
volume, s_ab = -p_ab V (units pressure x volume; components xx, yy, zz, xy,
xz, yz in that order).  The particle pressure of a bin of volume
V_bin = pixel area x slab thickness is

    p = -sum_i (s_xx + s_yy + s_zz)_i / (3 V_bin)

over the particles whose centre lies in the bin -- the same centre-in-cell rule
``readers.bin_particles`` uses for the solids fraction, so summing p V_bin
over the bins gives back -sum tr(s)/3 of the particles in the window exactly.

Per particle, the force magnitude over the particle weight |F| / (rho_p V_p g)
for a given force array; the quantity of the paper's Fig. 5 (contact force
normalised by weight) is best taken from the stress itself: for spheres
-tr(s_i) = 1/2 sum over contacts |r_ij| F_n, so sum_c F_n / W = -tr(s_i) / (r_i W)
(equal spheres, overlap neglected).  ``binned_mean`` / ``binned_sum`` map any
per-particle value onto the grid.

In LIGGGHTS (input lines, SI units):

    compute stress all stress/atom
    dump    d1 all custom/vtk 2000 post/dump*.vtk id type x y z radius fx fy fz c_stress[1] c_stress[2] c_stress[3]

LIGGGHTS 3.8 writes these as the 3-component arrays ``f`` and ``c_stress[1-3]``;
the reader also accepts one array ``NAME`` or three scalar arrays ``NAME[1]``,
``NAME[2]``, ``NAME[3]``.  A settled LIGGGHTS packing checks the convention: at
rest the vertical virial balances gravity, -sum_i s_yy,i = M g (y_cm - r) for
a bed on a frictionless floor with frictionless side walls (test_demfields).

License: GPL-3.0-or-later
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence

import numpy as np

from .errors import VibrobedError
from .frames import SOLIDS_FRACTION, Frame, PixelGrid
from .readers import TimedFile, _read_vtk, bin_particles
from .theory import GRAVITY

#: Quantity names of particle-pressure and force-over-weight frames.
PARTICLE_PRESSURE = "particle_pressure"
FORCE_OVER_WEIGHT = "force_over_weight"


def _bin_index(positions: np.ndarray, grid: PixelGrid) -> tuple[np.ndarray, np.ndarray]:
    """Flat pixel index of each particle centre, and which particles lie inside the window."""
    columns = np.floor((positions[:, 0] - grid.x0) / grid.pixel_size).astype(np.int64)
    rows = np.floor((positions[:, 1] - grid.y0) / grid.pixel_size).astype(np.int64)
    inside = (columns >= 0) & (columns < grid.nx) & (rows >= 0) & (rows < grid.ny)
    return rows * grid.nx + columns, inside


def particle_pressure(positions: np.ndarray, stress: np.ndarray, grid: PixelGrid, slab_thickness: float
                      ) -> np.ndarray:
    """Binned particle pressure [Pa] from per-particle stress x volume (N x >= 3: xx, yy, zz first)."""
    if slab_thickness <= 0:
        raise VibrobedError(f"slab thickness must be positive, got {slab_thickness}")
    stress = np.asarray(stress, dtype=float)
    if stress.ndim != 2 or stress.shape[1] < 3 or stress.shape[0] != positions.shape[0]:
        raise VibrobedError(f"per-particle stress must be N x 3 (or N x 6) for {positions.shape[0]} particles, "
                            f"got shape {stress.shape}")
    flat, inside = _bin_index(np.asarray(positions, dtype=float), grid)
    trace = stress[inside, 0] + stress[inside, 1] + stress[inside, 2]
    summed = np.bincount(flat[inside], weights=trace, minlength=grid.nx * grid.ny)
    return (-summed / (3.0 * grid.pixel_area * slab_thickness)).reshape(grid.shape)


def force_over_weight(forces: np.ndarray, radii: np.ndarray, rho_p: float, g: float = GRAVITY) -> np.ndarray:
    """|F| / (rho_p (4/3) pi r^3 g) per particle, for a per-particle force array.

    Note: the ``fx fy fz`` of a LIGGGHTS dump are the NET force (contacts, gravity,
    fluid), about zero for a particle at rest; for the contact forces use
    :func:`contact_force_over_weight` (from the stress) or a dumped contact force.
    """
    if rho_p <= 0:
        raise VibrobedError(f"particle density must be positive, got {rho_p}")
    forces = np.asarray(forces, dtype=float)
    if forces.ndim != 2 or forces.shape[1] != 3:
        raise VibrobedError(f"forces must be N x 3, got shape {forces.shape}")
    weight = rho_p * (4.0 / 3.0) * np.pi * np.asarray(radii, dtype=float) ** 3 * g
    return np.linalg.norm(forces, axis=1) / weight


def contact_force_over_weight(stress: np.ndarray, radii: np.ndarray, rho_p: float, g: float = GRAVITY) -> np.ndarray:
    """Sum of the normal contact forces on each particle over its weight, from its stress x volume.

    The per-atom pair virial of spheres is -tr(s_i) = 1/2 sum_c |r_ij| F_n,c (a
    tangential force is normal to r_ij and drops out of the trace); with
    |r_ij| = 2 r_i (equal spheres, overlap neglected) sum_c F_n,c = -tr(s_i) / r_i.
    Contacts with walls are not in the pair virial of ``compute stress/atom``.
    """
    stress = np.asarray(stress, dtype=float)
    if stress.ndim != 2 or stress.shape[1] < 3:
        raise VibrobedError(f"per-particle stress must be N x 3 (or N x 6), got shape {stress.shape}")
    if rho_p <= 0:
        raise VibrobedError(f"particle density must be positive, got {rho_p}")
    radii = np.asarray(radii, dtype=float)
    weight = rho_p * (4.0 / 3.0) * np.pi * radii**3 * g
    return -(stress[:, 0] + stress[:, 1] + stress[:, 2]) / radii / weight


def binned_sum(positions: np.ndarray, values: np.ndarray, grid: PixelGrid) -> np.ndarray:
    """Sum of a per-particle value over the particles of each bin (particles outside the window left out)."""
    flat, inside = _bin_index(np.asarray(positions, dtype=float), grid)
    return np.bincount(flat[inside], weights=np.asarray(values, dtype=float)[inside],
                       minlength=grid.nx * grid.ny).reshape(grid.shape)


def binned_mean(positions: np.ndarray, values: np.ndarray, grid: PixelGrid) -> np.ndarray:
    """Mean of a per-particle value over the particles of each bin (NaN where a bin is empty)."""
    count = binned_sum(positions, np.ones(len(positions)), grid)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, binned_sum(positions, values, grid) / count, np.nan)


def read_per_atom(dataset, name: str, components: int, source: str) -> np.ndarray:
    """A per-particle array of ``components`` columns from a dump.

    Accepted layouts: one array ``name`` with at least that many components;
    LIGGGHTS' grouping of consecutive columns, ``name[1-K]`` with K >= components
    (``dump custom/vtk`` writes ``c_stress[1] c_stress[2] c_stress[3]`` as one
    array ``c_stress[1-3]``); or the scalar arrays ``name[1]`` ... ``name[components]``.
    """
    data = dataset.point_data
    grouped = [key for key in data.keys() if re.fullmatch(re.escape(name) + r"\[1-(\d+)\]", key)]
    for key in [name] * (name in data) + grouped:
        values = np.asarray(data[key], dtype=float)
        if values.ndim == 1 and components == 1:
            return values[:, None]
        if values.ndim == 2 and values.shape[1] >= components:
            return values[:, :components]
        raise VibrobedError(f"field '{key}' in {source} has {1 if values.ndim == 1 else values.shape[1]} "
                            f"component(s), {components} needed")
    parts = [f"{name}[{k}]" for k in range(1, components + 1)]
    if all(part in data for part in parts):
        return np.column_stack([np.asarray(data[part], dtype=float).ravel() for part in parts])
    available = ", ".join(sorted(data.keys())) or "none"
    raise VibrobedError(f"unknown field name '{name}' in {source} (nor {name}[1-{components}] or "
                        f"{parts[0]}..{parts[-1]}); available: {available}")


def dem_frame_pairs(timed_files: Sequence[TimedFile], grid: PixelGrid, slab_thickness: float,
                    radius_field: str = "radius", stress_field: str = "c_stress",
                    contact_rho_p: float | None = None) -> Iterator[tuple[Frame, Frame]]:
    """(solids fraction, particle pressure) frames of each LIGGGHTS dump, on the same grid.

    With ``contact_rho_p`` (the particle density) the second frame is instead the
    mean contact force over weight of the particles of each bin
    (:func:`contact_force_over_weight`; NaN in empty bins).
    """
    for item in timed_files:
        particles = _read_vtk(item.path)
        radii = read_per_atom(particles, radius_field, 1, item.path.name).ravel()
        positions = np.asarray(particles.points, dtype=float)
        values = read_per_atom(particles, stress_field, 3, item.path.name)
        alpha = bin_particles(positions, radii, grid, slab_thickness).astype(np.float32)
        if contact_rho_p is None:
            second = Frame(particle_pressure(positions, values, grid, slab_thickness), item.time, grid,
                           PARTICLE_PRESSURE, str(item.path))
        else:
            ratio = binned_mean(positions, contact_force_over_weight(values, radii, contact_rho_p), grid)
            second = Frame(ratio, item.time, grid, FORCE_OVER_WEIGHT, str(item.path))
        yield Frame(alpha, item.time, grid, SOLIDS_FRACTION, str(item.path)), second
