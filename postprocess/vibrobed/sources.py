"""vibroBed: turning a path given on the command line into a stream of frames.

A source is an OpenFOAM case folder, a ``.series`` file, a folder or single
file of VTK data, a folder of LIGGGHTS dumps, image files or a video.  The
kind is guessed from the path unless given; the frame grid defaults to the mesh
(OpenFOAM) or the whole image (camera) and must be given for particle dumps.
A source can be read more than once (each ``iter()`` reads the frames again):
the analysis finds the bed surfaces and the time mean in a first pass.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from . import readers
from .errors import VibrobedError
from .frames import Frame, PixelGrid

VIDEO_SUFFIXES = (".mp4", ".avi", ".mov", ".mkv", ".mpg", ".mpeg", ".wmv")
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp")
KINDS = ("auto", "openfoam", "liggghts", "images", "video")


@dataclass(frozen=True)
class SourceOptions:
    kind: str = "auto"
    field: str = "alpha.particles"
    window: tuple[float, float, float, float] | None = None
    pixel_size: float | None = None
    start_time: float = -math.inf
    end_time: float = math.inf
    series: Path | None = None
    field_is_gas_fraction: bool | None = None  # None: yes for 'voidfraction*' fields
    # particles
    dem_timestep: float | None = None
    slab_thickness: float = 0.01
    radius_field: str = "radius"
    # camera
    camera_pixel_size: float | None = None
    origin: tuple[float, float] = (0.0, 0.0)
    fps: float | None = None


@dataclass
class FrameSource:
    kind: str
    description: str
    grid: PixelGrid
    count: int | None  # number of frames, if known before reading
    _open: Callable[[], Iterator[Frame]]  # a fresh pass over the frames on every call
    window_given: bool = False  # the grid is a window the user chose (--window)

    def __iter__(self) -> Iterator[Frame]:
        return self._open()


def _guess_kind(path: Path) -> str:
    if path.is_dir():
        if (path / "postProcessing").is_dir() or (path / "VTK").is_dir() or (path / "constant").is_dir():
            return "openfoam"
        files = sorted(p for p in path.iterdir() if p.is_file())
        if any(p.suffix.lower() in IMAGE_SUFFIXES for p in files):
            return "images"
        vtk_files = [p for p in files if p.suffix in readers.VTK_SUFFIXES or p.suffix == ".series"]
        if vtk_files:
            probe = next((p for p in vtk_files if p.suffix != ".series"), None)
            if probe is not None and probe.suffix in (".vtk", ".vtp"):
                dataset = readers._read_vtk(probe)
                if hasattr(dataset, "point_data") and "radius" in dataset.point_data:
                    return "liggghts"
            return "openfoam"
        raise VibrobedError(f"missing frames: {path} holds no VTK files, images or case folders")
    suffix = path.suffix.lower()
    if suffix in VIDEO_SUFFIXES:
        return "video"
    if suffix in IMAGE_SUFFIXES:
        return "images"
    if suffix in readers.VTK_SUFFIXES or suffix == ".series":
        return "openfoam"
    raise VibrobedError(f"cannot tell what kind of data {path} is; pass --kind")


def _snap_window(x0: float, x1: float, y0: float, y1: float, pixel: float) -> tuple[float, float, float, float]:
    """Largest window from (x0, y0) that is a whole number of pixels (a default window)."""
    nx = max(1, math.floor((x1 - x0) / pixel + 1e-9))
    ny = max(1, math.floor((y1 - y0) / pixel + 1e-9))
    return x0, x0 + nx * pixel, y0, y0 + ny * pixel


def open_source(path: Path, options: SourceOptions) -> FrameSource:
    path = Path(path)
    if not path.exists():
        raise VibrobedError(f"missing frames: {path} does not exist")
    kind = options.kind if options.kind != "auto" else _guess_kind(path)
    if kind == "openfoam":
        if options.series is not None:
            location = Path(options.series)
        elif path.is_dir() and ((path / "postProcessing").is_dir() or (path / "VTK").is_dir()):
            location = readers.find_case_series(path, options.field)
        else:
            location = path
        timed = [t for t in readers.vtk_timed_files(location) if options.start_time <= t.time <= options.end_time]
        if not timed:
            raise VibrobedError(f"missing frames: no frames of {location} in the chosen time range")
        pixel = options.pixel_size or 1e-3
        window = options.window or _snap_window(*readers.mesh_window(timed[0].path), pixel)
        grid = PixelGrid(*window, pixel)
        is_gas = (options.field.startswith("voidfraction") if options.field_is_gas_fraction is None
                  else options.field_is_gas_fraction)
        return FrameSource(kind, f"OpenFOAM field {options.field} from {location}", grid, len(timed),
                           lambda: readers.openfoam_frames(timed, options.field, grid, field_is_gas_fraction=is_gas),
                           options.window is not None)
    if kind == "liggghts":
        if options.window is None or options.pixel_size is None:
            raise VibrobedError("particle dumps need --window X0 X1 Y0 Y1 and --pixel-size (the binning cells)")
        timed = [t for t in readers.liggghts_timed_files(options.series or path, options.dem_timestep)
                 if options.start_time <= t.time <= options.end_time]
        if not timed:
            raise VibrobedError(f"missing frames: no dumps of {path} in the chosen time range")
        grid = PixelGrid(*options.window, options.pixel_size)
        return FrameSource(kind, f"LIGGGHTS dumps in {path}", grid, len(timed),
                           lambda: readers.liggghts_frames(timed, grid, options.slab_thickness, options.radius_field),
                           True)
    if kind in ("images", "video"):
        if options.camera_pixel_size is None:
            raise VibrobedError("camera data need --camera-pixel-size (metres per camera pixel)")
        camera = readers.CameraGeometry(options.camera_pixel_size, *options.origin)
        if kind == "images":
            files: Sequence[Path] = (sorted(p for p in path.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
                                     if path.is_dir() else [path])
            if not files:
                raise VibrobedError(f"missing frames: no images in {path}")
            first = files[0]
        else:
            first = path
        width, height = readers.image_size(first)
        pixel = options.pixel_size or options.camera_pixel_size
        window = options.window or _snap_window(
            camera.origin_x, camera.origin_x + width * camera.pixel_size,
            camera.origin_y, camera.origin_y + height * camera.pixel_size, pixel)
        grid = PixelGrid(*window, pixel)
        if kind == "images":
            if options.fps is None:
                raise VibrobedError("images need --fps (frames per second of the camera)")
            fps = options.fps
            return FrameSource(kind, f"{len(files)} images in {path}", grid, len(files),
                               lambda: readers.image_frames(files, camera, grid, fps), options.window is not None)
        return FrameSource(kind, f"video {path}", grid, None, lambda: readers.video_frames(path, camera, grid, options.fps),
                           options.window is not None)
    raise VibrobedError(f"unknown source kind '{kind}' (choose from {', '.join(KINDS)})")
