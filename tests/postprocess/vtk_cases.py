"""vibroBed tests: writers of small VTK data sets shaped like OpenFOAM's and LIGGGHTS' output.

- ``write_vtkwrite_series``: postProcessing/<name>/<case>_<index>.vtm with an
  'internal' unstructured grid (one cell thick, cell data) and a 'boundary'
  block, plus <case>.vtm.series, as the vtkWrite function object writes them.
- ``write_frames_case``: a case folder whose vtkWrite-like output holds given
  frames (one mesh cell per pixel), to run ``vibrobed`` on known data;
- ``write_liggghts_dump``: a legacy VTK polydata file of particle centres with
  a 'radius' point field, as LIGGGHTS ``dump custom/vtk`` writes it.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyvista as pv


def slab_mesh(width: float = 0.2, height: float = 0.35, cell: float = 0.005, depth: float = 0.01) -> pv.UnstructuredGrid:
    nx, ny = int(round(width / cell)), int(round(height / cell))
    image = pv.ImageData(dimensions=(nx + 1, ny + 1, 2), spacing=(cell, cell, depth), origin=(0.0, 0.0, 0.0))
    return image.cast_to_unstructured_grid()


def alpha_field(centres: np.ndarray, time: float) -> np.ndarray:
    """A smooth, time-dependent solids fraction to recognise after sampling."""
    x, y = centres[:, 0], centres[:, 1]
    return (0.3 + 0.25 * np.sin(40 * x + 5 * time) * np.cos(20 * y)).astype(np.float32)


_VTM_TEMPLATE = """<?xml version='1.0'?>
<VTKFile type='vtkMultiBlockDataSet' version='1.0' byte_order='LittleEndian' header_type='UInt64'>
  <vtkMultiBlockDataSet>
    <DataSet name='internal' file='{stem}/internal.vtu' />
    <Block name='boundary'>
      <DataSet name='walls' file='{stem}/boundary/walls.vtp' />
    </Block>
  </vtkMultiBlockDataSet>
  <FieldData>
    <DataArray type='Float32' Name='TimeValue' NumberOfTuples='1' format='ascii'>
{time}
    </DataArray>
  </FieldData>
</VTKFile>
"""


def write_vtkwrite_series(case: Path, times, field: str = "alpha.particles", name: str = "vtkWrite",
                          mesh: pv.UnstructuredGrid | None = None) -> Path:
    """The layout OpenFOAM v1912's vtkWrite produces (checked against a real run):
    <case>_<index>.vtm naming <case>_<index>/internal.vtu and boundary/<patch>.vtp."""
    mesh = slab_mesh() if mesh is None else mesh
    out = case / "postProcessing" / name
    out.mkdir(parents=True, exist_ok=True)
    walls = mesh.extract_surface(algorithm="dataset_surface").extract_cells(np.arange(4))
    entries = []
    for index, time in enumerate(times):
        stem = f"{case.name}_{index:08d}"
        (out / stem / "boundary").mkdir(parents=True, exist_ok=True)
        internal = mesh.copy()
        internal.cell_data[field] = alpha_field(internal.cell_centers().points, time)
        internal.cell_data["p"] = np.full(internal.n_cells, 1e5)
        internal.save(out / stem / "internal.vtu")
        walls.extract_surface(algorithm="dataset_surface").save(out / stem / "boundary" / "walls.vtp")
        (out / f"{stem}.vtm").write_text(_VTM_TEMPLATE.format(stem=stem, time=time))
        entries.append({"name": f"{stem}.vtm", "time": time})
    series = out / f"{case.name}.vtm.series"
    series.write_text(json.dumps({"file-series-version": "1.0", "files": entries}))
    return series


def write_frames_case(case: Path, frames, frequency: float | None = None, field: str = "alpha.particles") -> Path:
    """postProcessing/frames/<case>_<k>.vtm (+ .series) of ``frames`` on a mesh whose cell
    centres are the frames' pixel centres; constant/frameMotionProperties if ``frequency``."""
    import pyvista as pv

    out = case / "postProcessing" / "frames"
    out.mkdir(parents=True)
    entries, mesh = [], None
    for k, frame in enumerate(frames):
        if mesh is None:
            g = frame.grid
            mesh = pv.ImageData(dimensions=(g.nx + 1, g.ny + 1, 2), spacing=(g.pixel_size, g.pixel_size, 0.01),
                                origin=(g.x0, g.y0, 0.0)).cast_to_unstructured_grid()
        block = mesh.copy()
        block.cell_data[field] = frame.data.ravel()  # x runs fastest in both
        name = f"{case.name}_{k}.vtm"
        pv.MultiBlock({"internal": block}).save(out / name)
        entries.append({"name": name, "time": round(frame.time, 10)})
    (out / f"{case.name}.vtm.series").write_text(json.dumps({"file-series-version": "1.0", "files": entries}))
    if frequency:
        write_frame_motion(case, frequency)
    return case


def write_frame_motion(case: Path, frequency: float) -> None:
    (case / "constant").mkdir(parents=True, exist_ok=True)
    (case / "constant" / "frameMotionProperties").write_text(
        "/* vibroBed test */\nFoamFile { version 2.0; format ascii; class dictionary; object frameMotionProperties; }\n"
        "frameMotion     sinusoidal;   // comment\n"
        f"sinusoidalCoeffs\n{{\n    amplitude   4.5e-3;\n    frequency   {frequency};\n"
        "    direction   (0 1 0);\n}\n"
    )


def write_liggghts_dump(path: Path, positions: np.ndarray, radii: np.ndarray) -> Path:
    cloud = pv.PolyData(positions)
    cloud.point_data["radius"] = radii
    cloud.point_data["id"] = np.arange(len(radii))
    cloud.save(path, binary=False)
    return path
