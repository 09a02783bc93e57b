"""Bad input to the case generator and to post-processing gives one clear message naming the input.

Only what tests/cases/test_params.py and tests/postprocess/test_cli.py do not already cover:
vibration f <= 0 given on the command line, a wrong type inside a table key
(friction.coefficients: found by this suite as a traceback, fixed in cases/ since), unknown keys through --set; VTK frames that are empty (0 bytes), a
truncated or non-JSON .vtm.series, a series naming a frame file that is not there.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from vibrobed.stability.scenes import REDUCED_BASE

HERE = Path(__file__).resolve().parent
BASE = REDUCED_BASE                  # the stability suite's reduced bed (package data)
sys.path.insert(0, str(HERE.parent / "postprocess"))

from vtk_cases import write_vtkwrite_series  # noqa: E402  (tests/postprocess helper)
from vibrobed.cli import main as vibrobed_main  # noqa: E402


def _case_cli(tmp_path: Path, *sets: str) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "vibrobed_cases.cli", "new", str(BASE), "-o",
           str(tmp_path / "case")]
    for s in sets:
        cmd += ["--set", s]
    return subprocess.run(cmd, capture_output=True, text=True)


@pytest.mark.parametrize("setting, words", [
    ("vibration.frequency=0", ["vibration.frequency", "must be > 0", "got 0"]),
    ("vibration.frequency=-5", ["vibration.frequency", "must be > 0", "got -5"]),
    ("vibration.amplitude=-1e-3", ["vibration.amplitude", "negative"]),
    ("vibration.ampltude=1e-3", ["vibration.ampltude", "unknown key"]),
    ("friction.coefficients=5", ["friction.coefficients", "expected a table"]),
    ("bed.h0='tall'", ["bed.h0", "expected a number"]),
    ("friction.model=guoboyce", ["friction.model", "must be one of", "GuoBoyce"]),
])
def test_generator_names_the_bad_key(tmp_path, setting, words):
    proc = _case_cli(tmp_path, setting)
    assert proc.returncode == 1, proc.stdout + proc.stderr      # bad data: exit 1
    err = proc.stderr + proc.stdout
    assert "Traceback" not in err
    for w in words:
        assert w in err, err
    assert not (tmp_path / "case").exists()        # nothing half-written


def test_generator_names_a_non_number_friction_coefficient(tmp_path):
    proc = _case_cli(tmp_path, 'friction.coefficients={phi = "steep"}')
    err = proc.stderr + proc.stdout
    assert proc.returncode == 1 and "Traceback" not in err
    assert "friction.coefficients.phi" in err


# ------------------------------------------------------------------ post-processing
@pytest.fixture
def frames(tmp_path):
    case = tmp_path / "frames"
    series = write_vtkwrite_series(case, [0.0, 0.1, 0.2, 0.3, 0.4, 0.5])
    return case, series


def _correlate(case: Path, out: Path, capsys) -> tuple[int, str]:
    code = vibrobed_main(["correlate", str(case), "--frequency", "5", "-o", str(out), "--quiet",
                          "--pixel-size", "0.01"])
    return code, capsys.readouterr().err


def test_control_frames_correlate(frames, tmp_path, capsys):
    case, _ = frames
    code, err = _correlate(case, tmp_path / "out", capsys)
    assert code == 0, err


def test_empty_vtk_file_is_named(frames, tmp_path, capsys):
    case, _ = frames
    vtu = sorted((case / "postProcessing" / "vtkWrite").rglob("internal.vtu"))[2]
    vtu.write_bytes(b"")
    code, err = _correlate(case, tmp_path / "out", capsys)
    assert code == 1 and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert vtu.parent.name in err or "vtk" in err.lower(), err


def test_truncated_series_file_is_named(frames, tmp_path, capsys):
    case, series = frames
    series.write_text(series.read_text()[:40])
    code, err = _correlate(case, tmp_path / "out", capsys)
    assert code == 1 and "Traceback" not in err
    assert series.name in err, err


def test_series_naming_a_missing_frame(frames, tmp_path, capsys):
    case, series = frames
    data = json.loads(series.read_text())
    missing = series.parent / data["files"][3]["name"]
    missing.unlink()
    code, err = _correlate(case, tmp_path / "out", capsys)
    assert code == 1 and "Traceback" not in err
    assert missing.name in err, err
