"""vibroBed tests: the LIGGGHTS output lines that `[output] solids_pressure` adds to a CFD-DEM case
run in LIGGGHTS 3.8 and give what `vibrobed mechanism --kind liggghts` reads.

The generated lines are appended to a small stand-alone LIGGGHTS input (a simple-cubic lattice of
frictionless 1 mm spheres settling on a floor), so LIGGGHTS checks their syntax, and the settled
packing checks their meaning: the vertical pair virial of the bed balances its weight.

License: GPL-3.0-or-later
"""
from __future__ import annotations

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
from vibrobed.demfields import read_per_atom
from vibrobed_cases import load
from vibrobed_cases.generator import case_files

REPO = Path(__file__).resolve().parents[2]
TUTORIAL = REPO / "tutorials" / "vibratedCfdDemFoam" / "vibratedBed2D" / "params.toml"

BED = """# vibroBed test: frictionless 1 mm spheres on a simple-cubic lattice settle on a floor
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


def _output_lines() -> tuple[str, int]:
    """The generated per-particle output block of the tutorial's in.liggghts and its dump interval."""
    text = case_files(load(TUTORIAL, ["output.solids_pressure=true"]))["in.liggghts"]
    block = text[text.index("# per-particle stress"):]
    every = int(re.search(r"custom/vtk (\d+) ", block).group(1))
    without = case_files(load(TUTORIAL, ["output.solids_pressure=false"]))["in.liggghts"]
    assert "stress/atom" not in without and "dump" not in without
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
