# vibroBed: the validation driver's scene expansion and resume logic (fast, no solver runs).
# License: GPL-3.0-or-later
import json
from pathlib import Path

from vibrobed.validation import driver as drv

OP = drv.operating_point(drv.tomllib.loads(drv.SCENES.read_text()))


def test_quick_ladder_has_three_cells_per_model():
    runs = drv.expand(drv.SCENES, "quick", ["ladder"])
    by_model = {}
    for r in runs:
        by_model.setdefault(r.model, set()).add(r.cell_mm)
    assert set(by_model) == {"SchaefferAlphaMax", "SrivastavaSundaresan", "GuoBoyce"}
    assert all(len(c) >= 3 for c in by_model.values())
    assert all(r.U_Umf == OP["U_Umf"] and r.overrides["run.ranks"] == 1 for r in runs)


def test_operating_point_maps_both_paper_conditions():
    # the SS condition keeps the paper's ratio 1.25/1.37 to the main one
    assert OP["paper_U_Umf"] == 1.37 and OP["paper_U_Umf_ss"] == 1.25
    assert OP["U_Umf_ss"] / OP["U_Umf"] == __import__("pytest").approx(1.25 / 1.37, rel=0.01)


def test_runs_at_the_papers_own_gas_flow():
    # no remapped velocity: U/Umf is the paper's over the Umf measured in the solver
    runs = drv.expand(drv.SCENES, "quick", ["ladder", "ss125", "free"])
    assert OP["U_Umf"] == 1.37 and isinstance(OP["Umf"], float)
    assert {r.U_Umf for r in runs} == {1.37, 1.25}
    assert all(r.overrides["numerics.face_momentum"] is True for r in runs)


def test_shared_runs_appear_once():
    runs = drv.expand(drv.SCENES, "quick", ["ladder", "frequency", "free", "ss125", "fine", "dem"])
    names = [r.name for r in runs]
    assert len(names) == len(set(names))
    # the sweep brackets 5 Hz; its 5 Hz point is the ladder's run at the same cell (the report
    # joins them), so no second 5 Hz run exists at that cell
    sweep = [r for r in runs if "frequency" in r.scenes]
    fs = sorted(r.frequency for r in sweep)
    assert fs[0] < 5.0 < fs[-1]
    cell = sweep[0].cell_mm
    five = [r for r in runs if r.model == "GuoBoyce" and r.frequency == 5.0 and r.amplitude > 0
            and r.cell_mm == cell and r.U_Umf == OP["U_Umf"]
            and "explicit" not in r.scenes]
    assert len(five) == 1 and "ladder" in five[0].scenes
    free = [r for r in runs if r.amplitude == 0.0]
    assert free and all("free" in r.scenes for r in free)
    assert runs[-1].kind == "dem"            # the two-rank run goes last
    ss = [r for r in runs if "ss125" in r.scenes]
    assert ss and all(r.U_Umf == OP["U_Umf_ss"] and r.model == "SrivastavaSundaresan" for r in ss)


def test_full_profile_is_finer_and_longer():
    q = drv.expand(drv.SCENES, "quick", ["ladder"])
    f = drv.expand(drv.SCENES, "full", ["ladder", "fine"])
    assert min(r.cell_mm for r in f) < min(r.cell_mm for r in q)
    assert f[0].end_periods > q[0].end_periods


def test_done_marker_needs_matching_key(tmp_path):
    run = drv.expand(drv.SCENES, "quick", ["ladder"])[0]
    case = tmp_path / run.name
    case.mkdir()
    assert not drv.is_done(case, run)
    (case / drv.DONE).write_text(json.dumps({"key": run.key()}))
    assert drv.is_done(case, run)
    (case / drv.DONE).write_text(json.dumps({"key": "0" * 16}))   # overrides changed
    assert not drv.is_done(case, run)


def test_solver_times_reads_last_clock(tmp_path):
    log = tmp_path / "log.vibratedTwoPhaseEulerFoam"
    log.write_text("Time = 0.001\n\nExecutionTime = 0.5 s  ClockTime = 1 s\n\n"
                   "Time = 0.4\n\nExecutionTime = 12.25 s  ClockTime = 30 s\n\nEnd\n")
    t = drv.solver_times(log)
    assert t == {"cpu_s": 12.25, "clock_s": 30.0, "sim_time_s": 0.4, "time_steps": 2}


def test_set_by_applies_only_to_the_matching_point():
    scene = {"set_by": {"vibration.frequency": {"6.0": {"time.max_co": 0.3}}}}
    assert drv.point_overrides(scene, {"vibration.frequency": 6}) == {"time.max_co": 0.3}
    assert drv.point_overrides(scene, {"vibration.frequency": 4.0}) == {}
    runs = drv.expand(drv.SCENES, "quick", ["frequency"])
    by_f = {r.frequency: r.overrides for r in runs}
    assert by_f[6.0]["time.max_co"] == 0.3 and "time.max_co" not in by_f[4.0]


def test_slab_profile_changes_the_bed_and_only_guo_boyces_delta():
    # the profile's set table reaches every run; its per-model table only the named model
    runs = drv.expand(drv.SCENES, "slab", ["ladder", "free", "ss125"])
    assert {r.model for r in runs} == {"SchaefferAlphaMax", "SrivastavaSundaresan", "GuoBoyce"}
    assert all(r.overrides["bed.geometry"] == "3D" for r in runs)
    # the ladder's 4 and 3 mm rungs feed only the error report; every other scene runs at 2 mm
    assert {r.cell_mm for r in runs if "ladder" in r.scenes} == {4.0, 3.0, 2.0}
    assert all(r.cell_mm == 2.0 for r in runs if "ladder" not in r.scenes)
    for r in runs:
        has_delta = "friction.coefficients.delta" in r.overrides
        assert has_delta == (r.model == "GuoBoyce")
    # every model runs at the same gas velocity (one Umf for the slab)
    assert len({r.overrides["flow.Umf"] for r in runs}) == 1
    op = drv.operating_point(drv.tomllib.loads(drv.SCENES.read_text()), "slab")
    assert op["Umf"] == runs[0].overrides["flow.Umf"] != OP["Umf"]
    # the quick profile is untouched by the slab's tables
    assert all("bed.geometry" not in r.overrides
               for r in drv.expand(drv.SCENES, "quick", ["ladder", "free"]))


def test_srivastava_sundaresan_over_its_own_u_mf_runs_where_a_profile_gives_it():
    spec = drv.tomllib.loads(drv.SCENES.read_text())
    own = spec["profile"]["slab"]["Umf_ss"]
    shared = drv.operating_point(spec, "slab")["Umf"]
    runs = drv.expand(drv.SCENES, "slab", ["ss125", "ss_own"])
    by_scene = {tuple(r.scenes): r for r in runs}
    assert set(by_scene) == {("ss125",), ("ss_own",)}
    mine, theirs = by_scene[("ss_own",)], by_scene[("ss125",)]
    assert mine.model == theirs.model == "SrivastavaSundaresan" and mine.U_Umf == theirs.U_Umf == 1.25
    assert mine.overrides["flow.Umf"] == own != shared == theirs.overrides["flow.Umf"]
    assert mine.name == theirs.name + f"_Umf{own:g}" and mine.key != theirs.key   # its own case folder
    assert drv.expand(drv.SCENES, "quick", ["ss_own"]) == []                     # no Umf_ss: no run


def test_unknown_profile_stops_with_the_profiles_it_has(capsys, tmp_path):
    rc = drv.main(["--profile", "nosuch", "--runs-dir", str(tmp_path), "--list"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "nosuch" in err and "quick" in err and "slab" in err


def test_reuse_takes_only_the_same_cases_unfinished_here(tmp_path):
    runs = drv.expand(drv.SCENES, "slab", ["ladder", "free"])
    records = [drv.collect(r, tmp_path) for r in runs]          # no case here: none finished
    gb, free = records[0], next(r for r in records if r["name"].endswith("A0_T20"))
    earlier = {"runs": [dict(gb, done=True, m={"r2T": 0.8, "per_row_by_threshold": {"0.7": 3.0}},
                             commit="ab" * 20, analysis_dir="/x"),
                        dict(free, key="0" * 16, done=True, m={"r2T": -0.5})]}   # other settings
    path = tmp_path / "validation.json"
    path.write_text(json.dumps(earlier))
    out = drv.reuse_records(records, path)
    assert out[0]["reused_from"].endswith("validation.json")
    assert out[0]["m"] == {"r2T": 0.8, "per_row_by_threshold": {0.7: 3.0}}   # threshold keys numbers again
    assert out[0]["summary"] is None and "analysis_dir" not in out[0]
    assert [r["name"] for r in out] == [r["name"] for r in records]
    assert not any("reused_from" in r for r in out[1:])        # the free run's key differs
    finished = dict(gb, done=True)                              # a run finished here wins
    assert "reused_from" not in drv.reuse_records([finished], path)[0]


def test_reuse_of_a_file_that_is_no_report_stops_with_its_name(tmp_path):
    bad = tmp_path / "runs.txt"
    bad.write_text("not json")
    try:
        drv.reuse_records([], bad)
    except SystemExit as stop:
        assert "runs.txt" in str(stop) and "validation.json" in str(stop)
    else:
        raise AssertionError("no stop")


def test_gas_budget_of_a_run_needs_the_packing_at_u_mf_and_the_phases(tmp_path):
    case = tmp_path / "case"
    case.mkdir()
    (case / "params.toml").write_text(
        "[particles]\nd_p = 0.000238\nrho_p = 2500.0\n[gas]\nrho_g = 1.2\nmu_g = 1.8e-05\n")
    (case / "vibrobed-case.json").write_text(json.dumps({"resolved": {"U": 0.0718, "Umf": 0.05243}}))
    summary = {"phases": {"emulsion_alpha": {"mean": 0.606}, "bubble_fraction": {"mean": 0.03}},
               "bubbles": {"u_b": {"mean": 0.3}}}
    budget = drv.run_gas_budget(case, summary, 0.606)
    assert abs(budget["bubble_share"] - 1.0) < 1e-9 and abs(budget["visible_bubble_flow"] - 0.009) < 1e-12
    assert drv.run_gas_budget(case, summary, None) is None              # no packing at U_mf given
    assert drv.run_gas_budget(case, {"bubbles": {}}, 0.606) is None     # an analysis without phases
    (case / "vibrobed-case.json").write_text(json.dumps({"resolved": {"U": 0.05, "Umf": 0.05243}}))
    assert "not above U_mf" in drv.run_gas_budget(case, summary, 0.606)["error"]


def test_the_slab_profile_gives_the_packing_at_its_u_mf():
    spec = drv.tomllib.loads(drv.SCENES.read_text())
    assert drv.operating_point(spec, "slab")["alpha_mf"] == 0.606
    assert "alpha_mf" not in drv.operating_point(spec, "quick")


def test_a_run_whose_case_the_generator_writes_again_unchanged_regenerates_at_head(tmp_path,
                                                                                monkeypatch):
    monkeypatch.setattr(drv, "uncommitted_code", lambda repo=None: [])
    monkeypatch.setattr(drv, "head_commit", lambda repo=None: "c0ffee")
    run = next(r for r in drv.expand(drv.SCENES, "quick", ["ladder"]) if r.cell_mm == 4.0)
    case = drv.prepare(run, tmp_path, drv.SCENES)
    assert drv.regenerated_at(run, case, drv.SCENES) is None           # not finished: no claim
    (case / drv.DONE).write_text(json.dumps({"key": run.key()}))
    assert drv.regenerated_at(run, case, drv.SCENES) == "c0ffee"
    # a dictionary the generator would now write differently: the run is of the older generator
    fv = case / "system" / "fvSolution"
    original = fv.read_text()
    fv.write_text(original.replace("faceMomentum        yes;", "faceMomentum        no;"))
    assert original != fv.read_text()
    assert drv.regenerated_at(run, case, drv.SCENES) is None
    fv.write_text(original)
    # a parameter the run recorded with another value
    meta = case / "vibrobed-case.json"
    record = json.loads(meta.read_text())
    record["parameters"]["flow"]["U_Umf"] = 1.5
    meta.write_text(json.dumps(record))
    assert drv.regenerated_at(run, case, drv.SCENES) is None
    # a key the generator added since (absent from the run's record) is no difference
    del record["parameters"]["bed"]["specularity"]
    record["parameters"]["flow"]["U_Umf"] = run.U_Umf
    meta.write_text(json.dumps(record))
    assert drv.regenerated_at(run, case, drv.SCENES) == "c0ffee"
    # an uncommitted tree stands for no commit
    monkeypatch.setattr(drv, "uncommitted_code", lambda repo=None: ["src/x.C"])
    assert drv.regenerated_at(run, case, drv.SCENES) is None
