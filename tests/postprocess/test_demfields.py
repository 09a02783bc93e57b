"""vibroBed tests: DEM particle pressure and force/weight binned onto the pixel grid.

License: GPL-3.0-or-later
"""

import json
import math

import numpy as np
import pytest
import pyvista as pv

from vibrobed.cli import main
from vibrobed.demfields import binned_mean, dem_frame_pairs, force_over_weight, particle_pressure, read_per_atom
from vibrobed.errors import VibrobedError
from vibrobed.frames import PixelGrid
from vibrobed.readers import TimedFile, bin_particles

SPACING = 1e-3  # simple-cubic lattice
RADIUS = 0.45e-3
SLAB = 4e-3  # four lattice planes deep
GRID = PixelGrid(0.0, 0.02, 0.0, 0.02, 2e-3)  # 2 x 2 x 4 = 16 particles per bin


def _lattice(nx=20, ny=20, nz=4):
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    return np.column_stack([(i.ravel() + 0.5) * SPACING, (j.ravel() + 0.5) * SPACING, (k.ravel() + 0.5) * SPACING])


def _particle_volume():
    return 4.0 / 3.0 * math.pi * RADIUS**3


def test_isotropic_stress_gives_pressure_times_solids_fraction():
    """Each particle under pressure p_i holds s = -p_i V_p on the diagonal: bin p = p_i x solids fraction."""
    positions = _lattice()
    p_particle = 1000.0 + 50.0 * positions[:, 1] / SPACING  # a gradient with height
    stress = np.zeros((len(positions), 6))
    stress[:, :3] = -(p_particle * _particle_volume())[:, None]
    stress[:, 3:] = 123.0  # off-diagonal terms do not enter the pressure
    pressure = particle_pressure(positions, stress, GRID, SLAB)
    alpha = bin_particles(positions, np.full(len(positions), RADIUS), GRID, SLAB)
    solids_fraction = 16 * _particle_volume() / (GRID.pixel_area * SLAB)
    assert alpha == pytest.approx(np.full(GRID.shape, solids_fraction))
    # the mean p of the 16 particles of each bin: rows j = 2m, 2m+1
    expected_row = solids_fraction * (1000.0 + 50.0 * (2 * np.arange(GRID.ny) + 1.0))
    assert pressure == pytest.approx(np.repeat(expected_row[:, None], GRID.nx, axis=1), rel=1e-12)


def test_anisotropic_stress_uses_the_trace_and_sums_are_conserved():
    rng = np.random.default_rng(7)
    positions = np.column_stack([rng.uniform(-0.002, 0.022, 500), rng.uniform(-0.002, 0.022, 500),
                                 rng.uniform(0, SLAB, 500)])
    stress = rng.normal(-1e-6, 3e-7, (500, 3))
    pressure = particle_pressure(positions, stress, GRID, SLAB)
    inside = (positions[:, 0] >= 0) & (positions[:, 0] < 0.02) & (positions[:, 1] >= 0) & (positions[:, 1] < 0.02)
    assert pressure.sum() * GRID.pixel_area * SLAB == pytest.approx(-stress[inside].sum() / 3.0, rel=1e-12)
    assert inside.sum() < 500  # some particles lie outside and are left out


def test_force_over_weight_and_binned_mean():
    positions = _lattice(10, 10, 1)
    radii = np.full(len(positions), RADIUS)
    weight = 2500.0 * _particle_volume() * 9.81
    forces = np.zeros((len(positions), 3))
    forces[:, 1] = weight * (1 + positions[:, 0] / SPACING)  # 1, 2, ... along x
    forces[:, 0] = 0.0
    ratio = force_over_weight(forces, radii, 2500.0)
    assert ratio == pytest.approx(1 + positions[:, 0] / SPACING)
    assert force_over_weight(np.array([[3.0, 4.0, 0.0]]), np.array([RADIUS]), 2500.0)[0] == \
        pytest.approx(5.0 / weight)
    grid = PixelGrid(0.0, 0.01, 0.0, 0.01, 2e-3)
    mean = binned_mean(positions, ratio, grid)
    assert mean[0] == pytest.approx([2.0, 4.0, 6.0, 8.0, 10.0])  # ratios 1.5, 2.5 | 3.5, 4.5 | ...
    assert np.isnan(binned_mean(positions[:1], ratio[:1], grid)[4, 4])
    with pytest.raises(VibrobedError):
        force_over_weight(forces[:, :2], radii, 2500.0)


def _dump(path, positions, radius, stress, split=True):
    cloud = pv.PolyData(positions)
    cloud.point_data["radius"] = np.full(len(positions), radius)
    if split:
        for k in range(3):
            cloud.point_data[f"c_stress[{k + 1}]"] = stress[:, k]
    else:
        cloud.point_data["c_stress"] = stress
    cloud.save(path, binary=False)
    return path


def test_dump_reading_in_both_layouts(tmp_path):
    positions = _lattice()
    stress = np.zeros((len(positions), 3))
    stress[:] = -2000.0 * _particle_volume()
    files = [TimedFile(0.0, _dump(tmp_path / "dump0.vtk", positions, RADIUS, stress, split=True)),
             TimedFile(1e-3, _dump(tmp_path / "dump100.vtk", positions, RADIUS, stress, split=False))]
    pairs = list(dem_frame_pairs(files, GRID, SLAB, stress_field="c_stress"))
    solids_fraction = 16 * _particle_volume() / (GRID.pixel_area * SLAB)
    for alpha, pressure in pairs:
        assert alpha.data == pytest.approx(np.full(GRID.shape, solids_fraction), rel=1e-6)
        assert pressure.data == pytest.approx(np.full(GRID.shape, 2000.0 * solids_fraction), rel=1e-9)
    with pytest.raises(VibrobedError, match="available"):
        read_per_atom(pv.read(tmp_path / "dump0.vtk"), "c_other", 3, "dump0.vtk")


def test_mechanism_on_dem_dumps_with_a_stressed_cap_below_a_void(tmp_path):
    """A lattice with a square void; particles just below it carry twice the stress of their neighbours."""
    positions = _lattice(40, 40, 4)
    x, y = positions[:, 0], positions[:, 1]
    void = (x > 0.016) & (x < 0.024) & (y > 0.020) & (y < 0.028)
    positions = positions[~void]
    x, y = positions[:, 0], positions[:, 1]
    d_void = math.sqrt(4 * 0.008**2 / math.pi)  # equivalent diameter of the 8 mm void
    cap = (x > 0.016) & (x < 0.024) & (y < 0.020) & (y > 0.020 - 2 * round(d_void / 2e-3) * 1e-3)
    stress = np.zeros((len(positions), 3))
    stress[:] = -1000.0 * _particle_volume()
    stress[cap] *= 2.0
    (tmp_path / "post").mkdir()
    for step in (0, 100):
        _dump(tmp_path / "post" / f"dump{step}.vtk", positions, RADIUS, stress)
    out = tmp_path / "out"
    assert main(["mechanism", str(tmp_path / "post"), "--kind", "liggghts", "--pressure-field", "c_stress",
                 "--window", "0", "0.04", "0", "0.04", "--pixel-size", "2e-3", "--slab-thickness", str(SLAB),
                 "--dem-timestep", "1e-5", "-o", str(out)]) == 0
    content = json.loads((out / "mechanism.json").read_text())
    assert content["frames"] == 2
    assert content["ratio"]["mean"] == pytest.approx(2.0, rel=1e-9)
