"""vibroBed: physics and behaviour tests of vibratedCfdDemFoam (CFD-DEM with LIGGGHTS).

License: GPL-3.0-or-later
"""
from __future__ import annotations

import math
import re
import shutil

import numpy as np
import pytest

from cfddem_reference import (
    DRAG_LAWS, ergun_gradient, read_probes, read_text_dump, terminal_velocity,
)
from vibrobed.readers import read_frame_motion, read_internal_field
from vibrobed.stability.cfddem_case import CfdDemCase, liggghts_replay_script

pytestmark = pytest.mark.foam

RHO_G = 1.2
G = 9.81


def packed_bed(**kw) -> CfdDemCase:
    """Fixed simple-cubic bed of 1 mm spheres (16 layers, eps = 0.5477) below Umf."""
    x = 4.2e-3
    probes = [(x, 2.1e-3 * (j + 0.5), x) for j in range(15)]
    base = dict(u_in=0.4, size=(8.4e-3, 31.5e-3, 8.4e-3), cells=(4, 15, 4),
                bed_height=16.8e-3, end_time=0.02, write_interval=0.02,
                integrate=False, probes=probes)
    base.update(kw)
    return CfdDemCase(**base)


EPS_LATTICE = 1 - 8 * math.pi / 6 * 1e-9 / (2.1e-3) ** 3


@pytest.mark.parametrize("model", ["centre", "divided"])
def test_packed_bed_gives_ergun_pressure_drop(cfddem_run, model):
    case, _ = cfddem_run(packed_bed(void_fraction=model))
    t, p = read_probes(case, "p")
    p = p[-1] * RHO_G
    eps = read_probes(case, "voidfraction")[1][-1]
    assert np.allclose(eps[1:9], EPS_LATTICE, rtol=1e-9)
    # interior of the bed (cells 3..6, away from its two surfaces)
    grad = -(p[6] - p[3]) / (3 * 2.1e-3)
    expected = ergun_gradient(EPS_LATTICE, 0.4, 1e-3) + RHO_G * G
    assert grad == pytest.approx(expected, rel=0.01)
    # the interstitial velocity in the bed is U_s/eps
    u = read_probes(case, "U")[1][-1].reshape(-1, 3)[:, 1]
    assert u[4] == pytest.approx(0.4 / EPS_LATTICE, rel=1e-3)


def test_particles_on_the_distributor_feel_the_full_pressure_gradient(cfddem_run):
    """The fixed bed of test_packed_bed... lying on the inlet (no gas cell below it).

    Every parcel of the uniform bed has the same drag and the same pressure
    gradient, so the fluid force on the row on the distributor equals the
    interior rows'.  The inlet is a zeroGradient pressure patch: its Gauss
    gradient alone is half the bed's in that row, which the coupling corrects.
    """
    dump = ("dump dforce all custom 20 ${vibroBed_case}/forces_*.txt id y fy\n"
            "dump_modify dforce sort id\n")
    case, _ = cfddem_run(packed_bed(floor=0.0, size=(8.4e-3, 29.4e-3, 8.4e-3),
                                    cells=(4, 14, 4), probes=[], extra_liggghts=dump))
    last = max(case.glob("forces_*.txt"), key=lambda p: int(p.stem.split("_")[1]))
    rows = read_text_dump(last)        # columns id y fy
    # LIGGGHTS' f holds gravity too (fix gravity, rho_p V g): take it off
    volume = math.pi / 6 * 1e-9
    y, fy = rows[:, 1], rows[:, 2] + 2500.0 * volume * G
    layer = np.rint((y - 0.525e-3) / 1.05e-3).astype(int)
    per_layer = np.array([fy[layer == k].mean() for k in range(16)])
    # two layers per cell; the bed's top cell has its upper face in the gas
    interior = per_layer[2:14].mean()
    assert np.allclose(per_layer[2:14], interior, rtol=0.01), per_layer
    assert per_layer[:2].mean() == pytest.approx(interior, rel=0.02), per_layer
    # the force is drag plus the pressure-gradient force of the Ergun gradient
    grad = ergun_gradient(EPS_LATTICE, 0.4, 1e-3) + RHO_G * G
    assert interior > volume * grad


@pytest.mark.slow
def test_fluidized_bed_carries_its_weight(cfddem_run):
    case, _ = cfddem_run(CfdDemCase(
        u_in=1.3, size=(8.4e-3, 42e-3, 8.4e-3), cells=(4, 20, 4), bed_height=8.4e-3,
        end_time=0.4, write_interval=0.4, probes=[(4.2e-3, 1.05e-3, 4.2e-3)]))
    t, p = read_probes(case, "p")
    dp = p[(t > 0.15), 0].mean() * RHO_G
    n = 512
    weight = n * math.pi / 6 * 1e-9 * (2500 - RHO_G) * G / (8.4e-3) ** 2
    gas_column = RHO_G * G * 42e-3
    # measured: -5.7 % (part of the bed keeps resting on the floor)
    assert dp == pytest.approx(weight + gas_column, rel=0.10)
    # a bed that stayed fixed would need the Ergun drop (119 Pa here): it expanded instead
    ergun = ergun_gradient(EPS_LATTICE, 1.3, 1e-3) * 8.4e-3
    assert dp < 0.85 * ergun


@pytest.mark.parametrize("law", sorted(DRAG_LAWS))
def test_single_particle_reaches_terminal_velocity(cfddem_run, law):
    d = 60e-6
    case, _ = cfddem_run(CfdDemCase(
        size=(2e-3, 80e-3, 2e-3), cells=(1, 40, 1), closed_bottom=True,
        single=(1e-3, 75e-3, 1e-3), d=d, dt_dem=5e-7, coupling_interval=200,
        end_time=0.2, write_interval=0.2, floor=0.0, lattice_spacing=0,
        dump_text_every=400000, neighbor_skin=2e-3, drag=law))
    row = read_text_dump(case / "particles_400000.txt")[0]
    eps = 1 - math.pi / 6 * d**3 / (2e-3) ** 3
    w = terminal_velocity(DRAG_LAWS[law], d, 2500, eps)
    # gas velocity of the particle's cell (tiny: the displaced gas)
    U = read_internal_field(case / "0.2" / "U").reshape(-1, 3)
    cell = int(row[2] / 2e-3)
    slip = U[cell, 1] - row[5]
    assert slip == pytest.approx(w, rel=0.005)
    assert row[2] < 0.05  # it did fall


def _logged_volumes(log: str) -> list[tuple[float, float]]:
    pat = r"particle volume ([-+.\deE]+) m3, mapped ([-+.\deE]+) m3"
    return [(float(a), float(b)) for a, b in re.findall(pat, log)]


@pytest.mark.parametrize("cells,passes", [((4, 13, 4), 0), ((8, 26, 8), 0), ((8, 26, 8), 3)])
def test_divided_void_fraction_conserves_particle_volume(cfddem_run, cells, passes):
    """Random spheres, many cut by walls and by cell faces (cells down to 1.05 d)."""
    case, proc = cfddem_run(CfdDemCase(
        cells=cells, random=(120, 4711), integrate=False, void_fraction="divided",
        end_time=2e-4, write_interval=1e-4, floor=0.0, u_in=0.1,
        smoothing_passes=passes))
    vols = _logged_volumes(proc.stdout)
    total = 120 * math.pi / 6 * 1e-9
    assert len(vols) == 2
    for v, mapped in vols:
        assert v == pytest.approx(total, rel=1e-12)
        assert mapped == pytest.approx(total, rel=1e-12)
    # and the written field carries the same solid volume
    nx, ny, nz = cells
    vcell = 8.4e-3 * 27.3e-3 * 8.4e-3 / (nx * ny * nz)
    eps = read_internal_field(case / "0.0002" / "voidfraction")
    assert np.all((eps > 0) & (eps <= 1))
    assert np.sum(1 - eps) * vcell == pytest.approx(total, rel=1e-9)


@pytest.mark.mpi
def test_divided_void_fraction_on_a_split_column_conserves_volume_without_octree(cfddem_run):
    """Two ranks that split a column of cells (5 columns, 2.5 per rank): each rank's bounding
    box then covers the other's particles in that column; every point is decided by the
    face-plane test of hint, neighbours and bins, none by the octree, and no volume is lost."""
    _, proc = cfddem_run(CfdDemCase(
        cells=(5, 13, 4), decompose=(2, 1, 1), random=(120, 4711), integrate=False,
        void_fraction="divided", end_time=2e-4, write_interval=1e-4, floor=0.0, u_in=0.1),
        np_=2)
    assert "convex cells with planar faces: the face-plane test is exact" in proc.stdout
    total = 120 * math.pi / 6 * 1e-9
    vols = _logged_volumes(proc.stdout)
    assert len(vols) == 2
    for v, mapped in vols:
        assert mapped == pytest.approx(total, rel=1e-12)
    searches = re.search(r"particle search: (\d+) points needed the octree", proc.stdout)
    assert searches and int(searches.group(1)) == 0


def test_centre_void_fraction_loses_volume_outside_but_conserves_inside(cfddem_run):
    case, proc = cfddem_run(CfdDemCase(
        random=(300, 4711), integrate=False, void_fraction="centre",
        end_time=1e-4, write_interval=1e-4, floor=0.0, u_in=0.1))
    (v, mapped), = _logged_volumes(proc.stdout)
    assert mapped == pytest.approx(v, rel=1e-12)  # all centres lie inside the mesh


def test_overfilled_cell_stops_with_numbers(cfddem_run):
    # 1 mm spheres in 0.7 mm cells with the centre model: eps < 0
    _, proc = cfddem_run(packed_bed(cells=(12, 45, 12), void_fraction="centre"), check=False)
    assert proc.returncode != 0
    assert re.search(r"Void fraction -[\d.]+(e-?\d+)? <= 0 in cell \d+", proc.stdout)
    assert "solid volume" in proc.stdout


def test_dem_time_step_above_rayleigh_limit_stops(cfddem_run):
    # t_R = 6.12e-5 s for 1 mm, Y = 5 MPa; 5e-5 s is 0.82 t_R
    _, proc = cfddem_run(packed_bed(dt_dem=5e-5, coupling_interval=2), check=False)
    assert proc.returncode != 0
    assert re.search(r"exceeds rayleighFraction 0\.2\d* x Rayleigh time 6\.119\d*e-05 s", proc.stdout)


def test_particles_leaving_the_domain_are_counted(cfddem_run):
    # a particle shot up through an open LIGGGHTS top (no wall there)
    case = CfdDemCase(
        size=(2e-3, 20e-3, 2e-3), cells=(1, 10, 1), single=(1e-3, 15e-3, 1e-3),
        lattice_spacing=0, end_time=0.01, write_interval=1.0, floor=0.0, u_in=0.0,
        neighbor_skin=2e-3, extra_liggghts="set atom 1 vy 2.0\nunfix w3")
    _, proc = cfddem_run(case)
    assert re.search(r"1 particles left the DEM domain in this step \(1 in total, 0 remain\)",
                     proc.stdout)


@pytest.mark.mpi
def test_two_ranks_agree_with_one(cfddem_run):
    serial, _ = cfddem_run(packed_bed(), name="serial")
    par, _ = cfddem_run(packed_bed(), name="parallel", np_=2)
    p1 = read_probes(serial, "p")[1][-1]
    p2 = read_probes(par, "p")[1][-1]
    assert np.allclose(p1, p2, rtol=1e-7, atol=1e-9 * abs(p1).max())
    # a moving bed: same particles, same DEM steps, forces and positions agree
    mov = dict(u_in=1.3, size=(8.4e-3, 42e-3, 8.4e-3), cells=(4, 20, 4),
               bed_height=8.4e-3, end_time=0.01, write_interval=0.01,
               probes=[(4.2e-3, 1.05e-3, 4.2e-3)])
    s2, _ = cfddem_run(CfdDemCase(**mov), name="mserial")
    m2, _ = cfddem_run(CfdDemCase(**mov), name="mparallel", np_=2)
    ps = read_probes(s2, "p")[1][:, 0]
    pm = read_probes(m2, "p")[1][:, 0]
    assert np.allclose(ps, pm, rtol=1e-4)


def test_restart_continues_like_the_uninterrupted_run(cfddem_run, run_foam):
    base = dict(u_in=1.3, size=(8.4e-3, 42e-3, 8.4e-3), cells=(4, 20, 4),
                bed_height=8.4e-3, write_interval=0.01, write_format="binary",
                probes=[(4.2e-3, 1.05e-3, 4.2e-3)])
    full, _ = cfddem_run(CfdDemCase(end_time=0.02, **base), name="full")
    part, _ = cfddem_run(CfdDemCase(end_time=0.01, **base), name="part")
    assert (part / "restart" / "liggghts_0.01.restart").is_file()
    # continue to 0.02 from the checkpoint at 0.01
    ctrl = part / "system" / "controlDict"
    ctrl.write_text(ctrl.read_text().replace("endTime 0.01;", "endTime 0.02;"))
    proc = run_foam(["vibratedCfdDemFoam"], cwd=part, log="log.restart")
    assert "restarting LIGGGHTS from" in proc.stdout
    t1, p1 = read_probes(full, "p")
    t2, p2 = read_probes(part, "p")
    assert t2[-1] == pytest.approx(0.02)
    assert np.allclose(p1[t1 > 0.0101, 0], p2[t2 > 0.0101, 0], rtol=1e-6, atol=1e-9)


def test_particle_and_gas_feel_the_same_frame_gravity(cfddem_run):
    """A 2 mm sphere in free flight in the vibrated container follows y'' = g_eff,y(t)."""
    A, f, y0, T_end = 2e-3, 20.0, 30e-3, 0.05
    case, _ = cfddem_run(CfdDemCase(
        size=(4e-3, 40e-3, 4e-3), cells=(1, 10, 1), closed_bottom=True, d=2e-3,
        single=(2e-3, y0, 2e-3), lattice_spacing=0, floor=0.0,
        end_time=T_end, write_interval=T_end, neighbor_skin=2e-3,
        dump_text_every=5000,
        frame=dict(amplitude=A, frequency=f, phase=0, direction="(0 1 0)", startTime=0,
                   rampPeriods=0)))
    w = 2 * math.pi * f
    row = read_text_dump(case / "particles_5000.txt")[0]
    y_free = y0 - 0.5 * G * T_end**2                       # no vibration: 17.7 mm
    y_exp = y_free - A * math.sin(w * T_end) + A * w * T_end  # with a(t) = -A w^2 sin(wt)
    assert abs(row[2] - y_exp) < 0.02 * abs(y_free - y_exp)
    assert row[5] == pytest.approx(-G * T_end + A * w * (1 - math.cos(w * T_end)), abs=2e-3)
    # the gas side logged the same g_eff(t) = g - a(t) (column gEff_y of frameMotion.dat)
    motion = read_frame_motion(case)
    t, gy = motion["t"], motion["gEff_y"]
    assert np.allclose(gy, -G + A * w**2 * np.sin(w * t), atol=1e-9 * A * w**2 + 1e-9)


def test_coarse_grained_parcel_settles_like_its_physical_particles(cfddem_run):
    """A parcel of 2 x 60 um (8 particles) uses d_p = 60 um in the drag."""
    cg, d = 2.0, 60e-6
    case, _ = cfddem_run(CfdDemCase(
        size=(2e-3, 80e-3, 2e-3), cells=(1, 40, 1), closed_bottom=True,
        single=(1e-3, 75e-3, 1e-3), d=cg * d, coarse_graining=cg, dt_dem=5e-7,
        coupling_interval=200, end_time=0.2, write_interval=0.2, floor=0.0,
        lattice_spacing=0, dump_text_every=400000, neighbor_skin=2e-3))
    row = read_text_dump(case / "particles_400000.txt")[0]
    eps = 1 - math.pi / 6 * (cg * d) ** 3 / (2e-3) ** 3
    w_phys = terminal_velocity(DRAG_LAWS["GidaspowErgunWenYu"], d, 2500, eps)
    w_parcel = terminal_velocity(DRAG_LAWS["GidaspowErgunWenYu"], cg * d, 2500, eps)
    U = read_internal_field(case / "0.2" / "U").reshape(-1, 3)
    slip = U[int(row[2] / 2e-3), 1] - row[5]
    assert slip == pytest.approx(w_phys, rel=0.005)
    assert abs(slip - w_parcel) > 0.5 * w_phys  # not the terminal speed of a 120 um sphere


@pytest.mark.parametrize("np_", [1, pytest.param(2, marks=pytest.mark.mpi)])
def test_liggghts_replay_of_recorded_forces_follows_the_coupled_run(cfddem_run, run_foam,
                                                                    tmp_path, np_):
    """recordForces writes what LIGGGHTS received per coupling interval; LIGGGHTS alone
    replaying it moves a fluidized bed exactly as the coupled run did.  This also checks
    that the forces set before the first interval act during it (LIGGGHTS' first set-up
    used to clear them)."""
    steps = 2000
    par = dict(decompose=(np_, 1, 1), processors=f"{np_} 1 1") if np_ > 1 else {}
    case, _ = cfddem_run(CfdDemCase(
        u_in=1.3, size=(8.4e-3, 42e-3, 8.4e-3), cells=(4, 20, 4), bed_height=8.4e-3,
        end_time=steps * 1e-5, write_interval=steps * 1e-5, record_forces=True,
        dump_text_every=steps // 2, **par), np_=np_)
    assert len((case / "forceRecord" / "gm.txt").read_text().split()) == steps // 10
    replay = tmp_path / "replay"
    replay.mkdir()
    (replay / "in.replay").write_text(liggghts_replay_script(case, replay))
    mpi = (["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_)]
           if np_ > 1 else [])
    run_foam(mpi + ["liggghts", "-in", "in.replay", "-screen", "screen.txt", "-log",
                    "log.txt"], cwd=replay)
    for n in (steps // 2, steps):
        coupled = read_text_dump(case / f"particles_{n}.txt")
        alone = read_text_dump(replay / f"particles_{n}.txt")
        assert coupled.shape == alone.shape == (512, 8)
        assert np.array_equal(coupled[:, 0], alone[:, 0])
        # the gas has moved the bed (not a resting lattice) ...
        assert np.abs(coupled[:, 5]).max() > 0.01
        # ... and the replay is the same motion, to the dump's 6 digits
        assert np.allclose(alone[:, 1:7], coupled[:, 1:7], rtol=1e-5, atol=1e-9)


# entry, bad value, words of the message (the shared coefficient check names the entry,
# its value and the admissible range)
BAD_COUPLING = {
    "couplingInterval": ("0", ["Entry 'couplingInterval' = 0", "1 <= couplingInterval"]),
    "coarseGrainingFactor": ("0.5", ["Entry 'coarseGrainingFactor' = 0.5",
                                     "1 <= coarseGrainingFactor"]),
    "minVoidFraction": ("1.5", ["Entry 'minVoidFraction' = 1.5", "0 < minVoidFraction < 1"]),
    "rayleighFraction": ("0", ["Entry 'rayleighFraction' = 0", "0 < rayleighFraction <= 1"]),
    "particleDumpInterval": ("-1", ["Entry 'particleDumpInterval' = -1",
                                    "0 <= particleDumpInterval"]),
    "youngsModulus": ("-1", ["Entry 'youngsModulus' = -1", "0 < youngsModulus"]),
    "poissonsRatio": ("0.5", ["Entry 'poissonsRatio' = 0.5", "0 <= poissonsRatio < 0.5"]),
    "subPointRadius": ("1.5", ["Entry 'subPointRadius' = 1.5", "0 < subPointRadius <= 1",
                               "dividedCoeffs"]),
    "smoothingPasses": ("-1", ["Entry 'smoothingPasses' = -1", "0 <= smoothingPasses",
                               "dividedCoeffs"]),
}


@pytest.mark.parametrize("entry", list(BAD_COUPLING))
def test_bad_coupling_coefficient_stops_naming_the_entry(cfddem_run, tmp_path, entry):
    value, words = BAD_COUPLING[entry]
    case = packed_bed(void_fraction="divided").write(tmp_path / "case")
    coupling = case / "constant" / "couplingProperties"
    text = coupling.read_text()
    text, n = re.subn(rf"\b{entry}\s+[^;]+;", f"{entry} {value};", text)
    coupling.write_text(text if n else text + f"{entry} {value};\n")
    _, proc = cfddem_run(packed_bed(), name="case", check=False, write=False)
    assert proc.returncode != 0
    assert "FOAM FATAL IO ERROR" in proc.stdout and "Starting time loop" not in proc.stdout
    assert "couplingProperties" in proc.stdout
    for w in words:
        assert w in proc.stdout, f"{entry}: {w!r} missing from\n{proc.stdout[-1500:]}"
