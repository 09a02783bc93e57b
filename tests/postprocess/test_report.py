"""vibroBed tests: summaries, output protection and the Markdown report.

License: GPL-3.0-or-later
"""

import json
import math

import pytest

from vibrobed.errors import VibrobedError
from vibrobed.report import load_summary, markdown_report, prepare_output_dir, write_csv, write_json


def test_output_folder_is_never_silently_reused(tmp_path):
    out = prepare_output_dir(tmp_path / "a", overwrite=False)
    (out / "summary.json").write_text("{}")
    with pytest.raises(VibrobedError, match="already holds results"):
        prepare_output_dir(out, overwrite=False)
    assert prepare_output_dir(out, overwrite=True) == out
    (tmp_path / "file").write_text("x")
    with pytest.raises(VibrobedError, match="not a folder"):
        prepare_output_dir(tmp_path / "file", overwrite=True)


def test_json_nan_becomes_null_and_csv_blank(tmp_path):
    write_json(tmp_path / "s.json", {"r": math.nan, "list": [1.0, math.inf]})
    assert json.loads((tmp_path / "s.json").read_text()) == {"r": None, "list": [1.0, None]}
    write_csv(tmp_path / "t.csv", [{"a": 1, "b": None}])
    assert (tmp_path / "t.csv").read_text().splitlines() == ["a,b", "1,"]


def test_markdown_report_rows(tmp_path):
    run = tmp_path / "run5Hz"
    run.mkdir()
    write_json(run / "summary.json", {
        "name": "bed", "figures": ["correlation.png"],
        "correlation": {"r": {"2T": {"mean": 0.81, "sd": 0.05}, "1T": {"mean": 0.3, "sd": 0.1}}},
        "bubbles": {"D_b": {"mean": 0.02, "sd": 0.003}, "u_b": {"mean": 0.31, "sd": 0.04},
                    "lambda_H": {"mean": 0.05, "sd": 0.01}, "lambda_V": {"mean": 0.062, "sd": 0.004},
                    "bubbles_per_row": {"mean": 3.5, "sd": 0.5}},
        "table1": {"u_b_star": 0.3145, "h_1c": 0.042, "h_1c_star": 0.0405, "f_rc_star": 5.12},
    })
    text = markdown_report([load_summary(run)], tmp_path / "report.md")
    row = next(line for line in text.splitlines() if line.startswith("| run5Hz"))
    assert "0.81 ± 0.05" in row and "20.0 ± 3.0" in row and "0.31" in row and "42.0" in row and "5.12" in row
    assert "](run5Hz/correlation.png)" in text
    with pytest.raises(VibrobedError, match="no analysis summary"):
        load_summary(tmp_path / "nothing")
