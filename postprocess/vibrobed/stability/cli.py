"""vibroBed: run the stability scenes for every frictional model and write the table.

  vibrobed-stability                           reduced scenes (8 x 16 cells, 2 ranks), table in
                                               docs/reports/stability.md
  vibrobed-stability --full                    benchmark: full 0.20 x 0.35 m bed (50 x 88 cells,
                                               cases/examples/vibratedBed.toml), 2 ranks, 2 periods,
                                               table in docs/reports/stability-full.md
  vibrobed-stability --full --scene reference --model GuoBoyce    one cell (added to the table)
  vibrobed-stability --scene liftoff --model GuoBoyce --keep run/stab   one cell, case kept

Resumable: the table (.md and .json) is rewritten after every cell, and a cell already in the
.json, run with the same size, ranks and run length, is not run again (--rerun runs it anyway).
Cells of the table not run yet are listed under it as "not run".  Scenes and checks:
vibrobed.stability.scenes, docs/reports/stability-suite.md.  Runs under nice -n 10, one case at
a time.  The reduced scenes are also the default tests (tests/stability/test_stability.py).

License: GPL-3.0-or-later
"""
from __future__ import annotations

import argparse
import json
import math
import shutil
import tempfile
from pathlib import Path

from . import scenes
from .table import write_table


def _previous(output: Path, size: str, ranks: int, end_periods: float | None
              ) -> dict[tuple[str, str], scenes.Result]:
    """Results of an earlier run of the same table (same size, ranks, run length)."""
    js = output.with_suffix(".json")
    if not js.is_file():
        return {}
    try:
        data = json.loads(js.read_text())
    except json.JSONDecodeError:
        return {}
    if data.get("size") != size or data.get("end_periods") != end_periods:
        return {}
    fields = scenes.Result.__dataclass_fields__
    out = {}
    for row in data.get("results", []):
        r = scenes.Result(**{k: (math.nan if v is None else v) for k, v in row.items()
                             if k in fields})
        if r.ranks == ranks:
            out[(r.scene, r.model)] = r
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="vibrobed-stability", description=__doc__.splitlines()[1])
    ap.add_argument("--size", choices=("reduced", "full"), default="reduced")
    ap.add_argument("--full", action="store_const", const="full", dest="size",
                    help="same as --size full (the benchmark table)")
    ap.add_argument("--scene", action="append", choices=sorted(scenes.ALL_SCENES),
                    help="only this scene (repeatable)")
    ap.add_argument("--model", action="append", choices=scenes.MODELS + ("DEM",),
                    help="only this frictional model (repeatable)")
    ap.add_argument("--ranks", type=int, default=scenes.DEFAULT_RANKS,
                    help=f"MPI ranks of every case (default {scenes.DEFAULT_RANKS})")
    ap.add_argument("--end-periods", type=float, default=None,
                    help="run length of the two-fluid scenes in periods (default: the scene's)")
    ap.add_argument("--keep", type=Path, default=None, help="keep the cases in this folder")
    ap.add_argument("--output", type=Path, default=None,
                    help="table (Markdown; .json beside it); default docs/reports/stability[-full].md")
    ap.add_argument("--rerun", action="store_true",
                    help="run the selected cells even if the table already holds them")
    args = ap.parse_args(argv)
    if args.ranks < 1:
        ap.error("--ranks must be >= 1")
    if args.end_periods is not None and args.end_periods <= 0:
        ap.error("--end-periods must be > 0")
    output = args.output or scenes.REPO / "docs" / "reports" / (
        "stability.md" if args.size == "reduced" else "stability-full.md")
    work = args.keep or Path(tempfile.mkdtemp(prefix="vibrobed-stability-"))
    work.mkdir(parents=True, exist_ok=True)
    done = _previous(output, args.size, args.ranks, args.end_periods)
    todo = [(s, m) for s, m in scenes.cells()
            if (not args.scene or s in args.scene) and (not args.model or m in args.model)]
    cmd = "bin/vibrobed-stability" + (" --full" if args.size == "full" else "")
    if args.ranks != scenes.DEFAULT_RANKS:
        cmd += f" --ranks {args.ranks}"
    if args.end_periods is not None:
        cmd += f" --end-periods {args.end_periods:g}"

    def table() -> None:
        order = [c for c in scenes.cells() if c in done]
        missing = [c for c in scenes.cells() if c not in done]
        write_table([done[c] for c in order], output, cmd, args.size,
                           missing=missing, end_periods=args.end_periods)

    failed = False
    for i, (scene, model) in enumerate(todo, 1):
        if (scene, model) in done and not args.rerun:
            r = done[(scene, model)]
            print(f"[{i}/{len(todo)}] {scene} {model}: {r.status} (from {output.with_suffix('.json').name}; "
                  "--rerun runs it again)", flush=True)
        else:
            r = scenes.run_scene(scene, model, work, args.size, args.ranks, args.end_periods)
            done[(scene, model)] = r
            table()
            print(f"[{i}/{len(todo)}] {scene} {model}: {r.status} in {r.wall_time:.1f} s, "
                  f"{r.steps} steps, min dt {r.min_dt:.3g}, max alpha {r.max_alpha:.4f}, "
                  f"mass error {r.mass_error:.2g} {r.reason}", flush=True)
        failed |= r.status == scenes.FAILED
    table()
    print(f"table: {output}")
    if args.keep is None:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0
