"""bin/vibrobed-setup: idempotent, and set-up errors say what to do."""
from __future__ import annotations

import os
import subprocess
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SETUP = REPO / "bin" / "vibrobed-setup"


def _fake_tool(bin_dir: Path, name: str, script: str) -> None:
    tool = bin_dir / name
    tool.write_text("#!/bin/sh\n" + script + "\n")
    tool.chmod(0o755)


def _run_setup(args: list[str], path_prefix: Path | None = None,
               extra_env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("WM_", "FOAM_"))}
    if path_prefix is not None:
        env["PATH"] = f"{path_prefix}:{env['PATH']}"
    env.update(extra_env or {})
    return subprocess.run([str(SETUP), *args], env=env, capture_output=True, text=True,
                          timeout=600, check=False)


@pytest.fixture
def missing_package_tools(tmp_path: Path) -> Path:
    """A PATH folder whose dpkg-query reports every package as absent."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    _fake_tool(bin_dir, "dpkg-query", "exit 1")
    return bin_dir


def test_second_run_skips_installs() -> None:
    first = _run_setup([])
    assert first.returncode == 0, first.stderr
    start = time.monotonic()
    second = _run_setup([])
    elapsed = time.monotonic() - start
    assert second.returncode == 0, second.stderr
    assert "Debian packages present" in second.stdout
    assert "SDK present" in second.stdout
    assert "Python environment present" in second.stdout
    assert elapsed < 20, f"an up-to-date set-up took {elapsed:.1f} s"


def test_no_root_for_apt_says_what_to_do(missing_package_tools: Path) -> None:
    _fake_tool(missing_package_tools, "id", 'if [ "$1" = "-u" ]; then echo 1000; else echo user; fi')
    _fake_tool(missing_package_tools, "sudo", "exit 1")
    proc = _run_setup(["--no-sdk", "--no-python"], missing_package_tools)
    assert proc.returncode != 0
    assert "needs root" in proc.stderr
    assert "sudo" in proc.stderr
    assert "openfoam" in proc.stderr  # names what an administrator must install
    assert "line " not in proc.stderr  # a message, not a stack of shell errors


def test_no_network_to_mirror_says_what_to_do(missing_package_tools: Path) -> None:
    _fake_tool(missing_package_tools, "apt-get",
               "echo 'Temporary failure resolving deb.debian.org' >&2; exit 100")
    proc = _run_setup(["--no-sdk", "--no-python"], missing_package_tools)
    assert proc.returncode != 0
    assert "failed" in proc.stderr
    assert "network" in proc.stderr
    assert "Temporary failure resolving" in proc.stderr  # the cause is shown


def test_wrong_openfoam_version_on_path(tmp_path: Path) -> None:
    foam = tmp_path / "OpenFOAM-v2306"
    (foam / "wmake").mkdir(parents=True)
    (foam / "src" / "OpenFOAM" / "lnInclude").mkdir(parents=True)
    _fake_tool(foam / "wmake", "wmake", "exit 0")
    proc = _run_setup(["--no-apt", "--no-python"],
                      extra_env={"WM_PROJECT_DIR": str(foam), "WM_PROJECT_VERSION": "v2306"})
    assert proc.returncode != 0
    assert "v2306" in proc.stderr and "needs v1912" in proc.stderr


def test_unknown_option_is_refused() -> None:
    proc = _run_setup(["--frobnicate"])
    assert proc.returncode == 2
    assert "unknown option '--frobnicate'" in proc.stderr
