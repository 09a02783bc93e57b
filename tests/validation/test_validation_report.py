# vibroBed: invariants of the generated validation report (docs/reports/validation.json,
# validation.md, error-vs-runtime.md). Run by bin/vibrobed-validate after it writes the report
# (pytest -m validation tests/validation); VIBROBED_VALIDATION_REPORT_DIR points elsewhere.
# License: GPL-3.0-or-later
import json
import math
import os
import re
from pathlib import Path

import pytest

from vibrobed.theory import PAPER_TABLE1
from vibrobed.validation import report as rep

REPORT_DIR = Path(os.environ.get("VIBROBED_VALIDATION_REPORT_DIR",
                                 Path(__file__).resolve().parents[2] / "docs" / "reports"))

pytestmark = pytest.mark.validation


@pytest.fixture(scope="module")
def data():
    path = REPORT_DIR / "validation.json"
    if not path.is_file():
        pytest.fail(f"no report at {path}: run bin/vibrobed-validate first")
    return json.loads(path.read_text())


def test_machine_and_commit_recorded(data):
    m = data["machine"]
    assert m["nproc"] >= 1
    assert re.fullmatch(r"[0-9a-f]{40}", m["commit"]), m["commit"]
    assert m["cpu_model"]


def test_every_finished_run_has_wall_time_and_full_length(data):
    done = [r for r in data["runs"] if r["done"]]
    assert done, "no finished run"
    for r in done:
        assert r["clock_s"] and r["clock_s"] > 0, r["name"]
        assert r["cpu_s"] and r["cpu_s"] > 0, r["name"]
        # the solver reached the requested end time (periods / f)
        if r["kind"] == "tfm":
            assert r["sim_time_s"] == pytest.approx(r["end_periods"] / r["frequency"], rel=0.01)


def test_ladder_has_three_resolutions_per_model(data):
    ladder = [r for r in data["runs"] if "ladder" in r["scenes"] and r["done"]]
    models = {r["model"] for r in ladder}
    assert models == {"SchaefferAlphaMax", "SrivastavaSundaresan", "GuoBoyce"}
    for model in models:
        cells = {r["cell_mm"] for r in ladder if r["model"] == model}
        # the profile's whole ladder (three rungs for quick and full, one mesh for slab)
        assert len(cells) >= len(data["profile_settings"]["cell_sizes"]), (model, cells)


def test_metrics_are_physical(data):
    for r in data["runs"]:
        if not r["done"]:
            continue
        m = r["m"]
        for k in ("r2T", "r1T"):
            if m[k] is not None:
                assert -1.0 <= m[k] <= 1.0, (r["name"], k, m[k])
        for k in ("D_b", "lambda_H", "lambda_V"):
            if m[k] is not None:
                assert 0.0 < m[k] < 0.35, (r["name"], k, m[k])   # inside the container
        if m["per_frame"] is not None:
            assert m["per_frame"] >= 0


def test_verdicts_follow_the_stated_criterion(data):
    c = data["criterion"]
    for r in data["runs"]:
        if not r["done"] or r["verdict"] == "n/a":
            continue
        m = r["m"]
        if r["verdict"] == "rows":
            assert m["r2T"] - m["r1T"] >= c["rows_dr"] - 1e-12
            assert m["per_row"] >= c["rows_per_row"] - 1e-12
        elif r["verdict"] == "no rows (sloshing)":
            assert m["sloshing"]
        elif r["verdict"] == "no rows":
            assert (m["r2T"] - (m["r1T"] or 0) < c["rows_dr"]
                    or (m["per_row"] or 0) < c["rows_per_row"])
        else:
            assert r["verdict"] == "no bubbles"
            assert m["per_frame"] < 0.5 or m["D_b"] is None


def test_errors_consistent(data):
    exp = data["experiment"]
    for r in data["runs"]:
        if not r["done"]:
            continue
        assert r["err_exp"] >= 0
        # recompute the mean relative error from the parts the report lists
        parts = [v for v in r["err_exp_parts"].values() if not (isinstance(v, float) and math.isnan(v))]
        assert r["err_exp"] == pytest.approx(sum(parts) / len(parts))
        if r["m"]["D_b"] is not None:
            assert r["err_exp_parts"]["D_b"] == pytest.approx(abs(r["m"]["D_b"] - exp["D_b"]) / exp["D_b"])
        if r.get("finest_cell_mm") is not None and r["cell_mm"] == r["finest_cell_mm"]:
            assert r["err_fine"] == pytest.approx(0.0)


def test_frequency_peak_is_the_maximum(data):
    fs = data["frequency_sweep"]
    if not fs:
        pytest.skip("no frequency sweep in this report")
    valid = [(f, r) for f, r in zip(fs["frequencies"], fs["r2T"]) if r is not None]
    assert fs["peak_r2T"] == max(r for _, r in valid)
    # a finished sweep brackets 5 Hz; an unfinished one says so in its runs table
    sweep = [r for r in data["runs"] if "frequency" in r["scenes"]]
    if all(r["done"] for r in sweep):
        assert min(fs["frequencies"]) < 5.0 < max(fs["frequencies"])
    else:
        md = (REPORT_DIR / "validation.md").read_text()
        assert all(r["name"] in md for r in sweep if not r["done"])


def test_theory_reproduces_table1(data):
    th = data["theory"]
    v = th["values"]
    assert v["C2"] == pytest.approx(2.023, abs=1e-3)
    assert v["C3"] == pytest.approx(0.3341, abs=1e-4)
    assert v["u_b_star"] == pytest.approx(0.71 * math.sqrt(9.81 * 0.02), rel=1e-3)
    # every printed model column of Table 1 appears in the table1 text
    for row in PAPER_TABLE1:
        assert f"{row['f_rc_star']:.2f}" in th["table1_text"]


def test_reports_and_figures_exist(data):
    md = (REPORT_DIR / "validation.md").read_text()
    # a one-mesh profile has no error-against-run-time report
    ladder = len(data["profile_settings"]["cell_sizes"]) >= 2
    ev = (REPORT_DIR / "error-vs-runtime.md").read_text() if ladder else md
    for r in data["runs"]:
        assert r["name"] in md
    assert data["machine"]["commit"] in md and data["machine"]["commit"] in ev
    for rel in data["figures"].values():
        p = REPORT_DIR / rel
        assert p.is_file() and p.stat().st_size > 1000, p
        assert rel in md or rel in ev
