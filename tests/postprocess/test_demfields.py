"""vibroBed tests: DEM particle pressure and force/weight binned onto the pixel grid.

License: GPL-3.0-or-later
"""

import json
import math
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

from vibrobed.cli import main
from vibrobed.demfields import (binned_mean, binned_sum, contact_force_over_weight, dem_frame_pairs, force_over_weight,
                                particle_pressure, read_per_atom)
from vibrobed.errors import VibrobedError
from vibrobed.frames import PixelGrid
from vibrobed.readers import TimedFile, bin_particles
from vibrobed_cases import load
from vibrobed_cases.generator import case_files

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
    # mass and force sums over the bins are those of the particles inside the window
    radii = rng.uniform(2e-4, 5e-4, 500)
    alpha = bin_particles(positions, radii, GRID, SLAB)
    mass = 2500.0 * 4.0 / 3.0 * math.pi * radii**3
    assert (alpha * GRID.pixel_area * SLAB * 2500.0).sum() == pytest.approx(mass[inside].sum(), rel=1e-12)
    forces = rng.normal(0.0, 1e-4, 500)
    assert binned_sum(positions, forces, GRID).sum() == pytest.approx(forces[inside].sum(), rel=1e-12)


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


def _dump(path, positions, radius, stress, split=True, grouped=False):
    cloud = pv.PolyData(positions)
    cloud.point_data["radius"] = np.full(len(positions), radius)
    if grouped:
        cloud.point_data["c_stress[1-3]"] = stress  # how LIGGGHTS 3.8 writes it
    elif split:
        for k in range(3):
            cloud.point_data[f"c_stress[{k + 1}]"] = stress[:, k]
    else:
        cloud.point_data["c_stress"] = stress
    cloud.save(path, binary=False)
    return path


def test_dump_reading_in_all_layouts(tmp_path):
    positions = _lattice()
    stress = np.zeros((len(positions), 3))
    stress[:] = -2000.0 * _particle_volume()
    files = [TimedFile(0.0, _dump(tmp_path / "dump0.vtk", positions, RADIUS, stress, split=True)),
             TimedFile(1e-3, _dump(tmp_path / "dump100.vtk", positions, RADIUS, stress, split=False)),
             TimedFile(2e-3, _dump(tmp_path / "dump200.vtk", positions, RADIUS, stress, grouped=True))]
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
    # the same cap seen as contact force over weight (from the stress trace): also twice its surroundings
    assert main(["mechanism", str(tmp_path / "post"), "--kind", "liggghts", "--pressure-field", "c_stress",
                 "--contact-force", "2500", "--window", "0", "0.04", "0", "0.04", "--pixel-size", "2e-3",
                 "--slab-thickness", str(SLAB), "--dem-timestep", "1e-5", "-o", str(tmp_path / "out2")]) == 0
    content = json.loads((tmp_path / "out2" / "mechanism.json").read_text())
    assert content["quantity"] == "contact_force_over_weight"
    assert content["ratio"]["mean"] == pytest.approx(2.0, rel=1e-9)


def test_contact_force_from_the_stress_trace():
    """One contact of normal force F along the line of centres: -tr(s) = 1/2 (2r) F for each sphere."""
    weight = 2500.0 * _particle_volume() * 9.81
    stress = np.array([[0.0, -0.5 * 2 * RADIUS * 3 * weight, 0.0], [-0.1, -0.2, -0.3]])
    ratio = contact_force_over_weight(stress, np.full(2, RADIUS), 2500.0)
    assert ratio[0] == pytest.approx(3.0)
    assert ratio[1] == pytest.approx(0.6 / RADIUS / weight)


BED = """# vibroBed test: a simple-cubic lattice of 1 mm spheres settles on a floor, frictionless
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block 0 0.006 0 0.03 0 0.003 units box
create_box 1 domain
neighbor 0.0002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.1
fix m4 all property/global coefficientFriction peratomtypepair 1 0.0
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
fix w0 all wall/gran model hertz tangential history primitive type 1 xplane 0
fix w1 all wall/gran model hertz tangential history primitive type 1 xplane 0.006
fix w2 all wall/gran model hertz tangential history primitive type 1 yplane 0
fix w3 all wall/gran model hertz tangential history primitive type 1 yplane 0.03
fix w4 all wall/gran model hertz tangential history primitive type 1 zplane 0
fix w5 all wall/gran model hertz tangential history primitive type 1 zplane 0.003
lattice sc 0.00105 origin 0.5 0.5 0.5
region bed block 0 0.0059 0 0.02 0 0.0029 units box
create_atoms 1 region bed units box
set group all diameter 0.001 density 2500
fix gravi all gravity 9.81 vector 0 -1 0
fix integr all nve/sphere
"""
SETTLE = BED + """compute stress all stress/atom
run 60000
dump d1 all custom/vtk 1 post/dump*.vtk id x y z radius fx fy fz c_stress[1] c_stress[2] c_stress[3]
run 0
"""


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs the liggghts executable")
def test_settled_liggghts_packing_balances_gravity(tmp_path):
    """Columns of n frictionless spheres at rest: the k-th from the top carries (2k-1) weights of contact
    force (k-1 from above, k from below), and the vertical virial of the bed is M g (y_cm - y_bottom)."""
    (tmp_path / "post").mkdir()
    (tmp_path / "in.settle").write_text(SETTLE)
    subprocess.run(["nice", "liggghts", "-in", "in.settle", "-log", "log.liggghts"], cwd=tmp_path, check=True,
                   stdout=subprocess.DEVNULL)
    dump = tmp_path / "post" / "dump60000.vtk"
    particles = pv.read(dump)
    stress = read_per_atom(particles, "c_stress", 3, dump.name)  # LIGGGHTS writes 'c_stress[1-3]'
    radii = read_per_atom(particles, "radius", 1, dump.name).ravel()
    y = np.asarray(particles.points)[:, 1]
    mass = 2500.0 * 4.0 / 3.0 * math.pi * radii**3
    virial = -stress[:, 1].sum()
    assert virial == pytest.approx(mass.sum() * 9.81 * (np.average(y, weights=mass) - y.min()), rel=5e-3)
    layer = np.rint((y.max() - y) / 1e-3).astype(int) + 1  # 1 = top
    ratio = contact_force_over_weight(stress, radii, 2500.0)
    n = layer.max()
    for k in range(1, n):
        assert ratio[layer == k] == pytest.approx(2 * k - 1, rel=1e-2)
    assert ratio[layer == n] == pytest.approx(n - 1, rel=1e-2)  # the floor contact is not a pair
    # the dumped net force of a particle at rest is about zero: not the contact force
    net = force_over_weight(read_per_atom(particles, "f", 3, dump.name), radii, 2500.0)
    assert net.max() < 0.05
    # binned pressure: positive, and its bin sum is the particles' -tr(s)/3
    grid = PixelGrid(0.0, 0.006, 0.0, 0.02, 1e-3)
    pressure = particle_pressure(np.asarray(particles.points), stress, grid, 0.003)
    assert (pressure[:5] > 0).all()
    assert pressure.sum() * grid.pixel_area * 0.003 == pytest.approx(-stress.sum() / 3.0, rel=1e-9)


# --------------------------------------------------------------------------- #
# The LIGGGHTS lines of a CFD-DEM case generated with [output] solids_pressure
# --------------------------------------------------------------------------- #

TUTORIAL = Path(__file__).resolve().parents[2] / "tutorials" / "vibratedCfdDemFoam" / "vibratedBed2D" / "params.toml"


def _output_lines() -> tuple[str, int]:
    """The generated per-particle output block of the tutorial's in.liggghts and its dump interval."""
    files = case_files(load(TUTORIAL, ["output.solids_pressure=true"]))
    text = files["in.liggghts"]
    block = text[text.index("# per-particle stress"):]
    # a restarted run writes the same dumps (its step numbers continue from the restart file)
    assert files["in.liggghts.restart"].endswith(block)
    every = int(re.search(r"custom/vtk (\d+) ", block).group(1))
    without = case_files(load(TUTORIAL, ["output.solids_pressure=false"]))["in.liggghts"]
    assert "stress/atom" not in without and "dump" not in without
    assert "dump" not in case_files(load(TUTORIAL, ["output.solids_pressure=false"]))["in.liggghts.restart"]
    return block, every


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs the liggghts executable")
def test_generated_output_lines_run_and_the_virial_balances_gravity(tmp_path):
    block, every = _output_lines()
    assert every == 2500  # the tutorial's frame interval T/8 = 0.025 s in 1e-5 s DEM steps
    steps = 24 * every  # 0.6 s: the lattice settles
    (tmp_path / "in.bed").write_text(BED + block + f"\nrun {steps}\n")
    subprocess.run(["nice", "liggghts", "-in", "in.bed", "-log", "log.liggghts"], cwd=tmp_path, check=True,
                   stdout=subprocess.DEVNULL, timeout=600)
    stress_dumps = sorted((tmp_path / "post" / "stress").glob("stress_*.vtp"), key=lambda p: p.stat().st_mtime)
    contact_dumps = list((tmp_path / "post" / "contacts").glob("contacts_*.vtk"))
    assert len(stress_dumps) == len(contact_dumps) == steps // every + 1
    final = pv.read(tmp_path / "post" / "stress" / f"stress_{steps}.vtp")
    stress = read_per_atom(final, "c_vbStress", 3, "final")  # written as c_vbStress[1-3] and [4-6]
    assert read_per_atom(final, "c_vbStress[4-6]", 3, "final").shape == stress.shape
    radii = read_per_atom(final, "radius", 1, "final").ravel()
    y = np.asarray(final.points)[:, 1]
    mass = 2500.0 * 4.0 / 3.0 * math.pi * radii**3
    # at rest the vertical pair virial carries the bed: -sum s_yy = M g (y_cm - y_bottom)
    assert -stress[:, 1].sum() == pytest.approx(mass.sum() * 9.81 * (np.average(y, weights=mass) - y.min()),
                                                 rel=5e-3)
    # one line per particle pair in contact: as many as the per-particle contact counts say
    contacts = pv.read(tmp_path / "post" / "contacts" / f"contacts_{steps}.vtk")
    counts = read_per_atom(final, "c_vbContacts", 1, "final").ravel()
    assert contacts.n_cells == int(round(counts.sum() / 2)) > 0
    force = np.asarray(contacts.cell_data["force"], dtype=float)
    # 18 columns (6 x 3) of n spheres, no side contacts (lattice 1.05 mm): the contact below the k-th
    # sphere from the top carries k weights, k = 1 .. n-1 (the floor contact is not a pair)
    n = y.size // 18
    assert y.size == 18 * n
    assert np.abs(force[:, 1]).sum() == pytest.approx(9.81 * mass[0] * 18 * n * (n - 1) / 2, rel=1e-2)
    assert np.abs(force[:, 1]).max() == pytest.approx(9.81 * mass[0] * (n - 1), rel=1e-2)
    # vibrobed mechanism reads the stress folder (bounding-box files beside the dumps are skipped)
    out = tmp_path / "out"
    assert main(["mechanism", str(tmp_path / "post" / "stress"), "--kind", "liggghts", "--pressure-field",
                 "c_vbStress", "--window", "0", "0.006", "0", "0.02", "--pixel-size", "1e-3",
                 "--slab-thickness", "0.003", "--dem-timestep", "1e-5", "-o", str(out)]) == 0
    assert json.loads((out / "mechanism.json").read_text())["frames"] == steps // every + 1
