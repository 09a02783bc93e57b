"""vibroBed tests/tutorials: run a tutorial for a few periods and check its solver finished.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest


def run_shortened(case: Path, run_foam, solver: str, periods: int, period: float) -> str:
    """``VIBROBED_END_PERIODS=<periods> ./Allrun``; the solver log must end cleanly at
    periods x period with no FOAM FATAL or NaN.  Returns the solver log."""
    run_foam(f"VIBROBED_END_PERIODS={periods} ./Allrun", cwd=case, log="log.Allrun",
             timeout=1800)
    log = (case / f"log.{solver}").read_text()
    assert "FOAM FATAL" not in log
    assert not re.search(r"\bnan\b", log, re.I), "NaN in the solver log"
    assert re.search(r"^End\s*$", log, re.M), "the solver did not finish"
    times = [float(t) for t in re.findall(r"^Time = (\S+)", log, re.M)]
    assert times[-1] == pytest.approx(periods * period, rel=1e-9)
    return log
