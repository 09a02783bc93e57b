"""vibroBed tests: writers of small VTK data sets shaped like OpenFOAM's and LIGGGHTS' output.

- ``write_vtkwrite_series``: postProcessing/<name>/<case>_<index>.vtm with an
  'internal' unstructured grid (one cell thick, cell data) and a 'boundary'
  block, plus <case>.vtm.series, as the vtkWrite function object writes them.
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


def write_vtkwrite_series(case: Path, times, field: str = "alpha.particles", name: str = "vtkWrite",
                          mesh: pv.UnstructuredGrid | None = None) -> Path:
    mesh = slab_mesh() if mesh is None else mesh
    out = case / "postProcessing" / name
    out.mkdir(parents=True, exist_ok=True)
    entries = []
    for index, time in enumerate(times):
        internal = mesh.copy()
        internal.cell_data[field] = alpha_field(internal.cell_centers().points, time)
        internal.cell_data["p"] = np.full(internal.n_cells, 1e5)
        internal.field_data["TimeValue"] = np.array([time])
        walls = mesh.extract_surface(algorithm="dataset_surface").extract_cells(np.arange(4))
        boundary = pv.MultiBlock({"walls": walls.extract_surface(algorithm="dataset_surface")})
        block = pv.MultiBlock({"internal": internal, "boundary": boundary})
        file_name = f"{case.name}_{index * 10}.vtm"
        block.save(out / file_name)
        entries.append({"name": file_name, "time": time})
    series = out / f"{case.name}.vtm.series"
    series.write_text(json.dumps({"file-series-version": "1.0", "files": entries}))
    return series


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
