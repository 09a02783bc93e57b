"""vibroBed: a measured shaker signal (vibration.table) drives frameMotion `table` in both variants.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from vibrobed.readers import read_frame_motion
from vibrobed_cases import ParamError, load
from vibrobed_cases.generator import case_files, write_case
from vibrobed_cases.sweep import load_sweep

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "cases" / "examples" / "vibratedBed.toml"
DEM_EXAMPLE = REPO / "cases" / "examples" / "vibratedBedCfdDem.toml"
A, F = 4.5e-3, 5.0


def sine_table(path: Path, t_end: float = 4.2, n_per_period: int = 200,
               quantity: str = "displacement") -> Path:
    """A sampled A sin(2 pi f t) (or its acceleration) as a shaker file."""
    w = 2 * math.pi * F
    lines = ["# t [s]  value", ""]
    n = int(round(t_end * F * n_per_period))
    for i in range(n + 1):
        t = i / (F * n_per_period)
        val = A * math.sin(w * t) if quantity == "displacement" else -A * w * w * math.sin(w * t)
        lines.append(f"{t:.9g} {val:.12g}")
    path.write_text("\n".join(lines) + "\n")
    return path


def params_file(tmp: Path, base: Path, table_line: str) -> Path:
    """A copy of `base` with vibration.table lines added, in its own folder."""
    text = base.read_text()
    text = text.replace("[vibration]\n", f"[vibration]\n{table_line}\n", 1)
    out = tmp / "bed.toml"
    out.write_text(text)
    return out


def entry(text: str, key: str) -> str:
    m = re.search(rf"^\s*{re.escape(key)}\s+([^;]+);", text, re.M)
    assert m, f"{key} not found"
    return m.group(1).strip()


@pytest.mark.parametrize("base", [EXAMPLE, DEM_EXAMPLE], ids=["tfm", "cfd-dem"])
def test_table_is_copied_and_named_in_frame_motion(tmp_path, base):
    table = sine_table(tmp_path / "shaker.dat")
    pfile = params_file(tmp_path, base, 'table = "shaker.dat"')
    params = load(pfile)
    r = params.resolved
    assert r["frameMotion"] == "table" and r["variant"] == "vibration"
    assert r["table"]["samples"] == 4201 and r["table"]["t_last"] == pytest.approx(4.2)
    assert r["table"]["peak_displacement"] == pytest.approx(A, rel=1e-6)
    # Gamma of the sampled sine: A w^2/g to the accuracy of the nodal second derivative
    assert r["Gamma"] == pytest.approx(A * (2 * math.pi * F) ** 2 / 9.81, rel=1e-3)
    f = case_files(params)
    assert f["constant/shaker.dat"] == table.read_text()
    fm = f["constant/frameMotionProperties"]
    assert entry(fm, "frameMotion") == "table" and "sinusoidalCoeffs" not in fm
    assert entry(fm, "quantity") == "displacement"
    assert entry(fm, "file") == '"<constant>/shaker.dat"'
    assert entry(fm, "outOfBounds") == "clamp" and entry(fm, "direction") == "(0 1 0)"
    # the case's params.toml names its own copy: regenerating from it gives the same case
    case = tmp_path / "case"
    write_case(params, case)
    assert 'table        = "constant/shaker.dat"' in (case / "params.toml").read_text()
    again = case_files(load(case / "params.toml"))
    assert set(again) == set(f)
    for rel, text in again.items():
        assert (case / rel).read_text() == text, rel


def test_acceleration_table_and_repeat(tmp_path):
    sine_table(tmp_path / "acc.dat", t_end=0.2, quantity="acceleration")
    pfile = params_file(tmp_path, EXAMPLE, 'table = "acc.dat"\ntable_quantity = "acceleration"\n'
                        'table_beyond = "repeat"')
    params = load(pfile)
    t = params.resolved["table"]
    assert t["quantity"] == "acceleration" and t["peak_displacement"] is None
    assert t["peak_acceleration"] == pytest.approx(A * (2 * math.pi * F) ** 2, rel=1e-9)
    fm = case_files(params)["constant/frameMotionProperties"]
    assert entry(fm, "quantity") == "acceleration" and entry(fm, "outOfBounds") == "repeat"
    assert not any("before the end time" in w for w in params.warnings)


def test_short_table_clamps_with_a_warning_or_is_refused(tmp_path):
    sine_table(tmp_path / "short.dat", t_end=1.0)              # the run lasts 20 T = 4 s
    params = load(params_file(tmp_path, EXAMPLE, 'table = "short.dat"'))
    assert any("ends at t = 1 s, before the end time 4 s" in w and "keeps its last" in w
               for w in params.warnings), params.warnings
    with pytest.raises(ParamError) as err:
        load(params_file(tmp_path, EXAMPLE, 'table = "short.dat"\ntable_beyond = "error"'))
    assert any(p.startswith("vibration.table:") and "before the end time" in p
               for p in err.value.problems)
    # a shortened run fits inside the table
    ok = load(params_file(tmp_path, EXAMPLE, 'table = "short.dat"\ntable_beyond = "error"'),
              ["time.end_periods=5"])
    assert ok.resolved["end_time"] == pytest.approx(1.0)


@pytest.mark.parametrize("content, words", [
    (None, "no such file"),
    ("0 0\n0.1 0.001 7\n", "has 3 columns, expected 2"),
    ("0 0\n0.1 abc\n", "is not two numbers"),
    ("0 0\n0.2 0.001\n0.1 0.002\n", "times must increase strictly"),
    ("0 0\n0.1 0.001\n0.1 0.002\n", "times must increase strictly"),
    ("# only a comment\n0 0\n", "1 sample(s), at least 2"),
    ("0 0\n0.1 nan\n", "non-finite"),
])
def test_bad_tables_name_the_key(tmp_path, content, words):
    if content is not None:
        (tmp_path / "bad.dat").write_text(content)
    with pytest.raises(ParamError) as err:
        load(params_file(tmp_path, EXAMPLE, 'table = "bad.dat"'))
    assert any(p.startswith("vibration.table:") and words in p for p in err.value.problems), \
        err.value.problems


def test_bad_table_quantity_is_rejected(tmp_path):
    sine_table(tmp_path / "shaker.dat")
    with pytest.raises(ParamError) as err:
        load(params_file(tmp_path, EXAMPLE, 'table = "shaker.dat"\ntable_quantity = "velocity"'))
    assert any(p.startswith("vibration.table_quantity:") for p in err.value.problems)


def test_path_is_relative_to_the_parameter_file_also_in_sweeps(tmp_path, monkeypatch):
    sub = tmp_path / "inputs"
    sub.mkdir()
    sine_table(sub / "shaker.dat")
    pfile = params_file(sub, EXAMPLE, 'table = "shaker.dat"')
    monkeypatch.chdir(tmp_path)                                   # not the file's folder
    assert load(pfile).resolved["frameMotion"] == "table"
    (sub / "sweep.toml").write_text('base = "bed.toml"\n[vary]\n"vibration.frequency" = [5.0, 6.0]\n')
    sweep = load_sweep(sub / "sweep.toml")
    assert [c.params.resolved["frameMotion"] for c in sweep.cases] == ["table", "table"]
    assert all("constant/shaker.dat" in c.params.files for c in sweep.cases)


def test_no_table_no_table_files(tmp_path):
    f = case_files(load(EXAMPLE))
    assert "constant/shaker.dat" not in f and "tableCoeffs" not in f["constant/frameMotionProperties"]
    assert '"table"' not in f["vibrobed-case.json"]


@pytest.mark.foam
def test_two_fluid_solver_follows_the_table(tmp_path, run_foam):
    """vibratedTwoPhaseEulerFoam reads the generated table dictionary and moves the frame."""
    sine_table(tmp_path / "shaker.dat", t_end=0.2)
    pfile = params_file(tmp_path, EXAMPLE, 'table = "shaker.dat"')
    case = tmp_path / "c"
    write_case(load(pfile, ["bed.width=0.05", "bed.height=0.1", "bed.h0=0.04",
                            "mesh.cell_size='5 mm'", "time.end_periods=0.1", "run.ranks=1",
                            "run.analyse=false"]), case)
    run_foam("./Allrun", cwd=case, log="log.Allrun", timeout=600)
    log = (case / "log.vibratedTwoPhaseEulerFoam").read_text()
    assert "FOAM FATAL" not in log and re.search(r"^End\s*$", log, re.M)
    assert "201 samples of displacement" in log
    fm = read_frame_motion(case)
    assert fm["t"][-1] == pytest.approx(0.02, abs=1e-3)
    w = 2 * math.pi * F
    # linear interpolation of 200 samples per period: error <= A (w h)^2 / 8 = 2.2e-7 m
    assert np.max(np.abs(fm["x_y"] - A * np.sin(w * fm["t"]))) < 1e-6
    assert np.max(np.abs(np.r_[fm["x_x"], fm["x_z"]])) == 0
