"""vibroBed tests/stability: collect every scene's result; write the table when the suite is complete.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import pytest

from vibrobed.stability import scenes
from vibrobed.stability.table import write_table

_RESULTS: dict[tuple[str, str], scenes.Result] = {}


@pytest.fixture(scope="session")
def stability_results():
    """(scene, model) -> Result of every cell run in this session.

    When all cells of the table ran, the table is written to docs/reports/stability.md (+ .json).
    """
    yield _RESULTS
    if all(c in _RESULTS for c in scenes.cells()):
        write_table([_RESULTS[c] for c in scenes.cells()],
                    scenes.REPO / "docs" / "reports" / "stability.md",
                    "python -m pytest tests/stability (or bin/vibrobed-stability)", "reduced")
