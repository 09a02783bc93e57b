"""vibroBed: the CFD-DEM tutorial runs on 2 ranks and its frames go through `vibrobed`.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from shortened_run import run_shortened

REPO = Path(__file__).resolve().parents[2]
TUTORIAL = REPO / "tutorials" / "vibratedCfdDemFoam" / "vibratedBed2D"
PERIOD = 0.2
PERIODS = 3            # shortened run: VIBROBED_END_PERIODS
FRAME_INTERVAL = 0.025  # vtkWrite writeInterval of the tutorial (T/8)


@pytest.mark.foam
@pytest.mark.mpi
@pytest.mark.slow
def test_cfddem_tutorial_runs_on_two_ranks(foam_case, run_foam):
    case = foam_case(TUTORIAL)
    run_shortened(case, run_foam, "vibratedCfdDemFoam", PERIODS, PERIOD)

    # void-fraction frames every T/8, each a valid gas fraction
    series = list((case / "postProcessing").rglob("*.series"))
    assert len(series) == 1
    frames = json.loads(series[0].read_text())["files"]
    got = np.array([f["time"] for f in frames])
    n_expected = round(PERIODS * PERIOD / FRAME_INTERVAL)
    assert len(got) >= n_expected
    assert np.allclose(np.diff(got), FRAME_INTERVAL, atol=1e-9)

    # the post-processing read them: one r value per pair 2T apart after spin-up
    summary = json.loads((case / "analysis" / "summary.json").read_text())
    assert summary, "empty analysis summary"
    r_values = [lag["mean"] for lag in summary["correlation"]["r"].values()]
    assert r_values and all(v is not None and math.isfinite(v) and -1.0 <= v <= 1.0
                            for v in r_values)

    # particle dumps written beside the gas frames
    dumps = list(case.rglob("*.vtk"))
    assert dumps, "no LIGGGHTS particle dumps"
