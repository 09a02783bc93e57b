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
is the quantity of the paper's Fig. 5 (contact force normalised by weight);
``binned_mean`` maps any per-particle value onto the grid (mean per bin).

In LIGGGHTS (input lines, SI units):

    compute stress all stress/atom
    dump    d1 all custom/vtk 2000 post/dump*.vtk id type x y z radius fx fy fz c_stress[1] c_stress[2] c_stress[3]

The reader accepts the stress as one array with at least three components or
as three scalar arrays ``NAME[1]``, ``NAME[2]``, ``NAME[3]`` (whichever the dump
holds).

License: GPL-3.0-or-later
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from .errors import VibrobedError
from .frames import SOLIDS_FRACTION, Frame, PixelGrid
from .readers import TimedFile, _read_vtk, bin_particles
from .theory import GRAVITY

#: Quantity name of particle-pressure frames.
PARTICLE_PRESSURE = "particle_pressure"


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
    """|F| / (rho_p (4/3) pi r^3 g) per particle."""
    if rho_p <= 0:
        raise VibrobedError(f"particle density must be positive, got {rho_p}")
    forces = np.asarray(forces, dtype=float)
    if forces.ndim != 2 or forces.shape[1] != 3:
        raise VibrobedError(f"forces must be N x 3, got shape {forces.shape}")
    weight = rho_p * (4.0 / 3.0) * np.pi * np.asarray(radii, dtype=float) ** 3 * g
    return np.linalg.norm(forces, axis=1) / weight


def binned_mean(positions: np.ndarray, values: np.ndarray, grid: PixelGrid) -> np.ndarray:
    """Mean of a per-particle value over the particles of each bin (NaN where a bin is empty)."""
    flat, inside = _bin_index(np.asarray(positions, dtype=float), grid)
    total = np.bincount(flat[inside], weights=np.asarray(values, dtype=float)[inside], minlength=grid.nx * grid.ny)
    count = np.bincount(flat[inside], minlength=grid.nx * grid.ny)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, total / count, np.nan).reshape(grid.shape)


def read_per_atom(dataset, name: str, components: int, source: str) -> np.ndarray:
    """A per-particle array of ``components`` columns from a dump: one array ``name`` with at least that
    many components, or the scalar arrays ``name[1]`` ... ``name[components]``."""
    data = dataset.point_data
    if name in data:
        values = np.asarray(data[name], dtype=float)
        if values.ndim == 1 and components == 1:
            return values[:, None]
        if values.ndim == 2 and values.shape[1] >= components:
            return values[:, :components]
        raise VibrobedError(f"field '{name}' in {source} has {1 if values.ndim == 1 else values.shape[1]} "
                            f"component(s), {components} needed")
    parts = [f"{name}[{k}]" for k in range(1, components + 1)]
    if all(part in data for part in parts):
        return np.column_stack([np.asarray(data[part], dtype=float).ravel() for part in parts])
    available = ", ".join(sorted(data.keys())) or "none"
    raise VibrobedError(f"unknown field name '{name}' in {source} (nor {parts[0]}..{parts[-1]}); "
                        f"available: {available}")


def dem_frame_pairs(timed_files: Sequence[TimedFile], grid: PixelGrid, slab_thickness: float,
                    radius_field: str = "radius", stress_field: str = "c_stress") -> Iterator[tuple[Frame, Frame]]:
    """(solids fraction, particle pressure) frames of each LIGGGHTS dump, on the same grid."""
    for item in timed_files:
        particles = _read_vtk(item.path)
        radii = read_per_atom(particles, radius_field, 1, item.path.name).ravel()
        positions = np.asarray(particles.points, dtype=float)
        stress = read_per_atom(particles, stress_field, 3, item.path.name)
        alpha = bin_particles(positions, radii, grid, slab_thickness).astype(np.float32)
        pressure = particle_pressure(positions, stress, grid, slab_thickness)
        yield (Frame(alpha, item.time, grid, SOLIDS_FRACTION, str(item.path)),
               Frame(pressure, item.time, grid, PARTICLE_PRESSURE, str(item.path)))
