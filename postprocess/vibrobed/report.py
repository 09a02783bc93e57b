"""vibroBed: writing summaries (JSON/CSV) and collecting them into a Markdown report.

An analysis folder holds ``summary.json`` (written by ``vibrobed analyse``);
``vibrobed report`` reads several of them and writes one Markdown table, with
links to the figures, so runs (e.g. a sweep or a model comparison) sit side
by side.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import csv
import json
import math
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from .errors import VibrobedError
from .readers import read_json

SUMMARY_NAME = "summary.json"


def prepare_output_dir(path: Path, overwrite: bool) -> Path:
    """Create an output folder; refuse one that already holds files unless ``overwrite``."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise VibrobedError(f"output {path} exists and is not a folder")
    if path.is_dir() and any(path.iterdir()) and not overwrite:
        raise VibrobedError(
            f"output folder {path} already holds results; pass --overwrite or choose another --output"
        )
    path.mkdir(parents=True, exist_ok=True)
    return path


def refuse_existing_file(path: Path, overwrite: bool) -> Path:
    path = Path(path)
    if path.exists() and not overwrite:
        raise VibrobedError(f"{path} exists; pass --overwrite or choose another output name")
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def _clean(value):
    """JSON cannot hold NaN: write null instead."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def write_json(path: Path, content: dict) -> Path:
    Path(path).write_text(json.dumps(_clean(content), indent=2) + "\n")
    return Path(path)


def write_csv(path: Path, rows: Sequence[dict], columns: Sequence[str] | None = None) -> Path:
    columns = list(columns or (rows[0].keys() if rows else []))
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if v is None else v) for k, v in row.items()})
    return Path(path)


def load_summary(path: Path) -> dict:
    path = Path(path)
    if path.is_dir():
        path = path / SUMMARY_NAME
    content = read_json(path, "analysis summary",
                        missing=f"no analysis summary at {path} (run 'vibrobed analyse' first)")
    content.setdefault("_path", str(path))
    return content


def _mean_sd(stat: dict | None, scale: float = 1.0, digits: int = 2) -> str:
    if not stat or stat.get("mean") is None:
        return "-"
    text = f"{stat['mean'] * scale:.{digits}f}"
    if stat.get("sd") is not None:
        text += f" ± {stat['sd'] * scale:.{digits}f}"
    return text


def markdown_report(summaries: Iterable[dict], output: Path, title: str = "vibroBed analysis") -> str:
    """One row per analysed run: structure (r), bubbles, spacings and Table-1 columns."""
    lines = [f"# {title}", "",
             "r: docs/physics.md §5 Pearson correlation, mean ± sd after spin-up; D_b, λ in mm; u_b in m/s; "
             "model columns (*) from docs/physics.md §4 with the measured D_b and h_1,c = λ_V − D_b.", "",
             "| run | r(2T) | r(T) | D_b | u_b | u_b* | λ_H | λ_V | bubbles/row | h_1,c | h_1,c* | f_r,c* Hz |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    figures = []
    out_dir = Path(output).resolve().parent
    for summary in summaries:
        name = Path(summary["_path"]).parent.name  # the analysis folder: unique per run
        r = summary.get("correlation", {}).get("r", {})
        b = summary.get("bubbles", {})
        t1 = summary.get("table1", {})

        def mm(key: str) -> str:
            return "-" if t1.get(key) is None else f"{1000 * t1[key]:.1f}"

        def plain(key: str) -> str:
            return "-" if t1.get(key) is None else f"{t1[key]:.2f}"

        lines.append(
            f"| {name} | {_mean_sd(r.get('2T'))} | {_mean_sd(r.get('1T'))} | {_mean_sd(b.get('D_b'), 1000, 1)} | "
            f"{_mean_sd(b.get('u_b'))} | {plain('u_b_star')} | "
            f"{_mean_sd(b.get('lambda_H'), 1000, 1)} | {_mean_sd(b.get('lambda_V'), 1000, 1)} | "
            f"{_mean_sd(b.get('bubbles_per_row'), 1, 1)} | {mm('h_1c')} | {mm('h_1c_star')} | "
            f"{plain('f_rc_star')} |"
        )
        sensitivity = summary.get("sensitivity", [])
        if sensitivity:
            lines_s = ", ".join(
                f"{s['gas_threshold']:g}: D_b {_mean_sd(s['D_b'], 1000, 1)} mm" for s in sensitivity
            )
            figures.append(f"- {name} threshold sensitivity: {lines_s}")
        for figure in summary.get("figures", []):
            figure_path = Path(summary["_path"]).parent / figure
            figures.append(f"- {name}: ![{figure}]({os.path.relpath(figure_path.resolve(), out_dir)})")
    if figures:
        lines += ["", "## Details", ""] + figures
    return "\n".join(lines) + "\n"
