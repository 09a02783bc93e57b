"""Shared pytest fixtures: the OpenFOAM/vibroBed environment and case helpers."""
from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Callable, Sequence
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def _sourced_environment() -> dict[str, str]:
    """Environment of a bash shell that sourced etc/bashrc."""
    proc = subprocess.run(
        ["bash", "-c", f". '{REPO}/etc/bashrc' >/dev/null && env -0"],
        capture_output=True,
        check=False,
    )
    if proc.returncode != 0:
        pytest.fail(
            "sourcing etc/bashrc failed (run bin/vibrobed-setup first):\n"
            + proc.stderr.decode(errors="replace")
        )
    env: dict[str, str] = {}
    for item in proc.stdout.split(b"\0"):
        if b"=" in item:
            key, _, value = item.partition(b"=")
            env[key.decode()] = value.decode(errors="replace")
    return env


@pytest.fixture(scope="session")
def foam_env() -> dict[str, str]:
    """The environment every OpenFOAM command of the tests runs in."""
    return _sourced_environment()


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
