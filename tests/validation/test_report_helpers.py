# vibroBed: the validation report's criterion and error helpers on synthetic summaries
# (fast; part of the default test run). License: GPL-3.0-or-later
import json
import math

import pytest

from vibrobed.validation import report as rep


def summary(r2, r1, db=0.02, per_row=3.0, per_frame=6.0):
    return {"correlation": {"r": {"2T": {"mean": r2, "sd": 0.01}, "1T": {"mean": r1, "sd": 0.01}}},
            "bubbles": {"D_b": {"mean": db, "sd": 0.002, "count": 50},
                        "u_b": {"mean": 0.3, "sd": 0.02, "count": 10},
                        "lambda_H": {"mean": 0.05, "sd": 0.005, "count": 20},
                        "lambda_V": {"mean": 0.06, "sd": 0.004, "count": 20},
                        "bubbles_per_row": {"mean": per_row, "sd": 0.5, "count": 10},
                        "bubbles_per_frame": {"mean": per_frame, "sd": 1.0, "count": 40},
                        "tracks": 12}}


def test_lattice_is_rows():
    assert rep.verdict(rep.metrics(summary(0.8, 0.3))) == "rows"


def test_high_r_at_both_lags_is_not_rows():
    # docs/physics.md §5: a pulsing bed repeats every period too: r(2T) alone is no proof
    assert rep.verdict(rep.metrics(summary(0.95, 0.93))) == "no rows"


def test_one_bubble_per_row_is_not_rows():
    assert rep.verdict(rep.metrics(summary(0.8, 0.3, per_row=1.0))) == "no rows"


def test_a_sloshing_surface_is_never_rows():
    # the f/2 contrast and enough bubbles, but the surface rocks side to side at f/2
    sloshing = {**summary(0.8, 0.3), "sloshing": {"detected": True}}
    assert rep.verdict(rep.metrics(sloshing)) == "no rows (sloshing)"
    assert rep.verdict(rep.metrics({**summary(0.8, 0.3), "sloshing": {"detected": False}})) == "rows"


def test_no_bubbles():
    assert rep.verdict(rep.metrics(summary(0.99, 0.99, db=None, per_frame=0.0))) == "no bubbles"


def test_error_against_experiment():
    m = rep.metrics(summary(0.7, 0.3, db=0.024))
    e, parts = rep.error_vs(m, rep.EXPERIMENT)
    assert parts["D_b"] == pytest.approx(0.2)
    assert parts["r2T"] == pytest.approx(0.0)
    assert e == pytest.approx((0.2 + abs(0.3 - 0.31) / 0.31 + abs(0.06 - 0.062) / 0.062) / 4)


def test_the_error_takes_the_rows_passage_spacing_where_there_is_one():
    # one frame's row step reads 25 mm (a row and the void trailing it); the passage 75 mm
    m = rep.metrics({**summary(0.8, 0.2), "row_passage": {"lambda_v": 0.075, "period_over_T": 1.0}})
    m["lambda_V"] = 0.025
    _, parts = rep.error_vs(rep.error_metrics(m), rep.EXPERIMENT)
    assert parts["lambda_V"] == pytest.approx(0.013 / 0.062)
    assert m["lambda_V"] == 0.025                          # the run's own metrics stay as read
    without = rep.metrics(summary(0.8, 0.2))               # no passage: the frame's step
    assert rep.error_metrics(without)["lambda_V"] == pytest.approx(0.06)


def test_missing_quantity_counts_full_error():
    m = rep.metrics(summary(0.5, 0.5, db=None))
    assert rep.rel_err(m["D_b"], 0.02) == 1.0
    assert math.isnan(rep.rel_err(0.1, None))


def _run(model, summ, U=1.37, A=4.5e-3):
    m = rep.metrics(summ)
    return {"model": model, "cell_mm": 2.0, "U_Umf": U, "amplitude": A, "kind": "tfm",
            "m": m, "verdict": rep.verdict(m)}


def test_statements_say_by_how_much_a_target_is_missed():
    # grey 8 mm voids, r(2T) ~ r(T), one per row: every miss is stated with its size
    vib = _run("GuoBoyce", summary(0.40, 0.38, db=0.0083, per_row=1.0, per_frame=1.0))
    free = _run("GuoBoyce", summary(None, None, db=None, per_frame=0.0), A=0.0)
    text = "\n".join(rep._statements([vib], free, vib, None, None, None, {}, 1.25))
    assert "does NOT match" in text
    assert "short by 0.28" in text                      # 0.3 - (0.40 - 0.38)
    assert "outside by 8.7 mm" in text                  # 17 mm - 8.3 mm
    assert "ratio cannot be formed" in text             # the uniform free bed has no r


def test_statements_accept_the_paper_lattice():
    vib = _run("GuoBoyce", summary(0.75, 0.25, db=0.021, per_row=3.0))
    free = _run("GuoBoyce", summary(0.07, 0.06), A=0.0)
    freq = {"peak_frequency": 5.0, "f_r_star_bed": 3.31, "f_rc_star": 5.2,
            "frequencies": [4.0, 5.0, 6.0], "r2T": [0.3, 0.75, 0.35]}
    text = "\n".join(rep._statements([vib], free, vib, freq, None, None, {}, 1.25))
    assert "→ matches." in text and "does NOT" not in text
    assert "vibrated/free r(2T) = 10.71" in text
    assert "outside" not in text and "short by" not in text


def test_highest_r_at_the_end_of_the_sweep_is_no_peak():
    # a flat r(2T) that happens to be highest at the lowest frequency is not a resonance at 4 Hz
    vib = _run("GuoBoyce", summary(0.43, 0.57, db=0.006, per_row=1.0, per_frame=0.03))
    freq = {"peak_frequency": 4.0, "f_r_star_bed": 3.31, "f_rc_star": 5.2,
            "frequencies": [4.0, 5.0, 6.0], "r2T": [0.455, 0.429, 0.431]}
    text = "\n".join(rep._statements([vib], None, None, freq, None, None, {}, 1.25))
    assert "end of the sweep" in text and "Fig. 3A" in text


def _record(name, model, summ, U=1.37, A=4.5e-3, scenes=("ladder",)):
    return {"name": name, "kind": "tfm", "model": model, "cell_mm": 2.0, "U_Umf": U,
            "frequency": 5.0, "amplitude": A, "end_periods": 20.0, "scenes": list(scenes),
            "overrides": {}, "done": True, "cpu_s": 100.0, "clock_s": 110.0, "sim_time_s": 4.0,
            "summary": summ, "analysis_dir": "/nonexistent", "commit": ""}


SLAB = {"cell_sizes": [2.0], "reference_cell": 2.0, "extra_cells": [], "end_periods": 20,
        "spin_up_periods": 7.5}
SLAB_POINT = {"U_Umf": 1.37, "U_Umf_ss": 1.25, "Umf": 0.05243, "paper_U_Umf": 1.37, "paper_U_Umf_ss": 1.25}


@pytest.fixture
def slab_report(tmp_path, monkeypatch):
    """Writes a slab-profile report of the given records into tmp_path; returns its text."""
    monkeypatch.setattr(rep, "theory", lambda: {"table1_text": "", "table1_wall_s": 0.0,
                                                "values": {}, "wall_s": 0.0})

    def write(runs: list[dict], ps: dict | None = None, op: dict | None = None) -> str:
        rep.write({"profile": "slab", "profile_settings": {**SLAB, **(ps or {})},
                   "operating_point": {**SLAB_POINT, **(op or {})}, "runs": runs}, tmp_path, tmp_path)
        return (tmp_path / "validation.md").read_text()
    return write


def test_a_one_mesh_profile_writes_its_bed_and_no_error_report(tmp_path, slab_report):
    # the slab profile: one mesh, its own bed text; no ladder, so no error-against-run-time file
    runs = [_record("GB", "GuoBoyce", summary(0.8, 0.2, per_row=2.2)),
            _record("SC", "SchaefferAlphaMax", summary(0.5, 0.6, per_row=1.0)),
            _record("SS", "SrivastavaSundaresan", summary(0.99, 0.99, db=None, per_frame=0.0)),
            _record("GBfree", "GuoBoyce", summary(None, None, db=None, per_frame=0.0), A=0.0,
                    scenes=("free",))]
    md = slab_report(runs, ps={"bed_text": "thin-3D slab 0.20 m wide",
                               "model_text": "Guo–Boyce with delta = 0.03"})
    header = md.split("## 1.")[0]
    assert "thin-3D slab 0.20 m wide" in header and "2D bed" not in header
    assert "Guo–Boyce with delta = 0.03" in md
    assert "bin/vibrobed-validate --profile slab" in md
    assert not (tmp_path / "error-vs-runtime.md").exists()
    assert "**rows**" in md                               # the Guo-Boyce record meets the criterion


def test_a_ladder_profile_writes_the_error_report_with_its_bed_and_sharing(tmp_path, slab_report):
    coarse = {**_record("GB4", "GuoBoyce", summary(0.9, 0.9, db=None, per_frame=0.0)),
              "cell_mm": 4.0, "cpu_s": 50.0, "clock_s": 100.0}
    fine = {**_record("GB2", "GuoBoyce", summary(0.8, 0.2, per_row=2.2)), "cpu_s": 400.0, "clock_s": 440.0}
    slab_report([coarse, fine], ps={"cell_sizes": [4.0, 2.0], "bed_text": "thin-3D slab 0.20 m wide"})
    ev = (tmp_path / "error-vs-runtime.md").read_text()
    assert "thin-3D slab 0.20 m wide" in ev
    assert "median clock/CPU ratio of these runs is 2.0 (1.1–2.0)" in ev
    row4 = next(line for line in ev.splitlines() if line.startswith("| GuoBoyce | 4 |"))
    assert "no bubbles" in row4 and "| ref |" not in row4
    assert "| GuoBoyce | 2 |" in ev and "| ref |" in ev


def test_bubble_count_at_the_other_thresholds_is_stated_but_the_verdict_keeps_its_own():
    # grey voids: 1.75 a row at gas fraction 0.8, 2.5 at 0.7; the contrast is a lattice's
    summ = summary(0.80, 0.14, db=0.011, per_row=1.75)
    summ["bubbles"]["gas_threshold"] = 0.8
    summ["sensitivity"] = [{"gas_threshold": t, "D_b": {"mean": d},
                            "bubbles_per_row": {"mean": n}}
                           for t, d, n in ((0.7, 0.012, 2.47), (0.8, 0.011, 1.75),
                                           (0.85, 0.008, 1.2))]
    vib = _run("GuoBoyce", summ)
    assert vib["verdict"] == "no rows"
    text = "\n".join(rep._statements([vib], None, vib, None, None, None, {}, 1.25))
    assert "1.8 bubbles per row (target ≥ 2) at gas fraction 0.8; 2.5 at 0.7, 1.2 at 0.85" in text
    assert "(rows by the criterion at that threshold)" in text
    # without the contrast the other count changes nothing
    flat = _run("GuoBoyce", {**summ, "correlation": summary(0.5, 0.45)["correlation"]})
    assert "rows by the criterion" not in "\n".join(
        rep._statements([flat], None, flat, None, None, None, {}, 1.25))


def test_a_free_bed_with_bands_and_no_bubbles_forms_no_ratio():
    # voidage bands that repeat at no lag: r(2T) < 0, no bubble; the ratio is not formed
    vib = _run("GuoBoyce", summary(0.80, 0.14, db=0.011, per_row=2.5))
    free = _run("GuoBoyce", summary(-0.51, -0.18, db=None, per_frame=0.0), A=0.0)
    text = "\n".join(rep._statements([vib], free, vib, None, None, None, {}, 1.25))
    assert "the free bed's r(2T) is -0.510" in text and "forms no bubbles" in text
    assert "ratio cannot be formed → does NOT match" in text
    assert "vibrated/free r(2T) =" not in text


def test_a_reused_record_keeps_its_metrics_and_is_marked_with_its_commit(tmp_path, monkeypatch, slab_report):
    # rewritten from an earlier report: no summary, no case; its own analysis and figure stay
    monkeypatch.setattr(rep, "code_changed_since", lambda commit, repo=None: [])   # code as it ran
    (tmp_path / "figures").mkdir()
    (tmp_path / "figures" / "snapshots-SC.png").write_bytes(b"png")
    earlier = _record("SC", "SchaefferAlphaMax", None)
    earlier.pop("analysis_dir")
    m = rep.metrics(summary(0.44, 0.59, per_row=2.2))
    m["per_row_by_threshold"] = {0.7: 3.0, 0.8: 2.2}
    earlier.update(m=m, commit="bdcb86f" + "0" * 33,
                   reused_from="docs/reports/slab/validation.json",
                   snapshot_figure="figures/snapshots-SC.png")
    md = slab_report([_record("GB", "GuoBoyce", summary(0.8, 0.2, per_row=2.2)), earlier])
    row = next(line for line in md.splitlines() if line.startswith("| SchaefferAlphaMax"))
    assert "†" in row and "0.440" in row and "**no rows**" in row
    assert "taken from docs/reports/slab/validation.json" in md and "commit bdcb86f" in md
    assert "![snap](figures/snapshots-SC.png)" in md
    gb = next(line for line in md.splitlines() if line.startswith("| GuoBoyce"))
    assert "†" not in gb
    assert "Out of date since" not in md            # nothing changed since it ran


def test_a_reused_record_older_than_the_code_puts_an_out_of_date_banner_on_top(monkeypatch, slab_report):
    from vibrobed import provenance
    monkeypatch.setattr(rep, "oldest_commit", lambda commits, repo=None: sorted(commits)[0])
    monkeypatch.setattr(rep, "code_changed_since", lambda commit, repo=None:
                        ["postprocess/vibrobed/bubbles.py", "postprocess/vibrobed/validation/report.py"])
    earlier = _record("SC", "SchaefferAlphaMax", None)
    earlier.pop("analysis_dir")
    earlier.update(m=rep.metrics(summary(0.44, 0.59)), commit="b" * 40, reused_from="old.json")
    new = dict(_record("GB", "GuoBoyce", summary(0.8, 0.2)), commit="c" * 40)
    head = slab_report([new, earlier]).splitlines()[:6]
    banner = next(line for line in head if line.startswith("> **Out of date since bbbbbbb**"))
    assert "SchaefferAlphaMax 2 mm U/Umf 1.37" in banner and "GuoBoyce" not in banner
    assert "1 files" in banner and "bubbles.py" in banner and "report.py" not in banner   # writer code is applied
    state = provenance._BANNER.search("\n".join(head))
    assert state.group(1) == "bbbbbbb" and "rows marked †" in state.group(2)


def test_lambda_v_of_the_map_stands_beside_that_of_the_rows():
    summ = summary(0.8, 0.2, per_row=3.0)
    summ["bubbles"]["lambda_V"] = {"mean": 0.036, "sd": 0.01, "count": 100}
    summ["pattern"] = {"lambda_v": 0.041, "row_shift": 0.5}
    vib = _run("GuoBoyce", summ)
    assert vib["m"]["lambda_V_map"] == 0.041
    text = "\n".join(rep._statements([vib], None, vib, None, None, None, {}, 1.25))
    assert "λ_V = 36.0 mm (-42 % of 62 mm" in text and "nearest row: 41 mm" in text
    assert rep.metrics(summary(0.8, 0.2))["lambda_V_map"] is None     # no map: no number


@pytest.mark.parametrize("spacing, verdict", [(0.075, "+21 %, outside the target"), (0.066, "+6 %, within the target")])
def test_lambda_v_of_the_rows_passage_is_scored_beside_that_of_one_frame(spacing, verdict):
    summ = summary(0.8, 0.2, per_row=3.0)
    summ["bubbles"]["lambda_V"] = {"mean": 0.025, "sd": 0.01, "count": 41}
    summ["row_passage"] = {"lambda_v": spacing, "period_over_T": 1.0}
    vib = _run("GuoBoyce", summ)
    text = "\n".join(rep._statements([vib], None, vib, None, None, None, {}, 1.25))
    assert "λ_V = 25.0 mm (-60 % of 62 mm" in text
    assert f"from the rows' passage (a row every 1.00 T): λ_V = {spacing * 1e3:.0f} mm ({verdict})" in text
    assert rep._lambda_v_cell(vib["m"]) == f"25.0 (- / {spacing * 1e3:.0f})"
    # no regular passage: no number, and no statement
    summ["row_passage"] = {"lambda_v": None, "period_over_T": None, "why": "the voids pass at no regular interval"}
    m = rep.metrics(summ)
    assert m["lambda_V_passage"] is None and "passage" not in "\n".join(
        rep._statements([_run("GuoBoyce", summ)], None, _run("GuoBoyce", summ), None, None, None, {}, 1.25))


def test_the_rows_passage_figure_of_a_run_is_copied_and_shown_beside_its_snapshots(tmp_path, slab_report):
    analysis = tmp_path / "GB-analysis"
    analysis.mkdir()
    for figure in ("snapshots.png", "row_passage.png"):
        (analysis / figure).write_bytes(b"png " + figure.encode())
    with_voids = summary(0.8, 0.2, per_row=2.2)
    with_voids["row_passage"] = {"band": [0.04, 0.09], "lambda_v": 0.075, "period_over_T": 1.0}
    gb = dict(_record("GB1.37", "GuoBoyce", with_voids), analysis_dir=str(analysis))
    packed = dict(_record("SS", "SrivastavaSundaresan", summary(0.99, 0.99, db=None, per_frame=0.0)),
                  analysis_dir=str(analysis))
    packed["summary"]["row_passage"] = {"band": None, "lambda_v": None, "why": "no void pixel in any frame"}
    md = slab_report([gb, _record("SC", "SchaefferAlphaMax", summary(0.5, 0.6)), packed])
    assert "figures/row_passage-SS" not in md          # no void anywhere: no picture
    assert "![passage](figures/row_passage-GB1p37.png)" in md and "![snap](figures/snapshots-GB1p37.png)" in md
    assert (tmp_path / "figures" / "row_passage-GB1p37.png").read_bytes() == b"png row_passage.png"
    assert "figures/row_passage-SC" not in md          # its analysis folder holds no figure
    record = next(r for r in json.loads((tmp_path / "validation.json").read_text())["runs"] if r["name"] == "GB1.37")
    assert record["passage_figure"] == "figures/row_passage-GB1p37.png"   # a later --reuse finds it


def test_srivastava_sundaresan_over_its_own_u_mf_has_its_own_row_and_label(slab_report):
    shared = _record("SS", "SrivastavaSundaresan", summary(0.99, 0.99, db=None, per_frame=0.0), U=1.25,
                     scenes=("ss125",))
    own = _record("SSown", "SrivastavaSundaresan", summary(0.8, 0.3, per_row=2.5), U=1.25, scenes=("ss_own",))
    own["overrides"] = {"flow.Umf": 0.0712}
    gb = _record("GB", "GuoBoyce", summary(0.8, 0.2, per_row=2.2))
    sel = rep.select([gb, own, shared], SLAB, SLAB_POINT)
    assert sel.find("SrivastavaSundaresan", 2.0, U=1.25) is shared
    assert sel.find("SrivastavaSundaresan", 2.0, U=1.25, own_umf=True) is own
    assert [r["name"] for r in sel.model_rows] == ["SS", "SSown", "GB"]
    assert rep.run_label(own) == "SrivastavaSundaresan 2 mm U/Umf 1.25 of its own U_mf (0.0712 m/s)"
    md = slab_report([gb, own, shared])
    row = next(line for line in md.splitlines() if line.startswith("| SrivastavaSundaresan 2 mm U/Umf 1.25 of its own"))
    assert "**rows**" in row
    text = "\n".join(rep._statements(sel.model_rows, None, gb, None, None, None, {}, 1.25))
    assert "of its own U_mf (0.0712 m/s): verdict **rows**, paper expects **rows** → matches" in text


def test_the_flow_window_lists_its_points_the_main_run_and_what_did_not_finish(slab_report, tmp_path):
    high = _record("GB16", "GuoBoyce", summary(0.7, 0.3, db=0.016, per_row=2.5), U=1.6,
                   scenes=("flow",))
    low = dict(_record("GB12", "GuoBoyce", None, U=1.2, scenes=("flow",)), done=False)
    runs = [_record("GB", "GuoBoyce", summary(0.8, 0.2, per_row=2.2)), high, low]
    md = slab_report(runs, ps={"frequency_cell": 2.0})
    section = md.split("## 3a. Gas-flow window")[1].split("\n## ")[0]
    rows = [line for line in section.splitlines() if line.startswith("| 1.")]
    assert [row.split("|")[1].strip() for row in rows] == ["1.37", "1.6"]
    assert "16.0" in rows[1] and "**rows**" in rows[1]
    assert "Not finished for this report: U/Umf 1.2 (`GB12`)" in section
    # two finished points: the window is drawn and linked under its table
    assert "![gas-flow window](figures/validation-flow.png)" in section
    assert (tmp_path / "figures" / "validation-flow.png").stat().st_size > 0
    assert rep.section_flow(rep.select(runs[:1], SLAB, SLAB_POINT)) == []


def test_the_gas_budget_table_shows_the_runs_that_have_one(slab_report):
    gb = _record("GB", "GuoBoyce", summary(0.8, 0.2, per_row=2.2))
    gb.update(resolved={"Umf": 0.05}, gas_budget={"emulsion_alpha": 0.5912, "emulsion_flow": 0.06,
                                                  "bubble_share": 0.45, "bubble_fraction": 0.021,
                                                  "grey_fraction": 0.15, "visible_share": 0.3})
    md = slab_report([gb, _record("SC", "SchaefferAlphaMax", summary(0.5, 0.6))],
                     op={"Umf": 0.05, "alpha_mf": 0.606})
    section = md.split("### Where the gas goes")[1].split("\n## ")[0]
    assert "packing at U_mf 0.606" in section
    rows = [line for line in section.splitlines() if line.startswith("| ") and "---" not in line][1:]
    assert len(rows) == 1 and rows[0].startswith("| GuoBoyce")
    assert "| 0.5912 | 1.20 | 0.45 | 0.021 / 0.150 | 0.30 |" in rows[0]
