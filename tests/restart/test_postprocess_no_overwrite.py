"""Nothing lost: one post-processing run never silently overwrites another's results.

tests/postprocess/test_cli.py checks a repeated ``analyse`` into one folder; here a *different*
command (correlate, bubbles) aimed at a folder that holds analyse results, and a run of another
case into it, are refused with a message and leave every byte of the first results in place;
``--overwrite`` is the only way in.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "postprocess"))

from vtk_cases import write_frame_motion, write_vtkwrite_series  # noqa: E402
from vibrobed.cli import main  # noqa: E402


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


@pytest.fixture
def two_cases(tmp_path):
    cases = []
    for name, times in (("a", [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]), ("b", [0.0, 0.1, 0.2, 0.3, 0.4, 0.5])):
        case = tmp_path / name
        write_vtkwrite_series(case, times)
        write_frame_motion(case, 5.0)
        cases.append(case)
    return cases


@pytest.mark.parametrize("command", [["correlate"], ["bubbles"], ["analyse"]])
def test_second_run_into_results_is_refused(two_cases, tmp_path, capsys, command):
    a, b = two_cases
    out = tmp_path / "results"
    common = ["--quiet", "--pixel-size", "0.01", "--frequency", "5"]
    assert main(["analyse", str(a), "--output", str(out)] + common) == 0
    capsys.readouterr()
    before = _snapshot(out)
    assert before, "analyse wrote nothing"
    opt = "--output" if command == ["analyse"] else "-o"
    code = main(command + [str(b), opt, str(out)] + common)
    err = capsys.readouterr().err
    assert code == 1 and "Traceback" not in err
    assert str(out) in err or "exists" in err or "overwrite" in err, err
    assert _snapshot(out) == before                   # every byte of the first run kept
    # asking for it explicitly is allowed
    assert main(command + [str(b), opt, str(out), "--overwrite"] + common) == 0
