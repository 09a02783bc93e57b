"""vibroBed: sweeps generate one case per point, resume, and tabulate the summaries.

The cases run a fake command (a few lines of Python standing in for Allrun) so the
resume logic is tested in a second; a real run is covered by tests/tutorials.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import csv
import json
import math
import signal
import sys
from pathlib import Path

import pytest

from vibrobed_cases import ParamError
from vibrobed_cases.cli import main
from vibrobed_cases.params import read_toml
from vibrobed_cases.sweep import MARKER, load_sweep, run_sweep

EXAMPLE = Path(__file__).resolve().parents[2] / "cases" / "examples" / "vibratedBed.toml"

# stands in for Allrun: logs its run, fails once where told to, writes a summary from the case
FAKE = """
import json, os, pathlib, sys
case = pathlib.Path.cwd()
with open(case.parent.parent / "runs.log", "a") as fh:
    fh.write(case.name + "\\n")
flag = case.parent.parent / ("fail-" + case.name)
if flag.exists():
    flag.unlink()
    sys.exit(3)
rec = json.loads((case / "vibrobed-case.json").read_text())
f = rec["parameters"]["vibration"]["frequency"]
(case / "analysis").mkdir(exist_ok=True)
(case / "analysis" / "summary.json").write_text(json.dumps(
    {"correlation": {"r_2T": round(1 - abs(f - 5) / 10, 3)}, "bubbles": {"count": int(f)}}))
"""


@pytest.fixture
def sweep_file(tmp_path: Path) -> Path:
    (tmp_path / "fake.py").write_text(FAKE)
    s = tmp_path / "freq.toml"
    s.write_text(f"""
base = "{EXAMPLE}"
output = "cases"
command = "{sys.executable} ../../fake.py"
nice = 0
jobs = 1
[set]
"time.end_periods" = 2
[vary]
"vibration.frequency" = [4, 5, 6]
"flow.U_Umf" = [1.2, 1.4]
""")
    return s


def runs(tmp_path: Path) -> list[str]:
    log = tmp_path / "runs.log"
    return log.read_text().split() if log.exists() else []


def test_sweep_runs_resumes_and_tabulates(tmp_path, sweep_file):
    sw = load_sweep(sweep_file)
    assert len(sw.cases) == 6
    names = [c.name for c in sw.cases]
    assert names[0] == "frequency-4_U_Umf-1.2" and len(set(names)) == 6
    # one case fails ("interrupted") the first time
    (tmp_path / "fail-frequency-5_U_Umf-1.4").write_text("")
    lines: list[str] = []
    run_sweep(sw, say=lines.append)
    assert sorted(runs(tmp_path)) == sorted(names)
    assert not (tmp_path / "cases" / "frequency-5_U_Umf-1.4" / MARKER).exists()
    assert any("failed" in line for line in lines) and "6 to run" in lines[0]
    # the second call reruns the failed case only
    (tmp_path / "runs.log").unlink()
    lines.clear()
    run_sweep(load_sweep(sweep_file), say=lines.append)
    assert runs(tmp_path) == ["frequency-5_U_Umf-1.4"]
    assert "5 finished earlier" in lines[0]
    # a third call runs nothing
    (tmp_path / "runs.log").unlink()
    table = run_sweep(load_sweep(sweep_file), say=lambda s: None)
    assert runs(tmp_path) == []
    rows = list(csv.DictReader(open(table)))
    assert len(rows) == 6
    for row in rows:
        f = float(row["vibration.frequency"])
        assert float(row["correlation.r_2T"]) == pytest.approx(1 - abs(f - 5) / 10)
        assert int(row["bubbles.count"]) == int(f)
        assert float(row["U"]) == pytest.approx(float(row["flow.U_Umf"]) * float(row["Umf"]))
        assert float(row["Gamma"]) == pytest.approx(4.5e-3 * (2 * 3.141592653589793 * f) ** 2
                                                    / 9.81)
    # every case carries the sweep's fixed override
    rec = json.loads((tmp_path / "cases" / names[0] / "vibrobed-case.json").read_text())
    assert rec["parameters"]["time"]["end_periods"] == 2


def test_changed_parameters_invalidate_a_finished_case(tmp_path, sweep_file):
    run_sweep(load_sweep(sweep_file), say=lambda s: None)
    (tmp_path / "runs.log").unlink()
    # a different fixed override changes every case: all rerun
    run_sweep(load_sweep(sweep_file, ["time.end_periods=3"]), say=lambda s: None)
    assert len(runs(tmp_path)) == 6


def test_zip_combination_and_dry_run(tmp_path, sweep_file):
    text = sweep_file.read_text().replace('jobs = 1', 'jobs = 1\ncombine = "zip"')
    text = text.replace('"flow.U_Umf" = [1.2, 1.4]', '"flow.U_Umf" = [1.2, 1.4, 1.6]')
    sweep_file.write_text(text)
    assert main(["sweep", str(sweep_file), "--dry-run"]) == 0
    made = sorted(p.name for p in (tmp_path / "cases").iterdir())
    assert made == ["frequency-4_U_Umf-1.2", "frequency-5_U_Umf-1.4", "frequency-6_U_Umf-1.6"]
    assert runs(tmp_path) == []
    assert all((tmp_path / "cases" / m / "Allrun").exists() for m in made)


def test_bad_sweep_files(tmp_path, sweep_file):
    sweep_file.write_text('typo = 1\n' + sweep_file.read_text())
    with pytest.raises(ParamError) as info:
        load_sweep(sweep_file)
    assert any(p.startswith("typo:") for p in info.value.problems)
    bad = tmp_path / "neg.toml"
    bad.write_text(f'base = "{EXAMPLE}"\n[vary]\n"vibration.amplitude" = [0.001, -0.002]\n')
    with pytest.raises(ParamError) as info:
        load_sweep(bad)
    assert any("vibration.amplitude" in p and "amplitude--0.002" in p for p in info.value.problems)


def test_batch_settings_do_not_rerun_finished_cases(tmp_path, sweep_file):
    run_sweep(load_sweep(sweep_file), say=lambda s: None)
    (tmp_path / "runs.log").unlink()
    lines: list[str] = []
    run_sweep(load_sweep(sweep_file, ["slurm.time=30", 'slurm.partition="short"']),
              say=lines.append)
    assert runs(tmp_path) == [] and "6 finished earlier" in lines[0]


def test_status_and_slurm_dry_run(tmp_path, sweep_file, capsys):
    (tmp_path / "fail-frequency-6_U_Umf-1.2").write_text("")
    run_sweep(load_sweep(sweep_file), say=lambda s: None)
    capsys.readouterr()
    # a local sweep folder: finished cases from their markers, the failed one not finished
    assert main(["status", str(tmp_path / "cases")]) == 0
    rows = {ln.split()[0]: ln.split()[1] for ln in capsys.readouterr().out.splitlines()[:-1]}
    assert len(rows) == 6 and rows.pop("frequency-6_U_Umf-1.2") == "not"
    assert set(rows.values()) == {"done"}
    # --scheduler slurm --dry-run: job scripts for the unfinished case only, nothing submitted
    assert main(["sweep", str(sweep_file), "--scheduler", "slurm", "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "5 finished" in out and "1 to submit" in out and "not submitted" in out
    script = (tmp_path / "cases" / "slurm" / "run-1.sbatch").read_text()
    assert "#SBATCH --array=0-0" in script and "frequency-6_U_Umf-1.2" in script
    assert "#SBATCH --ntasks=2" in script            # run.ranks of the example
    assert (tmp_path / "cases" / "frequency-6_U_Umf-1.2" / "job.slurm").exists()
    assert not (tmp_path / "cases" / "frequency-4_U_Umf-1.2" / "job.slurm").exists()
    assert not (tmp_path / "cases" / "slurm" / "sweep.json").exists()


@pytest.fixture
def ctrl_c_raises():
    """SIGINT raising KeyboardInterrupt, as in a terminal. A test run started in the background
    of a shell without job control (``nohup ... &``) inherits SIGINT ignored, and Python then
    installs no handler: a sweep run that way rightly ignores Ctrl-C, which is not under test."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_ctrl_c_exits_130_and_keeps_finished_cases(tmp_path, sweep_file, capsys, ctrl_c_raises):
    # the second case's command sends SIGINT to vibrobed-case (its parent), as Ctrl-C would
    hit = "frequency-4_U_Umf-1.4"
    command = f"{sys.executable} ../../fake.py"
    sweep_file.write_text(sweep_file.read_text().replace(
        command, f'if [ \\"${{PWD##*/}}\\" = {hit} ]; then kill -INT $PPID; sleep 1; fi; {command}'))
    assert main(["sweep", str(sweep_file)]) == 130
    err = capsys.readouterr().err
    assert "vibrobed-case: interrupted (finished cases are kept; run again to resume)" in err
    assert "Traceback" not in err
    assert runs(tmp_path) == ["frequency-4_U_Umf-1.2"]
    assert (tmp_path / "cases" / "frequency-4_U_Umf-1.2" / MARKER).exists()
    assert not (tmp_path / "cases" / hit / MARKER).exists()


SHIPPED_SWEEPS = sorted(p for p in EXAMPLE.parent.glob("*.toml")
                        if "vary" in read_toml(p))


@pytest.mark.parametrize("path", SHIPPED_SWEEPS, ids=lambda p: p.stem)
def test_every_shipped_sweep_builds_the_cases_it_promises(path):
    """Each example sweep loads against its base; every case holds its fixed and varied values."""
    raw = read_toml(path)
    lengths = [len(v) for v in raw["vary"].values()]
    sweep = load_sweep(path)
    assert len(sweep.cases) == (lengths[0] if raw.get("combine") == "zip" else math.prod(lengths))
    assert len({c.name for c in sweep.cases}) == len(sweep.cases)
    for case in sweep.cases:
        for key, value in (raw.get("set", {}) | case.point).items():
            held = case.params.values
            for part in key.split("."):      # section.key, or section.table.key
                held = held[part]
            assert held == pytest.approx(value), (case.name, key)
