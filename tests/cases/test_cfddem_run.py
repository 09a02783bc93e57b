"""vibroBed: a generated CFD-DEM case (shaker-table vibration) runs on 2 ranks.

A very short run (0.05 s = 100 CFD steps of 50 DEM steps) of the example DEM
bed driven by a sampled sine: the solver completes, writes voidfraction frames
at k T/N holding all the parcels' volume, and both sides follow the table.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from vibrobed.readers import read_frame_motion
from vibrobed_cases import load
from vibrobed_cases.generator import write_case

REPO = Path(__file__).resolve().parents[2]
DEM_EXAMPLE = REPO / "cases" / "examples" / "vibratedBedCfdDem.toml"
A, F = 8e-3, 5.0
END = 0.05


@pytest.mark.foam
@pytest.mark.mpi
def test_generated_dem_case_runs_on_two_ranks(tmp_path, run_foam):
    w = 2 * np.pi * F
    t = np.arange(0, 401) / 1000.0                      # 0 .. 0.4 s, 200 samples per period
    np.savetxt(tmp_path / "shaker.dat", np.column_stack([t, A * np.sin(w * t)]),
               header="t [s]  displacement [m]")
    pfile = tmp_path / "bed.toml"
    pfile.write_text(DEM_EXAMPLE.read_text().replace(
        "[vibration]\n", '[vibration]\ntable = "shaker.dat"\n', 1))
    params = load(pfile, [f"time.end_periods={END * F}", "run.analyse=false"])
    case = tmp_path / "case"
    write_case(params, case)
    run_foam("nice -n 10 ./Allrun", cwd=case, log="log.Allrun", timeout=1200)

    log = (case / "log.vibratedCfdDemFoam").read_text()
    assert "FOAM FATAL" not in log and not re.search(r"\bnan\b", log, re.I)
    assert re.search(r"^End\s*$", log, re.M), "the solver did not finish"
    times = [float(x) for x in re.findall(r"^Time = (\S+)", log, re.M)]
    assert times[-1] == pytest.approx(END, rel=1e-9)
    n = params.resolved["dem"]["n_parcels"]
    assert f"CFD-DEM: {n} particles" in log
    assert "table" in log and "401 samples" in log

    # voidfraction frames every T/8 (0.025 s), nothing but voidfraction in them
    series = list((case / "postProcessing" / "vtkWrite").glob("*.series"))
    assert len(series) == 1
    frames = json.loads(series[0].read_text())["files"]
    got = np.array([f["time"] for f in frames])
    assert np.allclose(got, [0.025, 0.05], atol=1e-9)
    pv = pytest.importorskip("pyvista")
    block = pv.read(case / "postProcessing" / "vtkWrite" / frames[-1]["name"])
    mesh = block.combine() if hasattr(block, "combine") else block
    eps = np.asarray(mesh.cell_data["voidfraction"])
    assert set(mesh.cell_data.keys()) <= {"voidfraction", "vtkOriginalCellIds"}
    assert eps.size == params.resolved["n_cells"]
    assert eps.min() > 0 and eps.max() <= 1 + 1e-12
    # the divided model puts every parcel's volume into the cells: sum (1 - eps) V = N V_p
    cell_volume = (params.values["bed"]["width"] / params.resolved["cells"][0]) * (
        params.values["bed"]["height"] / params.resolved["cells"][1]) * params.resolved["thickness"]
    d = params.resolved["dem"]["d_parcel"]
    solids = np.sum(1 - eps) * cell_volume
    assert solids == pytest.approx(n * math.pi / 6 * d**3, rel=1e-6)
    assert eps.min() < 0.6                              # the bed is there, packed at the bottom

    # the frame followed the table: displacement along y = A sin(w t) (linear in between)
    motion = read_frame_motion(case)
    assert motion["t"][-1] == pytest.approx(END, abs=1e-3)
    assert np.max(np.abs(motion["x_y"] - A * np.sin(w * motion["t"]))) < 2e-6
    assert np.max(np.abs(np.r_[motion["x_x"], motion["x_z"]])) == 0
    # particle dumps every T/8
    assert len(list((case / "post").glob("particles_[0-9]*.vtk"))) >= 2
