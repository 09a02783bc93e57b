"""Nothing lost: a sweep killed while a case runs resumes without redoing the finished cases.

tests/cases/test_sweep.py covers a case that *fails* (non-zero exit) and a changed parameter
file; this test kills the whole ``vibrobed-case sweep`` process (SIGTERM, then SIGKILL of its
process group, as a user's Ctrl-C or a lost session would) in the middle of the third case.
The stand-in for Allrun logs each start and end, so redone work is visible.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[2] / "cases" / "examples" / "vibratedBed.toml"

FAKE = """
import json, pathlib, sys, time
case = pathlib.Path.cwd()
root = case.parent.parent
with open(root / "runs.log", "a") as fh:
    fh.write("start " + case.name + "\\n")
if (root / ("hang-" + case.name)).exists():
    (root / ("hang-" + case.name)).unlink()
    (root / "hanging").write_text(case.name)
    time.sleep(300)                       # the sweep is killed here
rec = json.loads((case / "vibrobed-case.json").read_text())
(case / "analysis").mkdir(exist_ok=True)
(case / "analysis" / "summary.json").write_text(json.dumps(
    {"correlation": {"r_2T": rec["parameters"]["vibration"]["frequency"] / 10}}))
with open(root / "runs.log", "a") as fh:
    fh.write("end " + case.name + "\\n")
"""


def _log(root: Path) -> list[str]:
    p = root / "runs.log"
    return p.read_text().splitlines() if p.exists() else []


def test_killed_sweep_resumes_without_redoing_finished_cases(tmp_path):
    (tmp_path / "fake.py").write_text(FAKE)
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(f"""
base = "{EXAMPLE}"
output = "cases"
table = "table.csv"
command = "{sys.executable} ../../fake.py"
nice = 0
jobs = 1
[vary]
"vibration.frequency" = [3.0, 4.0, 5.0, 6.0]
""")
    (tmp_path / "hang-frequency-5").write_text("")
    cmd = [sys.executable, "-m", "vibrobed_cases.cli", "sweep", str(sweep)]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            start_new_session=True)
    try:
        for _ in range(600):
            if (tmp_path / "hanging").exists():
                break
            time.sleep(0.1)
        assert (tmp_path / "hanging").exists(), "the third case never started"
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    first = _log(tmp_path)
    assert first == ["start frequency-3", "end frequency-3", "start frequency-4",
                     "end frequency-4", "start frequency-5"]
    assert not (tmp_path / "cases" / "frequency-5" / ".vibrobed-sweep-done").exists()

    (tmp_path / "runs.log").unlink()
    out = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    second = _log(tmp_path)
    # finished cases are not redone; the interrupted one is rerun from scratch, then the rest
    assert second == ["start frequency-5", "end frequency-5", "start frequency-6",
                      "end frequency-6"], second
    assert "2 finished earlier" in out.stdout + out.stderr
    rows = (tmp_path / "table.csv").read_text().splitlines()
    assert len(rows) == 5                      # header + every case, the finished ones included
