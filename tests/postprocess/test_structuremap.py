"""vibroBed tests: structure map of a synthetic sweep with a known peak; r in horizontal bands.

License: GPL-3.0-or-later
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

from synthetic import Lattice, bed_frame
from vtk_cases import slab_mesh
from vibrobed import theory
from vibrobed.cli import main
from vibrobed.frames import PixelGrid
from vibrobed.sources import SourceOptions, open_source
from vibrobed.structuremap import band_edges, banded_correlation, build_map, has_rows

#: (f, A, r(2T), r(T), bubbles per row): the peak with rows at 5 Hz, 4.5 mm.
SWEEP = (
    (3.0, 4.5e-3, 0.50, 0.45, 3.0),
    (4.0, 4.5e-3, 0.70, 0.50, 3.0),
    (5.0, 4.5e-3, 0.85, 0.20, 3.0),
    (6.0, 4.5e-3, 0.75, 0.40, 1.0),  # contrast enough, but one bubble per row: no rows
    (5.0, 8.0e-3, 0.60, 0.25, 2.5),  # rows, lower r(2T)
)


def _summary(f, r2, r1, per_row, parameters=None):
    return {"name": "x", "parameters": {"frequency": f, "spin_up": 1.0, **(parameters or {})},
            "correlation": {"r": {"2T": {"mean": r2, "sd": 0.05, "count": 10},
                                  "1T": {"mean": r1, "sd": 0.05, "count": 10}}},
            "bubbles": {"bubbles_per_row": {"mean": per_row, "sd": 0.5, "count": 10},
                        "lambda_H": {"mean": 0.066, "sd": 0.01, "count": 10},
                        "D_b": {"mean": 0.02, "sd": 0.003, "count": 10}}}


def _write_sweep(root: Path) -> Path:
    for k, (f, a, r2, r1, n) in enumerate(SWEEP):
        case = root / f"case{k}"
        (case / "analysis").mkdir(parents=True)
        (case / "analysis" / "summary.json").write_text(json.dumps(_summary(f, r2, r1, n)))
        (case / "vibrobed-case.json").write_text(json.dumps({"parameters": {
            "vibration": {"frequency": f, "amplitude": a}, "bed": {"h0": 0.1, "width": 0.2},
            "particles": {"d_p": 238e-6, "rho_p": 2500.0, "epsilon_s": 0.63}, "case": {"solver": "tfm"}}}))
    # a folder that is no case, and one analysed without the generator (parameters recorded with --param)
    (root / "notes").mkdir()
    other = root / "handmade" / "analysis"
    other.mkdir(parents=True)
    other.joinpath("summary.json").write_text(json.dumps(_summary(7.0, 0.3, 0.28, 2.0, {"amplitude": 4.5e-3})))
    return root


def test_rows_criterion():
    assert has_rows(0.8, 0.5, 2.0)
    assert not has_rows(0.8, 0.51, 3.0)
    assert not has_rows(0.8, 0.2, 1.9)
    assert not has_rows(None, 0.2, 3.0)


def test_map_of_a_synthetic_sweep(tmp_path):
    content, points = build_map([_write_sweep(tmp_path / "sweep")])
    assert len(points) == 6
    by_case = {p["case"]: p for p in content["points"]}
    assert [by_case[f"case{k}"]["rows"] for k in range(5)] == [False, False, True, False, True]
    assert by_case["handmade"]["frequency"] == 7.0 and by_case["handmade"]["amplitude"] == 4.5e-3
    assert by_case["handmade"]["h0"] is None
    assert content["best"]["case"] == "case2" and content["best"]["frequency"] == 5.0
    (line,) = content["model_lines"]  # one bed: one pair of lines
    assert line["f_r_star"] == pytest.approx(0.3341 * math.sqrt(9.81 / 0.1), rel=2e-4)
    assert line["D_b"] == pytest.approx(0.02004)  # Table 1 row of 212-300 um glass
    assert line["h_1c_star"] == pytest.approx(2.023 * 0.02004, rel=3e-4)
    assert line["f_rc_star"] == pytest.approx(float(theory.resonant_frequency(line["h_1c_star"])))


def test_map_command_and_design_comparison(tmp_path, capsys):
    sweep = _write_sweep(tmp_path / "sweep")
    out = tmp_path / "map"
    assert main(["map", str(sweep), "-o", str(out), "--db", "0.018"]) == 0
    content = json.loads((out / "map.json").read_text())
    assert content["model_lines"][0]["D_b"] == 0.018
    assert (out / "map.png").stat().st_size > 0 and (out / "map.csv").exists()
    assert "highest r(2T) = 0.850 at f = 5 Hz" in capsys.readouterr().out
    assert main(["design", "--dp", "238e-6", "--rhop", "2500", "--h0", "0.1", "--width", "0.2",
                 "--map", str(out / "map.json"), "--json", "-"]) == 0
    design = json.loads(capsys.readouterr().out)["quantities"]
    assert design["frequency_map"]["value"] == 5.0 and design["frequency_map"]["basis"] == "map"
    assert design["lambda_H"]["basis"] == "map"
    # no cases: bad data; missing output: usage
    (tmp_path / "empty").mkdir()
    assert main(["map", str(tmp_path / "empty"), "-o", str(tmp_path / "m2")]) == 1
    with pytest.raises(SystemExit) as stop:
        main(["map", str(sweep)])
    assert stop.value.code == 2


def test_map_from_the_sweep_table(tmp_path):
    """The CSV of 'vibrobed-case sweep' (columns as it writes them): A from Gamma, f_r* from the table,
    D_b the mean measured one; a row whose case folder sits beside the table is read from the folder."""
    import csv

    columns = ["case", "status", "vibration.frequency", "U", "Umf", "Umf_source", "Gamma", "f_r_star", "period",
               "n_cells", "variant", "parameters.frequency", "correlation.r.2T.mean", "correlation.r.1T.mean",
               "bubbles.bubbles_per_row.mean", "bubbles.lambda_H.mean", "bubbles.D_b.mean"]
    f_r_star = float(theory.resonant_frequency(0.1))
    rows = []
    for f, r2, r1, n, d in ((4.0, 0.6, 0.5, 3.0, 0.018), (5.0, 0.9, 0.3, 3.0, 0.022), (6.0, 0.5, 0.4, 2.0, 0.020)):
        gamma = 4.5e-3 * (2 * math.pi * f) ** 2 / 9.81
        rows.append([f"frequency-{f:g}", "done", f, 0.06, 0.046, "wen-yu", gamma, f_r_star, 1 / f, 4350, "vibration",
                     f, r2, r1, n, 0.06, d])
    rows.append(["frequency-7", "failed (exit 1)", 7.0, 0.06, 0.046, "wen-yu", 1.0, f_r_star, 1 / 7, 4350,
                 "vibration", "", "", "", "", "", ""])
    rows.append(["frequency-8", "done", 8.0] + [""] * 14)  # its folder beside the table has the analysis
    table = tmp_path / "sweep-frequency.csv"
    with open(table, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(columns)
        writer.writerows(rows)
    folder = tmp_path / "sweep-frequency" / "frequency-8" / "analysis"
    folder.mkdir(parents=True)
    folder.joinpath("summary.json").write_text(json.dumps(_summary(8.0, 0.2, 0.1, 1.0, {"amplitude": 2e-3})))
    content, points = build_map([table])
    assert [p.case for p in points] == ["frequency-4", "frequency-5", "frequency-6", "frequency-8"]
    by_case = {p.case: p for p in points}
    assert by_case["frequency-5"].amplitude == pytest.approx(4.5e-3)
    assert by_case["frequency-5"].rows and not by_case["frequency-6"].rows
    assert by_case["frequency-8"].amplitude == 2e-3 and by_case["frequency-8"].path.is_dir()
    assert content["best"]["case"] == "frequency-5"
    (line,) = content["model_lines"]
    assert line["f_r_star"] == pytest.approx(f_r_star) and line["h0"] is None
    assert line["D_b"] == pytest.approx(np.mean([0.018, 0.022, 0.020, 0.02]))  # the summary's D_b 0.02 too
    assert line["f_rc_star"] == pytest.approx(float(theory.resonant_frequency(2.023 * line["D_b"])), rel=5e-4)
    assert main(["map", str(table), "-o", str(tmp_path / "out")]) == 0
    assert main(["map", str(table), "-o", str(tmp_path / "out2"), "--bands", "0.02"]) == 1  # no folders


def test_a_sloshing_bed_is_never_rows(tmp_path):
    # rows by r and bubbles, but the analysis found the surface rocking at f/2: from the case
    # folder and from the sweep table's flattened column alike
    import csv

    for k, sloshing in enumerate((True, False)):
        case = tmp_path / "sweep" / f"case{k}"
        (case / "analysis").mkdir(parents=True)
        (case / "analysis" / "summary.json").write_text(json.dumps(
            {**_summary(5.0, 0.8, 0.3, 3.0, {"amplitude": 8e-3}), "sloshing": {"detected": sloshing}}))
    _, points = build_map([tmp_path / "sweep"])
    assert [(p.case, p.rows) for p in points] == [("case0", False), ("case1", True)]
    table = tmp_path / "sweep.csv"
    with open(table, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["case", "vibration.frequency", "vibration.amplitude", "correlation.r.2T.mean",
                         "correlation.r.1T.mean", "bubbles.bubbles_per_row.mean", "sloshing.detected"])
        writer.writerows([["a", 5.0, 8e-3, 0.8, 0.3, 3.0, True], ["b", 5.0, 8e-3, 0.8, 0.3, 3.0, False]])
    _, points = build_map([table])
    assert [(p.case, p.rows) for p in points] == [("a", False), ("b", True)]


def test_band_edges_cover_the_window():
    assert band_edges(10, 3) == [(0, 3), (3, 6), (6, 10)]
    assert band_edges(9, 3) == [(0, 3), (3, 6), (6, 9)]
    assert band_edges(2, 5) == [(0, 2)]


CELL = 0.0025
LATTICE = Lattice()
SPLIT = 0.125  # lattice below, random bubbles above


def _write_split_case(case: Path, periods: int = 6, per_period: int = 10) -> Path:
    """Frames whose lower part is the periodic lattice and whose upper part holds random bubbles."""
    mesh = slab_mesh(0.2, 0.35, CELL)
    grid = PixelGrid(0.0, 0.2, 0.0, 0.35, CELL)
    out = case / "postProcessing" / "vtkWrite"
    out.mkdir(parents=True)
    rng = np.random.default_rng(5)
    entries = []
    for k in range(periods * per_period + 1):
        t = k * LATTICE.period / per_period
        lattice = LATTICE.centres(t, 0.2)
        lower = lattice[lattice[:, 1] < SPLIT - LATTICE.diameter]
        upper = np.column_stack([rng.uniform(0.02, 0.18, 8), rng.uniform(SPLIT + 0.02, 0.22, 8)])
        frame = bed_frame(grid, np.vstack([lower, upper]), LATTICE.diameter, t)
        block = mesh.copy()
        block.cell_data["alpha.particles"] = frame.data.ravel()
        name = f"{case.name}_{k}.vtm"
        pv.MultiBlock({"internal": block}).save(out / name)
        entries.append({"name": name, "time": round(t, 10)})
    (out / f"{case.name}.vtm.series").write_text(json.dumps({"file-series-version": "1.0", "files": entries}))
    return case


@pytest.fixture(scope="module")
def split_case(tmp_path_factory):
    return _write_split_case(tmp_path_factory.mktemp("banded") / "split")


def test_banded_r_is_high_where_the_lattice_is_and_low_above(split_case):
    source = open_source(split_case, SourceOptions(kind="openfoam", pixel_size=CELL))
    profile = banded_correlation(source, 1.0 / LATTICE.period, 0.025, spin_up=2 * LATTICE.period)
    bands = profile["bands"]
    assert profile["window"]["mode"] == "bed"
    assert profile["window"]["y1"] <= LATTICE.bed_height
    lower = [b for b in bands if b["y1"] <= SPLIT - 0.01]
    upper = [b for b in bands if b["y0"] >= SPLIT + 0.01]
    assert lower and upper
    for b in lower:
        assert b["r_2T"] > 0.95 and b["contrast"] >= 0.3
    for b in upper:
        assert abs(b["r_2T"]) < 0.3 and abs(b["contrast"]) < 0.3
    heights = [b["height"] for b in bands]
    assert heights == sorted(heights) and all(b["pairs"] > 0 for b in bands)


def test_map_with_bands_writes_the_scaleup_plot(split_case, tmp_path):
    summary = _summary(1.0 / LATTICE.period, 0.9, 0.1, 3.0)
    summary["parameters"]["spin_up"] = 2 * LATTICE.period
    (split_case / "analysis").mkdir(exist_ok=True)
    (split_case / "analysis" / "summary.json").write_text(json.dumps(summary))
    (split_case / "vibrobed-case.json").write_text(json.dumps({"parameters": {
        "vibration": {"frequency": 1.0 / LATTICE.period, "amplitude": 4.5e-3}, "bed": {"h0": 0.1, "width": 0.2},
        "particles": {"d_p": 238e-6, "rho_p": 2500.0}, "case": {"solver": "tfm"}}}))
    out = tmp_path / "map"
    assert main(["map", str(split_case), "-o", str(out), "--bands", "0.025", "--pixel-size", str(CELL)]) == 0
    content = json.loads((out / "map.json").read_text())
    assert (out / "scaleup.png").stat().st_size > 0
    (profile,) = content["bands"]
    assert profile["label"] == "split: W 200 mm, h0 100 mm"
    from vibrobed.design import structure_fade_height

    fade = structure_fade_height(content)
    assert fade is not None and SPLIT - 0.025 <= fade["height"] <= SPLIT + 0.03
