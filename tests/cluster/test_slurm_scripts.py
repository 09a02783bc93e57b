"""vibroBed: the [slurm] section, the generated batch scripts and the state of a case from its
markers (no SLURM daemons needed).

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from vibrobed_cases import ParamError, slurm
from vibrobed_cases.params import load
from vibrobed_cases.sweep import MARKER, case_digest

EXAMPLE = Path(__file__).resolve().parents[2] / "cases" / "examples" / "vibratedBed.toml"


def params(*sets: str):
    return load(EXAMPLE, list(sets))


def test_bad_slurm_settings_name_section_and_key():
    with pytest.raises(ParamError) as info:
        params("run.ranks=4", "slurm.time=2h", "slurm.nodes=5", 'slurm.extra=["qos=x"]',
               "slurm.mem_per_cpu=lots", "slurm.ntasks=3")
    problems = "\n".join(info.value.problems)
    assert "slurm.ntasks: unknown key" in problems
    with pytest.raises(ParamError) as info:
        params("run.ranks=4", "slurm.time=2h", "slurm.nodes=5", 'slurm.extra=["qos=x"]',
               "slurm.mem_per_cpu=lots")
    problems = info.value.problems
    assert any(p.startswith("slurm.time: '2h' is not a SLURM time limit") for p in problems)
    assert any(p.startswith("slurm.nodes: 5 nodes for run.ranks = 4") for p in problems)
    assert any(p.startswith("slurm.extra[0]:") for p in problems)
    assert any(p.startswith("slurm.mem_per_cpu:") for p in problems)
    with pytest.raises(ParamError) as info:
        params("run.ranks=8", "slurm.nodes=2", "slurm.ntasks_per_node=3")
    assert info.value.problems == ["slurm.ntasks_per_node: 3 x slurm.nodes = 2 holds fewer "
                                   "than run.ranks = 8 tasks"]
    for ok in ("30", "1:00:00", "2-12:00:00", "45:00", "2-6"):
        params(f'slurm.time="{ok}"')


def test_job_script_of_a_multi_node_case(tmp_path):
    p = params("run.ranks=8", "slurm.nodes=2", "slurm.ntasks_per_node=4", 'slurm.time="4:00:00"',
               'slurm.partition="compute"', 'slurm.account="proj42"', 'slurm.mem_per_cpu="2G"',
               'slurm.extra=["--qos=long", "--mail-type=END"]',
               'slurm.environment="module load openfoam && . /opt/vibroBed/etc/bashrc"')
    text = slurm.job_script(p, tmp_path / "big")
    lines = [ln for ln in text.splitlines() if ln.startswith("#SBATCH")]
    assert lines == ["#SBATCH --job-name=vb-big", "#SBATCH --ntasks=8", "#SBATCH --nodes=2",
                     "#SBATCH --ntasks-per-node=4", "#SBATCH --time=4:00:00",
                     "#SBATCH --partition=compute", "#SBATCH --account=proj42",
                     "#SBATCH --mem-per-cpu=2G", "#SBATCH --requeue",
                     "#SBATCH --open-mode=append",
                     f"#SBATCH --output={(tmp_path / 'big').resolve()}/slurm-%j.out",
                     "#SBATCH --qos=long", "#SBATCH --mail-type=END"]
    assert "module load openfoam && . /opt/vibroBed/etc/bashrc ||" in text
    assert "foamListTimes -processor -latestTime" in text and "runParallel -append" in text
    serial = slurm.job_script(params("run.ranks=1"), tmp_path / "small")
    assert "#SBATCH --ntasks=1" in serial and "--nodes" not in serial
    assert "runParallel" not in serial and "runApplication -append" in serial
    assert slurm.default_environment() in serial
    # a CFD-DEM case analyses the gas fraction and is not reconstructed, like its Allrun
    dem = slurm.job_script(params('case.solver="cfd-dem"', "vibration.start=0.1"), tmp_path / "d")
    assert "--field voidfraction --field-is-gas-fraction" in dem and "reconstructPar" not in dem
    assert "--field voidfraction" not in text and "reconstructPar -latestTime" in text
    # the script is valid bash
    (tmp_path / "job.slurm").write_text(text)
    assert subprocess.run(["bash", "-n", str(tmp_path / "job.slurm")]).returncode == 0


def test_batch_settings_do_not_change_a_case():
    a = params("slurm.time=60")
    b = params("slurm.time=120", 'slurm.partition="short"')
    assert case_digest(a) == case_digest(b) == case_digest(params())
    assert case_digest(params("time.end_periods=3")) != case_digest(params())
    assert slurm.header_key(a) != slurm.header_key(b)


@pytest.mark.parametrize("marker, submitted, expected", [
    (None, None, "not submitted"),
    ("running 12_1 1700000000", {"job": "12_1"}, "cancelled"),
    ("cancelled 12_1 1700000000", {"job": "12_1"}, "cancelled"),
    ("failed 12_1 1700000000 3", {"job": "12_1"}, "failed"),
    (None, {"job": "12_1"}, "cancelled"),
])
def test_state_from_the_markers(tmp_path, monkeypatch, marker, submitted, expected):
    monkeypatch.setattr(slurm, "ended_state", lambda job: None)   # no accounting here
    case = tmp_path / "c"
    case.mkdir()
    if marker:
        (case / slurm.STATE_FILE).write_text(marker + "\n")
    if submitted:
        (case / slurm.SUBMITTED_FILE).write_text(json.dumps({**submitted, "digest": "d1"}))
    st = slurm.case_state(case, "d1", {})
    assert st.state == expected
    if expected == "failed":
        assert st.detail == "exit 3"
    # the queue wins over the markers; a finished marker of the same digest wins over both
    if submitted:
        assert slurm.case_state(case, "d1", {"12_1": "PENDING"}).state == "pending"
        assert slurm.case_state(case, "d1", {"12_1": "RUNNING"}).state == "running"
        # parameters changed since: the old submission does not count
        assert slurm.case_state(case, "d2", {}).state == "not submitted"
    (case / MARKER).write_text(json.dumps({"digest": "d1"}))
    assert slurm.case_state(case, "d1", {"12_1": "RUNNING"}).state == "done"
    assert slurm.case_state(case, "d2", {}).state != "done"
