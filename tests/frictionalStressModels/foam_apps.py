"""Small helpers to run the frictional test application and read its CSV."""
from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]


def foam(cmd: list[str], cwd: Path, env: dict[str, str], timeout: float = 300) -> subprocess.CompletedProcess:
    """Run an OpenFOAM command; stdout and stderr together, never raises on failure."""
    return subprocess.run(cmd, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=timeout, check=False)


def foam_list(values) -> str:
    return "(" + " ".join(repr(float(v)) for v in values) + ")"


def read_csv(path: Path) -> dict[str, np.ndarray]:
    lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    header = lines[0].split(",")
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]], dtype=float)
    return {name: data[:, i] for i, name in enumerate(header)}


def read_metadata(path: Path) -> dict[str, str]:
    meta = {}
    for ln in Path(path).read_text().splitlines():
        if ln.startswith("#") and ":" in ln:
            key, _, value = ln[1:].partition(":")
            meta[key.strip()] = value.strip()
    return meta
