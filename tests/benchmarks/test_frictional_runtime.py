"""Benchmark: 0.2 s of the stock RAS/fluidisedBed tutorial with the packaged
twoPhaseEulerFoam, stock JohnsonJackson against the three vibroBed frictional
models (serial, nice). Prints wall times; fails only if a run breaks."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "frictionalStressModels"))
import fluidised_bed as bed  # noqa: E402

pytestmark = [pytest.mark.benchmark, pytest.mark.foam, pytest.mark.slow]

END_TIME = 0.2
MODELS = ["JohnsonJackson", "GuoBoyce", "SrivastavaSundaresan", "SchaefferAlphaMax"]


def test_frictional_model_runtime(foam_env, tmp_path):
    figures = {}
    for model in MODELS:
        case = bed.prepare(tmp_path, model, END_TIME, foam_env)
        result = bed.run(case, foam_env, timeout=3600)
        figures[model] = {
            "wall_time_s": round(result.wall_time, 2), "cpu_time_s": result.cpu_time,
            "steps": result.steps,
            "completed": result.returncode == 0 and "\nEnd" in result.log,
            "nan": result.has_nan, "alpha_min": result.alpha_min, "alpha_max": result.alpha_max,
        }
        print(f"{model:22s} wall {result.wall_time:8.1f} s  cpu {result.cpu_time:8.1f} s  {result.steps} steps  "
              f"alpha [{result.alpha_min:.4f}, {result.alpha_max:.4f}]  nan={result.has_nan}")
    reference = figures["JohnsonJackson"]
    for model, fig in figures.items():
        fig["wall_relative_to_JohnsonJackson"] = round(fig["wall_time_s"] / reference["wall_time_s"], 3)
        fig["cpu_relative_to_JohnsonJackson"] = round(fig["cpu_time_s"] / reference["cpu_time_s"], 3)
    print(json.dumps(figures, indent=1))
    for model, fig in figures.items():
        assert fig["completed"] and not fig["nan"], (model, fig)
