"""vibroBed: the checkout and its OpenFOAM + vibroBed shell environment.

Used by the commands that run cases (bin/vibrobed-validate, bin/vibrobed-stability) and by the
tests.  The packages are installed editable from a checkout, so the checkout is found from this
file; ``VIBROBED_DIR`` (exported by etc/bashrc) names it explicitly.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import functools
import os
import subprocess
from pathlib import Path


class FoamEnvironmentError(RuntimeError):
    """etc/bashrc could not be sourced (no SDK, no OpenFOAM)."""


def repo_root() -> Path:
    """The vibroBed checkout: $VIBROBED_DIR if it holds etc/bashrc, else the one this file is in."""
    named = os.environ.get("VIBROBED_DIR")
    if named and (Path(named) / "etc" / "bashrc").is_file():
        return Path(named).resolve()
    return Path(__file__).resolve().parents[2]


@functools.lru_cache(maxsize=1)
def sourced_environment() -> dict[str, str]:
    """Environment of a bash shell that sourced etc/bashrc (computed once per process)."""
    proc = subprocess.run(
        ["bash", "-c", f". '{repo_root()}/etc/bashrc' >/dev/null && env -0"],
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
