"""The OpenFOAM + vibroBed shell environment, for tests and the benchmark commands.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import functools
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


class FoamEnvironmentError(RuntimeError):
    """etc/bashrc could not be sourced (no SDK, no OpenFOAM)."""


@functools.lru_cache(maxsize=1)
def sourced_environment() -> dict[str, str]:
    """Environment of a bash shell that sourced etc/bashrc (computed once per process)."""
    proc = subprocess.run(
        ["bash", "-c", f". '{REPO}/etc/bashrc' >/dev/null && env -0"],
        capture_output=True,
        check=False,
    )
    if proc.returncode != 0:
        raise FoamEnvironmentError(
            "sourcing etc/bashrc failed (run bin/vibrobed-setup first):\n"
            + proc.stderr.decode(errors="replace")
        )
    env: dict[str, str] = {}
    for item in proc.stdout.split(b"\0"):
        if b"=" in item:
            key, _, value = item.partition(b"=")
            env[key.decode()] = value.decode(errors="replace")
    return dict(env)
