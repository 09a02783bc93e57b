"""vibroBed tests: readers round-trip through real VTK files and images.

License: GPL-3.0-or-later
"""

import json

import cv2
import meshio
import numpy as np
import pytest

from vtk_cases import alpha_field, slab_mesh, write_frame_motion, write_liggghts_dump, write_vtkwrite_series
from vibrobed import readers
from vibrobed.errors import VibrobedError
from vibrobed.frames import GREY_LEVEL, PixelGrid


def _expected_on_grid(grid: PixelGrid, cell: float, time: float) -> np.ndarray:
    """Cell value of the cell holding each pixel centre (piecewise-constant sampling)."""
    x, y = grid.pixel_centres()
    cx = (np.floor(x / cell) + 0.5) * cell
    cy = (np.floor(y / cell) + 0.5) * cell
    return alpha_field(np.column_stack([cx.ravel(), cy.ravel()]), time).reshape(grid.shape)


def test_vtkwrite_multiblock_and_series_round_trip(tmp_path):
    case = tmp_path / "bed"
    series = write_vtkwrite_series(case, [0.0, 0.025, 0.05])
    timed = readers.vtk_timed_files(series)
    assert [t.time for t in timed] == [0.0, 0.025, 0.05]
    assert readers.find_case_series(case) == series
    grid = PixelGrid(0.0, 0.2, 0.0, 0.35, 0.0025)  # two pixels per 5 mm cell
    frames = list(readers.openfoam_frames(timed, "alpha.particles", grid))
    assert len(frames) == 3
    for frame in frames:
        assert frame.data.shape == (140, 80)
        assert np.allclose(frame.data, _expected_on_grid(grid, 0.005, frame.time), atol=1e-6)


def test_window_outside_the_mesh_gives_nan_pixels_and_sub_window_works(tmp_path):
    series = write_vtkwrite_series(tmp_path / "c", [0.1])
    timed = readers.vtk_timed_files(series)
    grid = PixelGrid(0.15, 0.25, 0.1, 0.2, 0.005)  # half outside on the right
    frame = next(readers.openfoam_frames(timed, "alpha.particles", grid))
    inside = grid.x_centres() < 0.2
    assert np.isnan(frame.data[:, ~inside]).all() and np.isfinite(frame.data[:, inside]).all()
    with pytest.raises(VibrobedError, match="empty window"):
        next(readers.openfoam_frames(timed, "alpha.particles", PixelGrid(1.0, 1.1, 1.0, 1.1, 0.01)))


def test_foamtovtk_style_files_without_series_use_time_value(tmp_path):
    folder = tmp_path / "VTK"
    folder.mkdir()
    mesh = slab_mesh(0.1, 0.1, 0.01)
    for index, time in enumerate([0.2, 0.1]):  # written out of order on purpose
        grid = mesh.copy()
        grid.cell_data["alpha.particles"] = alpha_field(grid.cell_centers().points, time)
        grid.field_data["TimeValue"] = np.array([time])
        grid.save(folder / f"case_{index}.vtk", binary=True)  # legacy format, as foamToVTK -legacy
    timed = readers.vtk_timed_files(folder)
    assert [t.time for t in timed] == [0.1, 0.2]
    grid = PixelGrid(0.0, 0.1, 0.0, 0.1, 0.005)
    frame = next(readers.openfoam_frames(timed, "alpha.particles", grid))
    assert np.allclose(frame.data, _expected_on_grid(grid, 0.01, 0.1), atol=1e-6)


def test_meshio_written_vtu_reads_and_gas_fraction_fields_invert(tmp_path):
    mesh = slab_mesh(0.05, 0.05, 0.01)
    voidfraction = np.linspace(0.4, 1.0, mesh.n_cells)
    hexes = mesh.cells.reshape(-1, 9)[:, 1:][:, [0, 1, 3, 2, 4, 5, 7, 6]]  # voxel -> hexahedron order
    meshio.write(tmp_path / "frame.vtu", meshio.Mesh(np.asarray(mesh.points), [("hexahedron", hexes)],
                                                     cell_data={"voidfraction": [voidfraction]}))
    timed = readers.vtk_timed_files(tmp_path / "frame.vtu")
    grid = PixelGrid(0.0, 0.05, 0.0, 0.05, 0.01)
    frame = next(readers.openfoam_frames(timed, "voidfraction", grid, field_is_gas_fraction=True))
    assert np.allclose(np.sort(frame.data.ravel()), np.sort(1.0 - voidfraction), atol=1e-6)


def test_unknown_field_missing_frame_and_corrupt_file(tmp_path):
    series = write_vtkwrite_series(tmp_path / "c", [0.0, 0.1])
    timed = readers.vtk_timed_files(series)
    grid = PixelGrid(0.0, 0.2, 0.0, 0.35, 0.01)
    with pytest.raises(VibrobedError, match=r"unknown field name 'alpha\.air'.*alpha\.particles"):
        next(readers.openfoam_frames(timed, "alpha.air", grid))
    content = json.loads(series.read_text())
    content["files"].append({"name": "c_99.vtm", "time": 0.2})
    series.write_text(json.dumps(content))
    with pytest.raises(VibrobedError, match="missing frame"):
        readers.vtk_timed_files(series)
    broken = tmp_path / "broken.vtu"
    broken.write_text("<VTKFile type='UnstructuredGrid'> garbage")
    with pytest.raises(VibrobedError, match="corrupt VTK file"):
        next(readers.openfoam_frames([readers.TimedFile(0.0, broken)], "alpha.particles", grid))


def test_particle_binning_conserves_volume_and_gives_packing_fraction(tmp_path):
    rng = np.random.default_rng(2)
    count = 20000
    positions = np.column_stack([rng.uniform(0, 0.05, count), rng.uniform(0, 0.03, count), rng.uniform(0, 0.01, count)])
    radii = rng.uniform(0.4e-3, 0.6e-3, count)
    dump = write_liggghts_dump(tmp_path / "dump12000.vtk", positions, radii)
    timed = readers.liggghts_timed_files(tmp_path, dem_timestep=1e-5)
    assert timed[0].time == pytest.approx(0.12) and timed[0].path == dump
    grid = PixelGrid(0.0, 0.05, 0.0, 0.05, 0.005)
    frame = next(readers.liggghts_frames(timed, grid, slab_thickness=0.01))
    cell_volume = grid.pixel_area * 0.01
    total = (4 / 3) * np.pi * np.sum(radii**3)
    assert frame.data.sum() * cell_volume == pytest.approx(total, rel=1e-5)
    expected_alpha = total / (0.05 * 0.03 * 0.01)  # uniform over the filled part
    filled = grid.y_centres() < 0.03
    assert frame.data[filled].mean() == pytest.approx(expected_alpha, rel=0.02)
    assert np.all(frame.data[~filled] == 0)
    with pytest.raises(VibrobedError, match="dem-timestep"):
        readers.liggghts_timed_files(tmp_path, dem_timestep=None)


def test_images_are_flipped_cropped_and_timed(tmp_path):
    image = np.zeros((100, 60), np.uint8)  # 100 rows (top first) x 60 columns, 1 mm pixels
    image[:10, :] = 200  # bright band at the TOP of the picture
    paths = []
    for k in range(3):
        path = tmp_path / f"img_{k:03d}.png"
        cv2.imwrite(str(path), image)
        paths.append(path)
    camera = readers.CameraGeometry(pixel_size=1e-3)
    grid = PixelGrid(0.0, 0.06, 0.05, 0.1, 2e-3)  # upper half, 2 mm pixels
    frames = list(readers.image_frames(paths, camera, grid, fps=50.0))
    assert [f.time for f in frames] == pytest.approx([0.0, 0.02, 0.04])
    assert frames[0].quantity == GREY_LEVEL and frames[0].data.shape == (25, 30)
    assert np.all(frames[0].data[-5:] == 200) and np.all(frames[0].data[:-5] == 0)
    with pytest.raises(VibrobedError, match="empty window"):
        next(readers.image_frames(paths, camera, PixelGrid(0.0, 0.2, 0.0, 0.1, 1e-3), fps=50.0))


def test_video_frames(tmp_path):
    path = tmp_path / "clip.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 25.0, (64, 48), False)
    if not writer.isOpened():
        pytest.skip("this opencv build cannot write MJPG video")
    for k in range(5):
        writer.write(np.full((48, 64), 40 * k, np.uint8))
    writer.release()
    grid = PixelGrid(0.0, 0.064, 0.0, 0.048, 1e-3)
    frames = list(readers.video_frames(path, readers.CameraGeometry(1e-3), grid))
    assert len(frames) == 5
    assert frames[4].time == pytest.approx(4 / 25)
    assert np.mean(frames[4].data) == pytest.approx(160, abs=3)


def test_bed_monitor_joins_restart_folders_by_header_name(tmp_path):
    from vibrobed.readers import read_bed_monitor

    header = "# Bed monitor\n# Time  p_bottom  p_top  dp  Vs  Ms  hInventory  hThreshold\n"
    for start, rows in (("0", [(0.1, 1.0), (0.2, 2.0)]), ("0.2", [(0.3, 3.0)])):
        d = tmp_path / "postProcessing" / "bedMonitor" / start
        d.mkdir(parents=True)
        (d / "bedMonitor.dat").write_text(header + "".join(
            f"{t} 1 0 {dp} 0 0.5 0.1 0.1\n" for t, dp in rows))
    bm = read_bed_monitor(tmp_path)
    assert list(bm["Time"]) == [0.1, 0.2, 0.3] and list(bm["dp"]) == [1.0, 2.0, 3.0]
    assert bm["Ms"].shape == (3,)


def test_bed_monitor_missing_output_is_named(tmp_path):
    from vibrobed.errors import VibrobedError
    from vibrobed.readers import read_bed_monitor

    with pytest.raises(VibrobedError, match="no bedMonitor output"):
        read_bed_monitor(tmp_path)


# ----------------------------------------------------------------- frame-motion log
FRAME_HEADER = ("# frame motion model: sinusoidal\n# direction: (0 1 0)\n# period [s]: 0.2\n"
                "# t  x_x x_y x_z  v_x v_y v_z  a_x a_y a_z  gEff_x gEff_y gEff_z  (SI)\n")


def _frame_rows(t: np.ndarray, amplitude: float = 2e-3, omega: float = 10 * np.pi) -> str:
    y = amplitude * np.sin(omega * t)
    v = amplitude * omega * np.cos(omega * t)
    a = -amplitude * omega**2 * np.sin(omega * t)
    return "".join(f"{ti} 0 {yi} 0 0 {vi} 0 0 {ai} 0 0 {-9.81 - ai} 0\n"
                   for ti, yi, vi, ai in zip(t, y, v, a))


def test_frame_motion_by_header_columns_restarts_joined(tmp_path):
    t = np.linspace(0.001, 0.2, 40)
    for start, part in (("0", t[:25]), ("0.125", t[25:])):
        d = tmp_path / "postProcessing" / "frameMotion" / start
        d.mkdir(parents=True)
        (d / "frameMotion.dat").write_text(FRAME_HEADER + _frame_rows(part))
    fm = readers.read_frame_motion(tmp_path)
    assert tuple(fm) == readers.FRAME_MOTION_COLUMNS
    assert np.allclose(fm["t"], t)
    # g_eff = g - a: the vertical effective gravity is -9.81 minus the frame acceleration
    assert np.allclose(fm["gEff_y"] + fm["a_y"], -9.81)
    assert np.allclose(fm["x_y"], 2e-3 * np.sin(10 * np.pi * t))
    g_eff = readers.frame_motion_vectors(fm, "gEff")
    assert g_eff.shape == (40, 3) and np.all(g_eff[:, [0, 2]] == 0)
    one = readers.read_frame_motion(tmp_path / "postProcessing" / "frameMotion" / "0" / "frameMotion.dat")
    assert len(one["t"]) == 25


def test_frame_motion_with_other_columns_is_refused(tmp_path):
    f = tmp_path / "frameMotion.dat"
    f.write_text("# t  y  v\n0.1 0 0\n")
    with pytest.raises(VibrobedError, match="expected t x_x"):
        readers.read_frame_motion(f)
    f.write_text(FRAME_HEADER + "0.1 0 0\n")
    with pytest.raises(VibrobedError, match="rows of another length"):
        readers.read_frame_motion(f)
    with pytest.raises(VibrobedError, match="no postProcessing/frameMotion"):
        readers.read_frame_motion(tmp_path / "nocase")


# ----------------------------------------------------------------- dictionaries (foamlib)
def test_dictionary_nested_entries_comments_lists_and_dimensions(tmp_path):
    path = tmp_path / "frameMotionProperties"
    path.write_text("""
    /* header */ FoamFile { version 2.0; format ascii; class dictionary; object frameMotionProperties; }
    frameMotion sinusoidal; // the model
    sinusoidalCoeffs { amplitude 4.5e-3; frequency [0 0 -1 0 0] 7.5; direction (0 1 0); }
    tableCoeffs { file "<constant>/shaker.dat"; }
    """)
    entries = readers.read_foam_dictionary(path)
    assert entries["frameMotion"] == "sinusoidal"
    assert list(entries["sinusoidalCoeffs"]["direction"]) == [0, 1, 0]
    assert entries["sinusoidalCoeffs"]["frequency"].value == 7.5
    assert entries["tableCoeffs"]["file"] == '"<constant>/shaker.dat"'
    path.write_text("a { b 1;")
    with pytest.raises(VibrobedError, match="cannot parse"):
        readers.read_foam_dictionary(path)


def test_frequency_from_case(tmp_path):
    assert readers.frame_motion_frequency(tmp_path) is None  # no file: no motion
    write_frame_motion(tmp_path, 6.25)
    assert readers.frame_motion_frequency(tmp_path) == 6.25
    props = tmp_path / "constant" / "frameMotionProperties"
    props.write_text("frameMotion table; tableCoeffs { file x; }")
    assert readers.frame_motion_frequency(tmp_path) is None
    props.write_text("frameMotion sinusoidal; sinusoidalCoeffs { }")
    with pytest.raises(VibrobedError, match="no 'frequency'"):
        readers.frame_motion_frequency(tmp_path)
    props.write_text("frameMotion sinusoidal; sinusoidalCoeffs { frequency -2; }")
    with pytest.raises(VibrobedError, match="must be positive"):
        readers.frame_motion_frequency(tmp_path)


def test_motion_start_from_start_time_and_ramp(tmp_path):
    assert readers.frame_motion_start(tmp_path) == 0.0
    (tmp_path / "constant").mkdir()
    (tmp_path / "constant" / "frameMotionProperties").write_text(
        "frameMotion sinusoidal; sinusoidalCoeffs { frequency 5; startTime 0.5; rampPeriods 3; }")
    assert readers.frame_motion_start(tmp_path) == pytest.approx(0.5 + 3 / 5)


# ----------------------------------------------------------------- fields (foamlib)
def _field(path, cls: str, internal: str) -> None:
    path.write_text(f"FoamFile {{ version 2.0; format ascii; class {cls}; object {path.name}; }}\n"
                    f"dimensions [0 0 0 0 0 0 0];\ninternalField {internal};\n"
                    "boundaryField { walls { type zeroGradient; } }\n")


def test_internal_field_uniform_and_nonuniform(tmp_path):
    _field(tmp_path / "alpha", "volScalarField", "nonuniform List<scalar> 3(0.1 0.55 0.6)")
    assert np.allclose(readers.read_internal_field(tmp_path / "alpha"), [0.1, 0.55, 0.6])
    _field(tmp_path / "a0", "volScalarField", "uniform 0.4")
    assert readers.read_internal_field(tmp_path / "a0").tolist() == [0.4]
    _field(tmp_path / "U", "volVectorField", "nonuniform List<vector> 2((1 2 3) (4 5 6))")
    assert readers.read_internal_field(tmp_path / "U").tolist() == [[1, 2, 3], [4, 5, 6]]
    _field(tmp_path / "U0", "volVectorField", "uniform (0 0.2 0)")
    assert readers.read_internal_field(tmp_path / "U0").tolist() == [[0, 0.2, 0]]
    with pytest.raises(VibrobedError, match="cannot read internalField"):
        readers.read_internal_field(tmp_path / "missing")


def test_internal_field_binary_matches_ascii(tmp_path):
    from foamlib import FoamFieldFile

    values = np.linspace(0.0, 0.6, 7)
    ascii_ = tmp_path / "ascii"
    _field(ascii_, "volScalarField", "nonuniform List<scalar> 7(" + " ".join(map(str, values)) + ")")
    binary = tmp_path / "binary"
    binary.write_text(ascii_.read_text())
    f = FoamFieldFile(binary)
    f.format = "binary"
    f.internal_field = values            # foamlib writes the list in binary
    raw = binary.read_bytes()
    assert b"binary" in raw[:200] and b"7(0 " not in raw and b"7(0." not in raw
    assert np.array_equal(readers.read_internal_field(binary), readers.read_internal_field(ascii_))


def test_read_json_names_what_is_missing_or_malformed(tmp_path):
    from vibrobed.readers import read_json
    good = tmp_path / "good.json"
    good.write_text('{"points": [1, 2]}')
    assert read_json(good, "structure map") == {"points": [1, 2]}
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(VibrobedError, match="structure map .*bad.json is not valid JSON"):
        read_json(bad, "structure map")
    with pytest.raises(VibrobedError, match="cannot read series file"):
        read_json(tmp_path / "absent.json", "series file")
    with pytest.raises(VibrobedError, match="run it first"):
        read_json(tmp_path / "absent.json", "summary", missing="no summary: run it first")
