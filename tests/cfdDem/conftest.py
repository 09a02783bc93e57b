"""vibroBed tests/cfdDem: fixtures to write and run small vibratedCfdDemFoam cases.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))        # cfddem_reference (test helpers)

from vibrobed.stability.cfddem_case import CfdDemCase  # noqa: E402


@pytest.fixture
def cfddem_run(tmp_path, run_foam):
    """Write a CfdDemCase into tmp_path/<name>, mesh it and run the solver."""

    def run(case: CfdDemCase, name: str = "case", np_: int = 1, check: bool = True,
            mesh: bool = True, write: bool = True):
        """write=False: run the files already in tmp_path/<name> (edited by the test)."""
        path = case.write(tmp_path / name) if write else tmp_path / name
        if mesh:
            run_foam(["blockMesh"], cwd=path, log="log.blockMesh")
        if np_ == 1:
            proc = run_foam(["vibratedCfdDemFoam"], cwd=path, log="log.solver", check=check)
        else:
            run_foam(["decomposePar", "-force"], cwd=path, log="log.decomposePar")
            proc = run_foam(
                ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_),
                 "vibratedCfdDemFoam", "-parallel"],
                cwd=path, log="log.solver", check=check,
            )
        return path, proc

    return run
