"""Shared pytest fixtures: the OpenFOAM/vibroBed environment and case helpers."""
from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Callable, Sequence
from pathlib import Path

import pytest

from vibrobed.foamenv import FoamEnvironmentError, sourced_environment

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def foam_env() -> dict[str, str]:
    """The environment every OpenFOAM command of the tests runs in."""
    try:
        return dict(sourced_environment())
    except FoamEnvironmentError as error:
        pytest.fail(str(error))


class FoamRunError(AssertionError):
    """An OpenFOAM command failed; the message carries the end of its log."""


RunFoam = Callable[..., subprocess.CompletedProcess]


@pytest.fixture
def run_foam(foam_env: dict[str, str]) -> RunFoam:
    """Run a command in the OpenFOAM environment, logging to ``log`` (a path).

    ``run_foam(["blockMesh"], cwd=case)`` asserts success unless
    ``check=False``; the returned CompletedProcess holds the output as text.
    """

    def run(
        cmd: Sequence[str] | str,
        cwd: Path | str,
        log: Path | str | None = None,
        check: bool = True,
        timeout: float = 900,
        env: dict[str, str] | None = None,
    ) -> subprocess.CompletedProcess:
        full_env = dict(foam_env)
        if env:
            full_env.update(env)
        shell = isinstance(cmd, str)
        proc = subprocess.run(
            cmd,
            cwd=cwd,
            env=full_env,
            shell=shell,
            executable="/bin/bash" if shell else None,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=timeout,
            check=False,
        )
        if log is not None:
            Path(cwd, log).write_text(proc.stdout)
        if check and proc.returncode != 0:
            tail = "\n".join(proc.stdout.splitlines()[-40:])
            raise FoamRunError(f"{cmd!r} in {cwd} exited {proc.returncode}:\n{tail}")
        return proc

    return run


@pytest.fixture
def foam_case(tmp_path: Path) -> Callable[[Path | str, str | None], Path]:
    """Copy a case directory into the test's tmp folder and return the copy."""

    def copy(source: Path | str, name: str | None = None) -> Path:
        source = Path(os.path.expandvars(str(source)))
        target = tmp_path / (name or source.name)
        shutil.copytree(source, target, symlinks=True)
        return target

    return copy


@pytest.fixture(scope="session")
def repo_dir() -> Path:
    return REPO
