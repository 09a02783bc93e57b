"""vibroBed: readers that turn simulation output and camera footage into Frames.

Sources
- OpenFOAM VTK: the ``vtkWrite`` function object (``<case>_<index>.vtm`` with an
  ``internal.vtu`` block plus ``<case>.vtm.series``) and ``foamToVTK`` output
  (``.vtm``/``.vtu``/legacy ``.vtk``).  Cell data are sampled onto the pixel grid
  at the mid-plane of the mesh (2D cases are one cell thick).
- LIGGGHTS ``dump custom/vtk`` particle files: particle volumes binned into
  pixel cells of a quasi-2D slab, giving a solids fraction.
- Camera images (a list of files) or a video (opencv): grey level.
- Our own tables: ``bedMonitor.dat`` and ``frameMotion.dat`` by column name.
- OpenFOAM dictionaries and field files (``internalField``), ASCII or binary, through foamlib.

Every reader is a generator: one frame in memory at a time.  File parsing is
left to pyvista/VTK, foamlib and opencv.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from foamlib import FoamFieldFile, FoamFile

from .errors import VibrobedError
from .frames import GREY_LEVEL, SOLIDS_FRACTION, Frame, PixelGrid

VTK_SUFFIXES = (".vtm", ".vtu", ".vtk", ".vtp", ".vtmb")


@dataclass(frozen=True)
class TimedFile:
    time: float
    path: Path


# --------------------------------------------------------------------------- #
# Time series of files
# --------------------------------------------------------------------------- #


def read_json(path: Path, what: str, missing: str | None = None) -> object:
    """Parsed JSON of a file; a missing or malformed file is bad data naming ``what``."""
    path = Path(path)
    try:
        return json.loads(path.read_text())
    except OSError as error:
        raise VibrobedError(missing or f"cannot read {what} {path}: {error.strerror}") from None
    except json.JSONDecodeError as error:
        raise VibrobedError(f"{what} {path} is not valid JSON: {error.msg}") from None

def read_series_file(series_path: Path) -> list[TimedFile]:
    """Entries of a ParaView ``.series`` JSON file, sorted by time.

    Relative names are relative to the folder of the series file.  A listed
    file that does not exist is an error (a missing frame), not a skip.
    """
    series_path = Path(series_path)
    content = read_json(series_path, "series file")
    entries = content.get("files") if isinstance(content, dict) else None
    if not entries:
        raise VibrobedError(f"series file {series_path} lists no files")
    timed: list[TimedFile] = []
    for entry in entries:
        try:
            path = series_path.parent / str(entry["name"])
            time = float(entry["time"])
        except (KeyError, TypeError, ValueError):
            raise VibrobedError(f"series file {series_path}: bad entry {entry!r}") from None
        if not path.exists():
            raise VibrobedError(f"missing frame: {path} (listed in {series_path.name}) does not exist")
        timed.append(TimedFile(time, path))
    timed.sort(key=lambda item: item.time)
    return timed


def _time_value_of(dataset) -> float | None:
    """The TimeValue field datum OpenFOAM writes into every VTK file, if present."""
    import pyvista as pv

    blocks = [dataset]
    if isinstance(dataset, pv.MultiBlock):
        blocks += [b for _, b in _leaves(dataset) if b is not None]
    for block in blocks:
        if "TimeValue" in block.field_data:
            return float(np.asarray(block.field_data["TimeValue"]).ravel()[0])
    return None


def vtk_timed_files(path: Path) -> list[TimedFile]:
    """Frames of a VTK source: a ``.series`` file, or a folder of VTK files.

    Files in a folder take their time from the TimeValue field data (written by
    vtkWrite and foamToVTK); files without it are refused rather than guessed.
    """
    path = Path(path)
    if path.is_file() and path.suffix == ".series":
        return read_series_file(path)
    if path.is_dir():
        series = sorted(path.glob("*.series"))
        if len(series) == 1:
            return read_series_file(series[0])
        if len(series) > 1:
            names = ", ".join(s.name for s in series)
            raise VibrobedError(f"{path} holds several series files ({names}); pass one of them")
        files = sorted(p for p in path.iterdir() if p.suffix in VTK_SUFFIXES and p.is_file())
        if not files:
            raise VibrobedError(f"missing frames: no VTK files in {path}")
        timed = []
        for file in files:
            time = _time_value_of(_read_vtk(file))
            if time is None:
                raise VibrobedError(
                    f"{file} has no TimeValue field data and there is no .series file: "
                    "cannot tell its time"
                )
            timed.append(TimedFile(time, file))
        timed.sort(key=lambda item: item.time)
        return timed
    if path.is_file() and path.suffix in VTK_SUFFIXES:
        time = _time_value_of(_read_vtk(path))
        return [TimedFile(0.0 if time is None else time, path)]
    raise VibrobedError(f"missing frames: {path} is neither a .series file, a VTK file nor a folder")


def find_case_series(case_dir: Path, field_name: str | None = None) -> Path:
    """The vtkWrite series of a case (under postProcessing/), else foamToVTK's VTK/.

    With several candidates the one whose path mentions the field wins; if that
    does not decide, the user must choose (no silent pick).
    """
    case_dir = Path(case_dir)
    if not case_dir.is_dir():
        raise VibrobedError(f"case directory {case_dir} does not exist")
    for root in (case_dir / "postProcessing", case_dir / "VTK"):
        if not root.is_dir():
            continue
        candidates = sorted(root.rglob("*.series"))
        if field_name and len(candidates) > 1:
            preferred = [c for c in candidates if field_name in str(c.relative_to(case_dir))]
            candidates = preferred or candidates
        if len(candidates) == 1:
            return candidates[0]
        if len(candidates) > 1:
            listing = ", ".join(str(c.relative_to(case_dir)) for c in candidates)
            raise VibrobedError(f"several VTK series in {root}: {listing}; choose one with --series")
        if root.name == "VTK" and any(p.suffix in VTK_SUFFIXES for p in root.iterdir()):
            return root
    raise VibrobedError(
        f"missing frames: no VTK output under {case_dir}/postProcessing (vtkWrite) or {case_dir}/VTK"
    )


# --------------------------------------------------------------------------- #
# OpenFOAM VTK fields
# --------------------------------------------------------------------------- #

def _read_vtk(path: Path):
    import warnings

    import pyvista as pv

    with warnings.catch_warnings(record=True) as caught, pv.VtkErrorCatcher(send_to_logging=False) as catcher:
        warnings.simplefilter("always")
        try:
            dataset = pv.read(str(path))
        except Exception as error:  # VTK raises many types for broken files
            raise VibrobedError(f"corrupt VTK file {path}: {error}".splitlines()[0]) from None
    # VTK readers report errors (also of a multiblock's child files) without
    # raising: a half-read file is corrupt too, never silently partial.
    reader_errors = [w for w in caught if "error" in str(w.message).lower()] + list(catcher.events)
    if reader_errors:
        raise VibrobedError(f"corrupt VTK file {path}: the VTK reader reported an error")
    if dataset is None:
        raise VibrobedError(f"corrupt VTK file {path}: nothing could be read")
    if isinstance(dataset, pv.MultiBlock):
        if not any(leaf is not None and leaf.n_cells > 0 for _, leaf in _leaves(dataset)):
            raise VibrobedError(f"corrupt VTK file {path}: it holds no cells")
    elif dataset.n_points == 0:
        raise VibrobedError(f"corrupt VTK file {path}: it holds no points")
    return dataset


def _leaves(multiblock, prefix: str = ""):
    """(path name, dataset) of every leaf of a multiblock, e.g. ('/internal', grid)."""
    import pyvista as pv

    for index in range(multiblock.n_blocks):
        block = multiblock[index]
        name = f"{prefix}/{multiblock.get_block_name(index)}"
        if isinstance(block, pv.MultiBlock):
            yield from _leaves(block, name)
        else:
            yield name, block


def _volume_mesh(dataset):
    """The cell-volume part of a VTK dataset: the 'internal' block(s) of a multiblock."""
    import pyvista as pv

    if not isinstance(dataset, pv.MultiBlock):
        return dataset
    leaves = [(name, leaf) for name, leaf in _leaves(dataset) if leaf is not None and leaf.n_cells > 0]
    internal = [leaf for name, leaf in leaves if "boundary" not in name]
    volume = [leaf for leaf in internal if isinstance(leaf, pv.UnstructuredGrid)] or internal
    if not volume:
        raise VibrobedError("VTK multiblock has no internal (volume) block")
    if len(volume) == 1:
        return volume[0]
    return pv.merge(volume)  # decomposed output: one piece per processor


def mesh_window(path: Path) -> tuple[float, float, float, float]:
    """(x0, x1, y0, y1) of the volume mesh in a VTK file."""
    bounds = _volume_mesh(_read_vtk(path)).bounds
    return (bounds[0], bounds[1], bounds[2], bounds[3])


class CellSampler:
    """Maps pixel centres to mesh cells once, then samples any cell field by indexing.

    The mesh of a container-frame case does not move, so the (costly) cell
    location runs once per mesh; a changed cell count triggers a new mapping.
    """

    def __init__(self, grid: PixelGrid) -> None:
        self.grid = grid
        self._cell_of_pixel: np.ndarray | None = None
        self._mesh_key: tuple | None = None

    def _map(self, mesh) -> np.ndarray:
        key = (mesh.n_cells, mesh.n_points, tuple(np.round(mesh.bounds, 12)))
        if self._cell_of_pixel is None or key != self._mesh_key:
            x, y = self.grid.pixel_centres()
            z_mid = 0.5 * (mesh.bounds[4] + mesh.bounds[5])
            points = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, z_mid)])
            self._cell_of_pixel = np.asarray(mesh.find_containing_cell(points), dtype=np.int64)
            self._mesh_key = key
        return self._cell_of_pixel

    def sample(self, mesh, field_name: str, source: str) -> np.ndarray:
        if field_name in mesh.cell_data:
            values = np.asarray(mesh.cell_data[field_name])
        elif field_name in mesh.point_data:
            values = np.asarray(mesh.point_data_to_cell_data().cell_data[field_name])
        else:
            available = sorted(set(mesh.cell_data.keys()) | set(mesh.point_data.keys()))
            raise VibrobedError(
                f"unknown field name '{field_name}' in {source}; available: "
                f"{', '.join(available) or 'none'}"
            )
        if values.ndim != 1:
            raise VibrobedError(f"field '{field_name}' in {source} is not a scalar field")
        cells = self._map(mesh)
        inside = cells >= 0
        if not inside.any():
            raise VibrobedError(f"empty window: no pixel of the window lies inside the mesh of {source}")
        sampled = np.full(cells.shape, np.nan, dtype=np.float32)
        sampled[inside] = values[cells[inside]]
        return sampled.reshape(self.grid.shape)


def openfoam_frames(
    timed_files: Sequence[TimedFile],
    field_name: str,
    grid: PixelGrid,
    start_time: float = -np.inf,
    end_time: float = np.inf,
    field_is_gas_fraction: bool = False,
) -> Iterator[Frame]:
    """Frames of one OpenFOAM field sampled on ``grid``, in time order.

    Frames hold solids fraction: a gas-fraction field (CFD-DEM ``voidfraction``)
    is turned into 1 - value.
    """
    sampler = CellSampler(grid)
    for item in timed_files:
        if not start_time <= item.time <= end_time:
            continue
        mesh = _volume_mesh(_read_vtk(item.path))
        data = sampler.sample(mesh, field_name, item.path.name)
        if field_is_gas_fraction:
            data = 1.0 - data
        yield Frame(data, item.time, grid, SOLIDS_FRACTION, str(item.path))



# --------------------------------------------------------------------------- #
# Our own .dat files: bedMonitor and the frame-motion log
# --------------------------------------------------------------------------- #

#: Columns of postProcessing/frameMotion/<startTime>/frameMotion.dat (both solvers, SI).
FRAME_MOTION_COLUMNS = ("t", "x_x", "x_y", "x_z", "v_x", "v_y", "v_z", "a_x", "a_y", "a_z",
                        "gEff_x", "gEff_y", "gEff_z")


def _start_time_files(root: Path, pattern: str) -> list[Path]:
    """Non-empty files ``<root>/<startTime>/<pattern>`` in start-time order (restarts joined)."""
    return sorted((f for f in root.glob(f"*/{pattern}") if f.stat().st_size > 0),
                  key=lambda f: float(f.parent.name))


def _read_headed_table(files: Sequence[Path], first: str, what: str) -> dict[str, np.ndarray]:
    """Columns by name of whitespace tables whose ``#`` header line starts with ``first``.

    Header tokens in parentheses (a units note such as ``(SI)``) are not columns.  Rows of
    the files are joined in order; non-finite entries are kept.
    """
    cols: list[str] | None = None
    rows: list[list[float]] = []
    for f in files:
        for line in f.read_text().splitlines():
            if line.startswith("#"):
                tokens = line[1:].split()
                if tokens[:1] == [first]:
                    cols = [t for t in tokens if not t.startswith("(")]
            elif line.strip():
                rows.append([float(x) for x in line.split()])
    if cols is None or not rows:
        raise VibrobedError(f"{what}: no '# {first} ...' header or no data")
    data = np.array(rows, dtype=float)
    if data.ndim != 2 or data.shape[1] != len(cols):
        raise VibrobedError(f"{what}: {len(cols)} header columns but rows of another length")
    return {c: data[:, k] for k, c in enumerate(cols)}


def read_bed_monitor(case_dir: Path, name: str = "bedMonitor") -> dict[str, np.ndarray]:
    """Columns of ``postProcessing/<name>/<startTime>/bedMonitor*.dat`` by header name
    (``Time``, ``dp``, ``Ms``, ...), the start-time folders of a restarted run joined in order.
    Non-finite entries are kept (a check may want to see them)."""
    root = Path(case_dir) / "postProcessing" / name
    files = _start_time_files(root, "bedMonitor*.dat")
    if not files:
        raise VibrobedError(f"{root}: no bedMonitor output")
    return _read_headed_table(files, "Time", f"{root} (bedMonitor)")


def read_frame_motion(path: Path) -> dict[str, np.ndarray]:
    """The frame-motion log of either solver by column name (``FRAME_MOTION_COLUMNS``: t,
    displacement x_*, velocity v_*, acceleration a_*, effective gravity gEff_*; SI).

    ``path`` is a case (every ``postProcessing/frameMotion/<startTime>/frameMotion.dat``,
    restarts joined in order) or one frameMotion.dat file.
    """
    path = Path(path)
    if path.is_file():
        files = [path]
    else:
        files = _start_time_files(path / "postProcessing" / "frameMotion", "frameMotion.dat")
        if not files:
            raise VibrobedError(f"{path}: no postProcessing/frameMotion/*/frameMotion.dat")
    table = _read_headed_table(files, "t", f"{path} (frameMotion.dat)")
    if tuple(table) != FRAME_MOTION_COLUMNS:
        raise VibrobedError(f"{path}: frameMotion.dat columns {' '.join(table)}, expected "
                            + " ".join(FRAME_MOTION_COLUMNS))
    return table


def frame_motion_vectors(table: dict[str, np.ndarray], quantity: str) -> np.ndarray:
    """(n, 3) array of one vector of the frame-motion log: ``x``, ``v``, ``a`` or ``gEff``."""
    return np.column_stack([table[f"{quantity}_{c}"] for c in "xyz"])


# --------------------------------------------------------------------------- #
# OpenFOAM dictionaries and fields (foamlib: ASCII and binary)
# --------------------------------------------------------------------------- #

def read_internal_field(path: Path) -> np.ndarray:
    """internalField of an OpenFOAM field file: (n,) for scalars, (n, k) for vectors/tensors.

    A uniform field gives one row (shape (1,) or (1, k)); the mesh size is not in the file.
    """
    try:
        field = FoamFieldFile(Path(path))
        value = field.internal_field
        scalar = "Scalar" in str(field.class_)
    except (OSError, KeyError, ValueError) as error:
        raise VibrobedError(f"cannot read internalField of {path}: {error}") from None
    data = np.asarray(value, dtype=float)
    if data.ndim == 0:
        return data.reshape(1)
    if data.ndim == 1 and not scalar:
        return data.reshape(1, -1)          # uniform vector/tensor
    return data


def read_foam_dictionary(path: Path) -> dict:
    """An OpenFOAM dictionary file as nested dicts (foamlib's values: numbers, lists, strings,
    ``Dimensioned``)."""
    try:
        return FoamFile(Path(path)).as_dict()
    except OSError as error:
        raise VibrobedError(f"cannot read {path}: {error.strerror}") from None
    except ValueError as error:
        raise VibrobedError(f"cannot parse {path}: {error}") from None


def _number(value: object, where: str) -> float:
    """A dictionary scalar, plain or dimensioned (``frequency [0 0 -1 0 0] 5``)."""
    value = getattr(value, "value", value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise VibrobedError(f"{where}: '{value}' is not a number")
    return float(value)


def frame_motion_frequency(case_dir: Path) -> float | None:
    """Vibration frequency [Hz] from constant/frameMotionProperties, None if not periodic.

    Only the ``sinusoidal`` model has a frequency; ``none`` and ``table`` give None.
    """
    path = Path(case_dir) / "constant" / "frameMotionProperties"
    if not path.is_file():
        return None
    entries = read_foam_dictionary(path)
    if entries.get("frameMotion", "none") != "sinusoidal":
        return None
    coeffs = entries.get("sinusoidalCoeffs")
    if not isinstance(coeffs, dict) or "frequency" not in coeffs:
        raise VibrobedError(f"{path}: sinusoidalCoeffs has no 'frequency' entry")
    frequency = _number(coeffs["frequency"], f"{path}: frequency")
    if frequency <= 0:
        raise VibrobedError(f"{path}: frequency must be positive, got {frequency}")
    return frequency


def frame_motion_start(case_dir: Path) -> float:
    """Time [s] at which the sinusoidal motion reaches full amplitude: startTime + rampPeriods / f.

    0 when the case has no sinusoidal motion or the entries are absent.
    """
    frequency = frame_motion_frequency(case_dir)
    if frequency is None:
        return 0.0
    path = Path(case_dir) / "constant" / "frameMotionProperties"
    coeffs = read_foam_dictionary(path)["sinusoidalCoeffs"]
    start = _number(coeffs.get("startTime", 0), f"{path}: startTime")
    ramp = _number(coeffs.get("rampPeriods", 0), f"{path}: rampPeriods")
    return start + ramp / frequency


# --------------------------------------------------------------------------- #
# LIGGGHTS particle dumps
# --------------------------------------------------------------------------- #

_STEP_IN_NAME = re.compile(r"(\d+)(?=\.[^.]+$)")


def liggghts_timed_files(path: Path, dem_timestep: float | None) -> list[TimedFile]:
    """Dump files with times = step (the number in the file name) x DEM time step.

    A ``.series`` file, if given, supplies the times instead.
    """
    path = Path(path)
    if path.is_file() and path.suffix == ".series":
        return read_series_file(path)
    files = sorted(p for p in path.glob("*") if p.suffix in (".vtk", ".vtp", ".vtu")) if path.is_dir() else [path]
    if not files or not files[0].exists():
        raise VibrobedError(f"missing frames: no LIGGGHTS VTK dumps at {path}")
    if dem_timestep is None or dem_timestep <= 0:
        raise VibrobedError("LIGGGHTS dumps need --dem-timestep (the DEM time step, s) to get frame times")
    timed = []
    for file in files:
        match = _STEP_IN_NAME.search(file.name)
        if match is None:
            raise VibrobedError(f"cannot find the time step number in the dump name {file.name}")
        timed.append(TimedFile(int(match.group(1)) * dem_timestep, file))
    timed.sort(key=lambda item: item.time)
    return timed


def bin_particles(
    positions: np.ndarray, radii: np.ndarray, grid: PixelGrid, slab_thickness: float
) -> np.ndarray:
    """Solids fraction per pixel cell: sum of particle volumes / (pixel area x slab thickness).

    Each particle's whole volume goes to the cell holding its centre, so the
    total particle volume inside the window is conserved exactly; particles
    outside the window are left out.
    """
    if slab_thickness <= 0:
        raise VibrobedError(f"slab thickness must be positive, got {slab_thickness}")
    columns = np.floor((positions[:, 0] - grid.x0) / grid.pixel_size).astype(np.int64)
    rows = np.floor((positions[:, 1] - grid.y0) / grid.pixel_size).astype(np.int64)
    inside = (columns >= 0) & (columns < grid.nx) & (rows >= 0) & (rows < grid.ny)
    volumes = (4.0 / 3.0) * np.pi * radii[inside] ** 3
    flat_index = rows[inside] * grid.nx + columns[inside]
    volume_per_cell = np.bincount(flat_index, weights=volumes, minlength=grid.nx * grid.ny)
    return (volume_per_cell / (grid.pixel_area * slab_thickness)).reshape(grid.shape)


def liggghts_frames(
    timed_files: Sequence[TimedFile],
    grid: PixelGrid,
    slab_thickness: float,
    radius_field: str = "radius",
) -> Iterator[Frame]:
    for item in timed_files:
        particles = _read_vtk(item.path)
        if radius_field not in particles.point_data:
            available = ", ".join(sorted(particles.point_data.keys())) or "none"
            raise VibrobedError(
                f"unknown field name '{radius_field}' in {item.path.name}; available: {available}"
            )
        radii = np.asarray(particles.point_data[radius_field], dtype=float).ravel()
        data = bin_particles(np.asarray(particles.points, dtype=float), radii, grid, slab_thickness)
        yield Frame(data.astype(np.float32), item.time, grid, SOLIDS_FRACTION, str(item.path))


# --------------------------------------------------------------------------- #
# Camera images and video
# --------------------------------------------------------------------------- #

@dataclass(frozen=True)
class CameraGeometry:
    """Physical placement of camera pixels: size [m] and the image's bottom-left corner."""

    pixel_size: float
    origin_x: float = 0.0
    origin_y: float = 0.0


def _camera_frame(image: np.ndarray, camera: CameraGeometry, grid: PixelGrid, time: float, source: str) -> Frame:
    import cv2

    if image.ndim == 3:
        image = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    image = np.flipud(image)  # camera row 0 is the top; ours is the bottom
    c0 = (grid.x0 - camera.origin_x) / camera.pixel_size
    c1 = (grid.x1 - camera.origin_x) / camera.pixel_size
    r0 = (grid.y0 - camera.origin_y) / camera.pixel_size
    r1 = (grid.y1 - camera.origin_y) / camera.pixel_size
    ic0, ic1, ir0, ir1 = (int(round(v)) for v in (c0, c1, r0, r1))
    if ic0 < 0 or ir0 < 0 or ic1 > image.shape[1] or ir1 > image.shape[0]:
        raise VibrobedError(
            f"empty window: window reaches outside the {image.shape[1]}x{image.shape[0]} image {source}"
        )
    crop = np.ascontiguousarray(image[ir0:ir1, ic0:ic1]).astype(np.float32)
    if crop.shape != grid.shape:
        # INTER_AREA averages camera pixels into the coarser analysis pixels.
        crop = cv2.resize(crop, (grid.nx, grid.ny), interpolation=cv2.INTER_AREA)
    return Frame(crop, time, grid, GREY_LEVEL, source)


def image_frames(
    paths: Sequence[Path], camera: CameraGeometry, grid: PixelGrid, fps: float, start_time: float = 0.0
) -> Iterator[Frame]:
    """Frames of a list of image files taken at ``fps`` frames per second."""
    import cv2

    if fps <= 0:
        raise VibrobedError("images need a positive --fps")
    if not paths:
        raise VibrobedError("missing frames: no image files")
    for index, path in enumerate(paths):
        image = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
        if image is None:
            raise VibrobedError(f"cannot read image {path}")
        yield _camera_frame(image, camera, grid, start_time + index / fps, str(path))


def video_frames(
    path: Path, camera: CameraGeometry, grid: PixelGrid, fps: float | None = None, start_time: float = 0.0
) -> Iterator[Frame]:
    """Frames of a video file; the frame rate comes from the file unless given."""
    import cv2

    capture = cv2.VideoCapture(str(path))
    if not capture.isOpened():
        raise VibrobedError(f"cannot open video {path}")
    try:
        rate = fps or capture.get(cv2.CAP_PROP_FPS)
        if not rate or rate <= 0:
            raise VibrobedError(f"video {path} has no frame rate; pass --fps")
        index = 0
        while True:
            ok, image = capture.read()
            if not ok:
                break
            yield _camera_frame(image, camera, grid, start_time + index / rate, f"{path}#{index}")
            index += 1
        if index == 0:
            raise VibrobedError(f"missing frames: video {path} holds no frames")
    finally:
        capture.release()


def image_size(path: Path) -> tuple[int, int]:
    """(width, height) in camera pixels of an image or the first frame of a video."""
    import cv2

    image = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if image is None:
        capture = cv2.VideoCapture(str(path))
        ok, image = capture.read()
        capture.release()
        if not ok:
            raise VibrobedError(f"cannot read image or video {path}")
    return image.shape[1], image.shape[0]
