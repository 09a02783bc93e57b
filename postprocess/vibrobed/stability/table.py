"""vibroBed stability suite: the table of results (docs/reports/stability*.md and .json).

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from ..provenance import oldest_commit, provenance_line
from .scenes import (ALPHA_EXCESS, ALPHA_UNDERSHOOT, DEM_SCENES, DT_FLOOR, FAILED, MASS_RTOL,
                     STOPPED, SURVIVED, TFM_SCENES, Result)


def write_table(results: list[Result], md: Path, command: str, size: str,
                missing: list[tuple[str, str]] = (), end_periods: float | None = None) -> None:
    """docs/reports/stability.md (+ .json next to it); ``missing`` cells are listed as not run."""
    md = Path(md)
    md.parent.mkdir(parents=True, exist_ok=True)
    data = {
        "command": command,
        "size": size,
        "end_periods": end_periods,
        "not_run": [list(c) for c in missing],
        "thresholds": {"alpha_excess": ALPHA_EXCESS, "alpha_undershoot": ALPHA_UNDERSHOOT,
                       "mass_rtol": MASS_RTOL, "dt_floor_fraction_of_maxDeltaT": DT_FLOOR},
        "scenes": {s.name: s.description for s in TFM_SCENES + DEM_SCENES},
        "results": [r.row() for r in results],
    }
    md.with_suffix(".json").write_text(json.dumps(data, indent=1, default=float) + "\n")
    counts = {k: sum(r.status == k for r in results) for k in (SURVIVED, STOPPED, FAILED)}

    def g(x: float, fmt: str) -> str:
        return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, fmt)

    lines = [
        "# Stability of vibroBed on stiff and extreme scenes",
        "",
        "<!-- vibroBed docs, written by vibrobed.stability (bin/vibrobed-stability or "
        "tests/stability; do not edit by hand). License: GPL-3.0-or-later -->",
        "",
        provenance_line(commit=oldest_commit([r.commit for r in results]) if results else None),
        "",
        f"Regenerate: `{command}`  (size: {size}; JSON: `{md.with_suffix('.json').name}`)",
        "",
        f"Checks (from each run's log, final fields and bedMonitor): no NaN/Inf; "
        f"−{ALPHA_UNDERSHOOT:g} ≤ α ≤ max(α_max, α_0) + {ALPHA_EXCESS:g} at every PIMPLE iteration; "
        f"solids mass (bedMonitor Ms) within {MASS_RTOL:g} relative of its first value "
        "(CFD-DEM: particles remaining + counted as lost = initial); min Δt ≥ "
        f"{DT_FLOOR:g} × maxDeltaT; endTime reached. Otherwise a stop must name its cause "
        "(FOAM FATAL / LIGGGHTS ERROR) to count as *stopped clearly*.",
        "",
        f"Totals: {counts[SURVIVED]} survived, {counts[STOPPED]} stopped clearly, "
        f"{counts[FAILED]} failed" + (f", {len(missing)} not run." if missing else "."),
        "",
        "| scene | model | status | steps | sim. time [s] | wall [s] | min Δt [s] | max α | min α "
        "| mass error | ranks | note |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| {r.scene} | {r.model} | **{r.status}** | {r.steps} | {g(r.sim_time, '.4g')} "
            f"| {g(r.wall_time, '.1f')} | {g(r.min_dt, '.3g')} | {g(r.max_alpha, '.4f')} "
            f"| {g(r.min_alpha, '.2g')} | {g(r.mass_error, '.2g')} | {r.ranks} "
            f"| {r.reason.replace('|', '/')} |")
    if missing:
        lines += ["", "Not run yet (the command resumes with them): "
                  + ", ".join(f"{s}/{m}" for s, m in missing) + "."]
    lines += ["", "## Scenes", ""]
    lines += [f"- `{s.name}`: {s.description}" for s in TFM_SCENES + DEM_SCENES]
    lines += ["", "For the CFD-DEM rows `max α` is 1 − min(ε) (the densest cell) and `min α` is "
              "1 − max(ε); the mass error is the particle-count error.", ""]
    md.write_text("\n".join(lines))
