"""vibroBed validation report writer: turns runs.json of ``vibrobed.validation.driver`` into
docs/reports/validation.md, validation.json, error-vs-runtime.md and their figures.

r, D_b, u_b, lambda_H, lambda_V come from each run's ``vibrobed analyse`` summary.json and the
model values from ``vibrobed theory``; nothing here recomputes them.  ``select`` picks the runs
of each section once; each ``section_*`` function writes one section's lines.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import json
import math
import os
import platform
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..foamenv import repo_root
from ..provenance import (WRITER_PATHS, code_changed_since, effective_commit, oldest_commit,
                          regenerated_commit,
                          out_of_date_banner, provenance_line)
from ..structuremap import MIN_BUBBLES_PER_ROW, MIN_CONTRAST
from ..theory import PAPER_TABLE1

REPO = repo_root()

# Paper Table 1, row 2 (glass 212-300 um, closest to the simulated 238 um), lambda_V and the
# structured r(2T) band of Fig. 3 (read from the figure).
_ROW2 = PAPER_TABLE1[1]
EXPERIMENT = {"D_b": _ROW2["D_b"] / 1000, "D_b_sd": _ROW2["D_b_sd"] / 1000, "u_b": _ROW2["u_b"],
              "u_b_sd": _ROW2["u_b_sd"], "lambda_V": 0.062, "h_1c": _ROW2["h_1c"] / 1000,
              "r2T": 0.7, "r2T_band": (0.6, 0.8)}
PAPER_FIG6 = {"SchaefferAlphaMax": "no alternating rows at any tried condition",
              "SrivastavaSundaresan": "rows only at U/Umf = 1.25, bubble size and spacing off",
              "GuoBoyce": "rows, D_b and spacing near the experiment (U/Umf = 1.37)"}
# structure criterion (r(2T) alone is not proof: docs/physics.md, structure measure), the one
# the structure map uses: r(2T) - r(T) at least ROWS_DR and ROWS_PER_ROW bubbles per row
ROWS_DR = MIN_CONTRAST
ROWS_PER_ROW = MIN_BUBBLES_PER_ROW
ERROR_KEYS = ("D_b", "u_b", "lambda_V", "r2T")
# the remaining targets of the paper's numbers: vibrated r(2T) at least FIG4B_RATIO x free
# (Fig. 4B), lambda_V within LAMBDA_V_TOL of 62 mm, the r(2T) peak within PEAK_TOL_HZ of 5 Hz
FIG4B_RATIO = 5.0
LAMBDA_V_TOL = 0.20
PEAK_TOL_HZ = 1.0


# ----------------------------------------------------------------------------- metrics
def metrics(summary: dict | None) -> dict[str, float | None]:
    """The scalars the report uses, read from a vibrobed analyse summary.json (SI)."""
    keys = ("r2T", "r2T_sd", "r1T", "r1T_sd", "D_b", "D_b_sd", "D_b_n", "u_b", "u_b_sd",
            "u_b_n", "lambda_H", "lambda_H_sd", "lambda_V", "lambda_V_sd", "lambda_V_n",
            "per_row", "per_row_sd", "per_frame", "tracks", "sloshing")
    m: dict[str, float | None] = {k: None for k in keys}
    if not summary:
        return m
    r = summary.get("correlation", {}).get("r", {})
    for lag, k in (("2T", "r2T"), ("1T", "r1T")):
        m[k] = r.get(lag, {}).get("mean")
        m[k + "_sd"] = r.get(lag, {}).get("sd")
    b = summary.get("bubbles", {})
    for src, k in (("D_b", "D_b"), ("u_b", "u_b"), ("lambda_H", "lambda_H"),
                   ("lambda_V", "lambda_V"), ("bubbles_per_row", "per_row")):
        d = b.get(src, {})
        m[k] = d.get("mean")
        m[k + "_sd"] = d.get("sd")
        if k + "_n" in m:
            m[k + "_n"] = d.get("count")
    m["per_frame"] = b.get("bubbles_per_frame", {}).get("mean")
    m["sloshing"] = (summary.get("sloshing") or {}).get("detected")
    for sens in summary.get("sensitivity", []) or []:       # D_b, bubbles/row at other thresholds
        thr = sens.get("gas_threshold")
        if thr is not None:
            m[f"D_b_at_{thr:g}"] = (sens.get("D_b") or {}).get("mean")
            m[f"per_row_at_{thr:g}"] = (sens.get("bubbles_per_row") or {}).get("mean")
            m.setdefault("per_row_by_threshold", {})[thr] = m[f"per_row_at_{thr:g}"]
    m["threshold"] = b.get("gas_threshold")
    m["tracks"] = b.get("tracks")
    # the same spacing read off the mean autocorrelation map, which needs no row grouping
    m["lambda_V_map"] = (summary.get("pattern") or {}).get("lambda_v")
    # and from the rows' passage, which needs no frame holding two rows
    passage = summary.get("row_passage") or {}
    m["lambda_V_passage"] = passage.get("lambda_v")
    m["passage_period_T"] = passage.get("period_over_T") if m["lambda_V_passage"] is not None else None
    return m


def _lambda_v_cell(m: dict) -> str:
    """lambda_V of the rows in one frame, with that of the autocorrelation map and of the rows' passage."""
    return (f"{_f(m['lambda_V'], 1e3, 1)} ({_f(m.get('lambda_V_map'), 1e3, 0)} / "
            f"{_f(m.get('lambda_V_passage'), 1e3, 0)})")


def verdict(m: dict) -> str:
    """rows / no rows (criterion ROWS_DR, ROWS_PER_ROW; never rows when the surface sloshes) or no bubbles."""
    if m["per_frame"] is None or m["r2T"] is None:
        return "n/a"
    if m["per_frame"] < 0.5 or m["D_b"] is None:
        return "no bubbles"
    if m.get("sloshing"):
        return "no rows (sloshing)"  # the f/2 contrast is the rocking surface's, not a lattice's
    dr = m["r2T"] - (m["r1T"] or 0.0)
    if dr >= ROWS_DR and (m["per_row"] or 0.0) >= ROWS_PER_ROW:
        return "rows"
    return "no rows"


def error_metrics(m: dict) -> dict:
    """The metrics the error terms compare: lambda_V is the rows' passage spacing where the
    analysis finds one (the rows' spacing; one frame's row step reads a row and the void trailing
    it as two rows), else the step between the rows of one frame."""
    if m.get("lambda_V_passage") is None:
        return m
    return {**m, "lambda_V": m["lambda_V_passage"]}


def rel_err(x: float | None, ref: float | None) -> float:
    """|x - ref| / |ref|; a missing simulated value counts as 100 %."""
    if ref is None or ref == 0:
        return float("nan")
    if x is None:
        return 1.0
    return abs(x - ref) / abs(ref)


def error_vs(m: dict, ref: dict, keys=ERROR_KEYS) -> tuple[float, dict[str, float]]:
    parts = {k: rel_err(m.get(k), ref.get(k)) for k in keys}
    vals = [v for v in parts.values() if not math.isnan(v)]
    return (sum(vals) / len(vals) if vals else float("nan")), parts


# ----------------------------------------------------------------------------- helpers
def _f(x, scale=1.0, nd=2, sd=None):
    if x is None:
        return "-"
    s = f"{x * scale:.{nd}f}"
    if sd is not None:
        s += f" ± {sd * scale:.{nd}f}"
    return s


def _cmd(cmd: list[str]) -> str:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, cwd=REPO,
                              timeout=120).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return ""


def machine() -> dict:
    cpu = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"nproc": os.cpu_count(), "cpu_model": cpu, "platform": platform.platform(),
            "load_average": list(os.getloadavg()),
            "commit": _cmd(["git", "rev-parse", "HEAD"]),
            "dirty_files": len([x for x in _cmd(["git", "status", "--porcelain"]).splitlines() if x]),
            "date": time.strftime("%Y-%m-%d %H:%M:%S %Z")}


def theory() -> dict:
    """vibrobed theory: Table 1 reproduction and the model values at D_b = 20 mm."""
    t0 = time.time()
    table = _cmd(["vibrobed", "theory", "--table1"])
    t1 = time.time()
    raw = _cmd(["vibrobed", "theory", "--Db", str(EXPERIMENT["D_b"]), "--h1c",
                str(EXPERIMENT["h_1c"]), "--h", "0.1", "--json", "-"])
    wall = time.time() - t1
    try:                              # the text summary comes first, then the JSON object
        vals = json.loads(raw[raw.index("\n{") + 1:] if not raw.startswith("{") else raw)
    except (ValueError, json.JSONDecodeError):
        vals = {}
    return {"table1_text": table, "table1_wall_s": round(t1 - t0, 2), "values": vals,
            "wall_s": round(wall, 2)}


def _fine(r: dict) -> str:
    if r["cell_mm"] == r["finest_cell_mm"]:
        return "ref"
    return f"{r['err_fine'] * 100:.2f} %"


def _stop_reason(case: str) -> str:
    """First line of the solver's FOAM FATAL ERROR, or that none was written."""
    logs = sorted(Path(case).glob("log.vibratedTwoPhaseEulerFoam")) if case else []
    if not logs:
        return "no solver log"
    text = logs[0].read_text(errors="replace")
    if "FOAM FATAL" not in text:
        return "no FOAM FATAL ERROR in the log"
    body = text.split("FOAM FATAL", 1)[1].split("\n", 2)
    line = body[1].strip() if len(body) > 1 else ""
    return line.replace("|", "/")[:220]


def _operating_point_text(op: dict) -> str:
    """How the paper's U/Umf maps onto the model's (scenes.toml [operating_point])."""
    if op.get("U") and op.get("measured_Umf"):
        u, umf = float(op["U"]), float(op["measured_Umf"])
        u_ss = u * op["U_Umf_ss"] / op["U_Umf"]
        text = (f"Gas flow: the paper's structured condition U/Umf = {op['paper_U_Umf']:g} is run "
                f"at U = {u:.3f} m/s = {u / umf:.2f} × the Umf measured in the solver "
                f"({umf:g} m/s, `vibrobed-case umf`); Srivastava–Sundaresan's U/Umf = "
                f"{op['paper_U_Umf_ss']:g} at {u_ss:.3f} m/s. Run labels give U/Umf over the "
                f"Ergun Umf at voidage 1 − α_init ({u / op['U_Umf']:.4f} m/s), the way the runs "
                "state the velocity.")
    else:
        umf = op["Umf"]
        src = (f"Umf = {umf:g} m/s (measured in the solver)" if isinstance(umf, (int, float))
               else f"Umf from the {umf} correlation")
        text = (f"Gas flow: {src}; the paper's structured condition U/Umf = {op['paper_U_Umf']:g} "
                f"is run at U/Umf = {op['U_Umf']:g}, Srivastava–Sundaresan's U/Umf = "
                f"{op['paper_U_Umf_ss']:g} at {op['U_Umf_ss']:g}")
        if isinstance(umf, (int, float)):
            text += (f" (U = {op['U_Umf'] * umf:.4f} and {op['U_Umf_ss'] * umf:.4f} m/s)")
        if op.get("Umf_ss"):
            text += (f"; Srivastava–Sundaresan also at {op['U_Umf_ss']:g} × the Umf measured for its "
                     f"own bed, {op['Umf_ss']:g} m/s (U = {op['U_Umf_ss'] * op['Umf_ss']:.4f} m/s)")
        text += "."
    if op.get("note"):
        text += " " + op["note"].strip()
    return text


def run_label(r: dict) -> str:
    extra = "" if r.get("application", "vibratedTwoPhaseEulerFoam") == "vibratedTwoPhaseEulerFoam" \
        else f" ({r['application']})"
    if r.get("amplitude") == 0.0 and r.get("kind") == "tfm":
        extra += " no vibration"
    elif r.get("frequency", 5.0) != 5.0:
        extra += f" {r['frequency']:g} Hz"
    if OWN_UMF_SCENE in r.get("scenes", []):
        extra += f" of its own U_mf ({float(r['overrides']['flow.Umf']):g} m/s)"
    return f"{r['model']} {r['cell_mm']:g} mm U/Umf {r['U_Umf']:g}{extra}{reused_mark(r)}"


#: the scene of a model run over the U_mf measured for that model's own bed
OWN_UMF_SCENE = "ss_own"


#: marks a run whose record comes from an earlier report (``vibrobed-validate --reuse``)
REUSED_MARK = " †"


def reused_mark(r: dict) -> str:
    return REUSED_MARK if r.get("reused_from") else ""


def reused_banner(runs: list[dict]) -> list[str]:
    """The out-of-date banner of a report holding earlier records whose solver, cases or analysis
    changed after they ran: it names their rows (the report's marker carries their commit)."""
    old = [r for r in runs if r.get("reused_from") and r.get("commit")]
    if not old:
        return []
    commit = oldest_commit([r["commit"] for r in old])
    try:
        changed = [f for f in code_changed_since(commit) if not f.startswith(WRITER_PATHS)]
    except ValueError:                       # the commit is not in this checkout
        changed = ["(the commit is not in this checkout)"]
    if not changed:
        return []
    labels = ", ".join(run_label(r).replace(REUSED_MARK, "") for r in old)
    reason = (f"the rows marked † ({labels}) are records of runs made and analysed at {commit[:7]}, "
              f"not rerun for this report, and {len(changed)} files of the solver, cases or analysis "
              f"changed since (e.g. {', '.join(changed[:3])}).")
    return [out_of_date_banner(commit, "the numbers and snapshot strips of the rows marked †", reason), ""]


def reused_note(runs: list[dict]) -> list[str]:
    """The line that says which rows were not rerun for this report, and where they come from."""
    old = [r for r in runs if r.get("reused_from")]
    if not old:
        return []
    commits = sorted({(r.get("commit") or "unknown")[:7] for r in old})
    return [f"†: not rerun for this report; the record of the same case (same settings) is taken "
            f"from {old[0]['reused_from']} (`--reuse`), as run and analysed at commit "
            f"{', '.join(commits)}, with that commit's analysis.", ""]


# ----------------------------------------------------------------------------- figures
def _sweep(pts: list[dict]) -> dict:
    valid = [(r["frequency"], r["m"]["r2T"]) for r in pts if r["m"]["r2T"] is not None]
    peak = max(valid, key=lambda t: t[1]) if valid else (None, None)
    return {"cell_mm": pts[0]["cell_mm"], "frequencies": [r["frequency"] for r in pts],
            "r2T": [r["m"]["r2T"] for r in pts], "r1T": [r["m"]["r1T"] for r in pts],
            "verdicts": [r["verdict"] for r in pts],
            "peak_frequency": peak[0], "peak_r2T": peak[1]}


def fig_frequency(runs: list[dict], th: dict, path: Path, primary_cell: float,
                  u_umf: float = 1.37) -> dict | None:
    """r(2T), r(T) against f, one series per cell size; the primary sweep is the finest."""
    pts = list(runs)
    if not pts:
        return None
    cells = sorted({r["cell_mm"] for r in pts})
    sweeps = {c: _sweep(sorted((r for r in pts if r["cell_mm"] == c),
                               key=lambda r: r["frequency"])) for c in cells}
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for n, c in enumerate(cells):
        sw = sweeps[c]
        rs = sorted((r for r in pts if r["cell_mm"] == c), key=lambda r: r["frequency"])
        col = f"C{n}"
        for key, lab, mk in (("r2T", "r(2T)", "o-"), ("r1T", "r(T)", "s--")):
            y = [r["m"][key] if r["m"][key] is not None else math.nan for r in rs]
            e = [r["m"][key + "_sd"] or 0.0 for r in rs]
            ax.errorbar(sw["frequencies"], y, yerr=e, fmt=mk, color=col, capsize=3,
                        label=f"{lab}, {c:g} mm")
    ax.axvline(5.0, color="k", lw=0.8, ls=":", label="paper optimum 5 Hz")
    frs = th.get("values", {}).get("f_r_star_bed")
    frc = th.get("values", {}).get("f_rc_star")
    if frs:
        ax.axvline(frs, color="tab:red", lw=0.8, ls="-.", label=f"f_r* Eq. 1 (h0) {frs:.2f} Hz")
    if frc:
        ax.axvline(frc, color="tab:green", lw=0.8, ls="-.", label=f"f_r,c* Eq. 2 {frc:.2f} Hz")
    ax.set_xlabel("vibration frequency f [Hz]")
    ax.set_ylabel("correlation coefficient")
    ax.set_title(f"frequency sweep (GuoBoyce, A = 4.5 mm, U/Umf {u_umf:g})")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    main = sweeps.get(primary_cell) or sweeps[cells[0]]
    out = dict(main)
    out.update({"f_r_star_bed": frs, "f_rc_star": frc,
                "other_cells": {f"{c:g}": sw for c, sw in sweeps.items() if sw is not main}})
    return out


def flow_points(sel: "Selection") -> list[dict]:
    """The gas-flow window's finished runs and the main Guo-Boyce run, by U/Umf (none: [])."""
    points = [r for r in sel.runs if "flow" in r["scenes"]]
    if not points:
        return []
    rows = [r for r in points if r["done"]]
    main = sel.find("GuoBoyce", points[0]["cell_mm"])
    if main is not None and main not in rows:
        rows.append(main)
    return sorted(rows, key=lambda r: r["U_Umf"])


def fig_flow(rows: list[dict], path: Path, u_main: float = 1.37) -> None:
    """r(2T), r(T) and D_b (two gas fractions) against U/Umf; the runs with rows filled, the
    report's main U/Umf dotted."""
    u = [r["U_Umf"] for r in rows]
    rows_at = [r["verdict"] == "rows" for r in rows]
    fig, (ax_r, ax_d) = plt.subplots(1, 2, figsize=(10, 3.8))

    def series(ax, y, fmt, colour, label):
        y = [math.nan if v is None else v for v in y]
        ax.plot(u, y, fmt, color=colour, label=label, mfc="none")
        filled = [(x, v) for x, v, ok in zip(u, y, rows_at) if ok]
        if filled:
            ax.plot(*zip(*filled), fmt[0], color=colour)

    series(ax_r, [r["m"]["r2T"] for r in rows], "o-", "C0", "r(2T)")
    series(ax_r, [r["m"]["r1T"] for r in rows], "s--", "C1", "r(T)")
    ax_r.set_ylabel("correlation coefficient (bed window)")
    ax_r.set_title("structure (filled: rows by the criterion)", fontsize=9)
    series(ax_d, [1e3 * v if v else None for v in (r["m"].get("D_b_at_0.8") for r in rows)],
           "o-", "C2", "D_b, gas fraction 0.8")
    series(ax_d, [1e3 * v if v else None for v in (r["m"].get("D_b_at_0.7") for r in rows)],
           "s--", "C3", "D_b, gas fraction 0.7")
    d, sd = 1e3 * EXPERIMENT["D_b"], 1e3 * EXPERIMENT["D_b_sd"]
    ax_d.axhspan(d - sd, d + sd, color="0.85", label=f"experiment {d:.0f} ± {sd:.0f} mm")
    ax_d.set_ylabel("bubble diameter D_b [mm]")
    ax_d.set_title("bubble size", fontsize=9)
    for ax in (ax_r, ax_d):
        ax.axvline(u_main, color="k", lw=0.8, ls=":")
        ax.set_xlabel(f"U/Umf (dotted: the main runs' {u_main:g})")
        ax.legend(fontsize=7)
    fig.suptitle(f"gas-flow window (GuoBoyce, {rows[0]['cell_mm']:g} mm, 5 Hz, 4.5 mm)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_fig4b(pairs: list[tuple[dict, dict]], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(6, 3.8))
    labels, r2, r1 = [], [], []
    for free, vib in pairs:
        for lab, r in (("free", free), ("vibrated", vib)):
            labels.append(f"{lab}\n{r['cell_mm']:g} mm")
            r2.append(r["m"]["r2T"] or 0.0)
            r1.append(r["m"]["r1T"] or 0.0)
    x = range(len(labels))
    ax.bar([i - 0.2 for i in x], r2, 0.4, label="r(2T)")
    ax.bar([i + 0.2 for i in x], r1, 0.4, label="r(T)")
    ax.set_xticks(list(x), labels, fontsize=8)
    ax.set_ylabel("correlation coefficient")
    ax.set_title("free bubbling vs vibration 5 Hz, 4.5 mm (paper Fig. 4B)")
    ax.set_ylim(min(0.0, *r2, *r1), 1.2)
    ax.legend(fontsize=8, loc="upper center", ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_models(rows: list[dict], path: Path) -> None:
    keys = (("D_b", "D_b / 20 mm", EXPERIMENT["D_b"]), ("u_b", "u_b / 0.31 m/s", EXPERIMENT["u_b"]),
            ("lambda_V", "λ_V / 62 mm", EXPERIMENT["lambda_V"]), ("r2T", "r(2T) / 0.7", 0.7))
    fig, ax = plt.subplots(figsize=(7, 3.8))
    w = 0.8 / max(1, len(rows))
    for j, r in enumerate(rows):
        vals = [(r["m"][k] / ref) if r["m"][k] is not None else 0.0 for k, _, ref in keys]
        ax.bar([i + (j - (len(rows) - 1) / 2) * w for i in range(len(keys))], vals, w,
               label=f"{r['model']} U/Umf {r['U_Umf']:g}")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(range(len(keys)), [lab for _, lab, _ in keys])
    ax.set_ylabel("simulation / experiment (0 = not found)")
    ax.set_title(f"Frictional models at {rows[0]['cell_mm']:g} mm vs Table 1 row 2" if rows else "")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_error(ladder: list[dict], th_pt: dict | None, dem: dict | None, path: Path) -> None:
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    for model in sorted({r["model"] for r in ladder}):
        rs = sorted((r for r in ladder if r["model"] == model and r["clock_s"]),
                    key=lambda r: r["clock_s"])
        if not rs:
            continue
        t = [r["clock_s"] for r in rs]
        axs[0].loglog(t, [max(r["err_exp"], 1e-3) for r in rs], "o-", label=model)
        for r in rs:
            axs[0].annotate(f"{r['cell_mm']:g}", (r["clock_s"], max(r["err_exp"], 1e-3)),
                            fontsize=7, xytext=(3, 3), textcoords="offset points")
        rf = [r for r in rs if r.get("err_fine") is not None and r["err_fine"] > 0]
        if rf:
            axs[1].loglog([r["clock_s"] for r in rf], [r["err_fine"] for r in rf], "o-",
                          label=model)
            for r in rf:
                axs[1].annotate(f"{r['cell_mm']:g}", (r["clock_s"], r["err_fine"]), fontsize=7,
                                xytext=(3, 3), textcoords="offset points")
    if th_pt:
        axs[0].loglog([th_pt["wall_s"]], [th_pt["err_exp"]], "k*", ms=12,
                      label="analytical model (Eqs. 4-6)")
    if dem and dem.get("clock_s"):
        axs[0].loglog([dem["clock_s"]], [max(dem["err_exp"], 1e-3)], "rD", ms=8,
                      label="CFD-DEM reduced tutorial")
    axs[0].set_xlabel("solver wall-clock time [s] (shared 2-core machine)")
    axs[0].set_ylabel("mean relative error vs experiment")
    axs[0].set_title("error vs experiment (D_b, u_b, λ_V, r(2T))")
    axs[1].set_xlabel("solver wall-clock time [s]")
    axs[1].set_ylabel("mean relative difference vs finest run")
    axs[1].set_title("difference vs the finest run of the model")
    times = [r["clock_s"] for r in ladder if r.get("clock_s")]
    times += [th_pt["wall_s"]] if th_pt else []
    times += [dem["clock_s"]] if dem and dem.get("clock_s") else []
    for a in axs:
        if times:
            a.set_xlim(min(times) / 2, max(times) * 2)
        a.grid(True, which="both", alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------- report
# ----------------------------------------------------------------------------- selection
@dataclass
class Selection:
    """The runs each section of the report uses, chosen once from runs.json."""
    runs: list[dict]
    done: list[dict]
    ladder: list[dict]
    model_rows: list[dict]
    fig_rows: list[dict]
    pairs: list[tuple[dict, dict]]
    freq_runs: list[dict]
    expl: list[dict]
    dem: dict | None
    u_main: float
    u_ss: float

    def find(self, model: str, cell: float, U: float | None = None, f: float = 5.0,
             A: float = 4.5e-3, own_umf: bool = False) -> dict | None:
        """The finished implicit-grad(P_f) two-fluid run of a model, cell, U/Umf, f and A; over
        the profile's U_mf, or with ``own_umf`` over the model's own (scene OWN_UMF_SCENE)."""
        U = self.u_main if U is None else U
        for r in self.done:
            if (r["kind"] == "tfm" and r["model"] == model and r["cell_mm"] == cell
                    and (OWN_UMF_SCENE in r["scenes"]) == own_umf
                    and r["overrides"].get("friction.pressure_gradient", "implicit") == "implicit"
                    and abs(r["U_Umf"] - U) < 1e-9 and abs(r["frequency"] - f) < 1e-9
                    and abs(r["amplitude"] - A) < 1e-9):
                return r
        return None

    @property
    def free(self) -> dict | None:
        return self.pairs[0][0] if self.pairs else None      # the finest pair

    @property
    def vib(self) -> dict | None:
        return self.pairs[0][1] if self.pairs else None


def _score(runs: list[dict]) -> None:
    """Metrics, verdict and error against the experiment of every run (in place)."""
    for r in runs:
        if r.get("reused_from") and r.get("m"):
            r["m"] = dict(r["m"])                # the earlier report's own analysis
        else:
            r["m"] = metrics(r.get("summary"))
        r["verdict"] = verdict(r["m"])
        r["err_exp"], r["err_exp_parts"] = error_vs(error_metrics(r["m"]), EXPERIMENT)
        r["sim_per_clock"] = (r["clock_s"] / r["sim_time_s"]
                              if r.get("clock_s") and r.get("sim_time_s") else None)


def _score_ladder(ladder: list[dict]) -> None:
    """Error of each ladder run against its model's finest run (in place)."""
    for model in {r["model"] for r in ladder}:
        rs = [r for r in ladder if r["model"] == model]
        finest = min(rs, key=lambda r: r["cell_mm"])
        for r in rs:
            r["finest_cell_mm"] = finest["cell_mm"]
            r["err_fine"], r["err_fine_parts"] = error_vs(error_metrics(r["m"]), error_metrics(finest["m"]))


def select(runs: list[dict], ps: dict, op: dict) -> Selection:
    """Score the runs and pick those of each section."""
    _score(runs)
    done = [r for r in runs if r["done"]]
    ladder = [r for r in done if "ladder" in r["scenes"] or "fine" in r["scenes"]]
    _score_ladder(ladder)
    sel = Selection(runs, done, ladder, [], [], [], [], [r for r in runs if "explicit" in r["scenes"]],
                    next((r for r in done if r["kind"] == "dem"), None), op["U_Umf"], op["U_Umf_ss"])
    # the frictional-model table: every model at the ladder's finest cell and each finer extra cell
    table_cells = sorted({min(ps["cell_sizes"]), *ps.get("extra_cells", [])}, reverse=True)
    specs = (("SchaefferAlphaMax", sel.u_main, False), ("SrivastavaSundaresan", sel.u_ss, False),
             ("SrivastavaSundaresan", sel.u_ss, True), ("SrivastavaSundaresan", sel.u_main, False),
             ("GuoBoyce", sel.u_main, False))
    sel.model_rows = [x for c in table_cells for x in (sel.find(mo, c, U=u, own_umf=own) for mo, u, own in specs)
                      if x]
    if not sel.model_rows:          # nothing at the finest sizes yet: the finest that finished
        for mo, u, own in specs:
            x = next((sel.find(mo, c, U=u, own_umf=own) for c in sorted(ps["cell_sizes"])
                      if sel.find(mo, c, U=u, own_umf=own)), None)
            if x:
                sel.model_rows.append(x)
    common = [c for c in sorted(table_cells)
              if all(sel.find(mo, c) for mo, u, own in specs if u == sel.u_main and not own)]
    fig_cell = common[0] if common else (sel.model_rows[0]["cell_mm"] if sel.model_rows else None)
    sel.fig_rows = [r for r in sel.model_rows if r["cell_mm"] == fig_cell]
    for c in sorted({r["cell_mm"] for r in done if "free" in r["scenes"]}):
        fr, vb = sel.find("GuoBoyce", c, A=0.0), sel.find("GuoBoyce", c)
        if fr and vb:
            sel.pairs.append((fr, vb))
    # the sweep: its own runs plus the 5 Hz GuoBoyce run (ladder / fine) at the same cell sizes
    sel.freq_runs = [r for r in done if "frequency" in r["scenes"]]
    for c in sorted({r["cell_mm"] for r in sel.freq_runs}):
        five = sel.find("GuoBoyce", c)
        if five and five not in sel.freq_runs:
            sel.freq_runs.append(five)
    return sel


def theory_point(th: dict) -> dict | None:
    """The analytical model as a point: Eq. 4 u_b* and lambda_V* = h_1c* + D_b at D_b = 20 mm."""
    tv = th.get("values", {})
    if not tv.get("u_b_star"):
        return None
    e_u = rel_err(tv["u_b_star"], EXPERIMENT["u_b"])
    e_l = rel_err(tv.get("lambda_V_star"), EXPERIMENT["lambda_V"])
    return {"wall_s": max(th["wall_s"], 0.01), "err_exp": (e_u + e_l) / 2,
            "parts": {"u_b": e_u, "lambda_V": e_l}}


def _copy_figure(r: dict, figdir: Path, figure: str = "snapshots.png", key: str = "snapshot_figure") -> str | None:
    """Copy a figure of a run's analysis (snapshots.png by default) into the report's figures;
    its relative path (for a reused record, its earlier figure ``r[key]`` if the report folder
    still holds it)."""
    if "analysis_dir" not in r:
        earlier = r.get(key)
        return earlier if earlier and (figdir.parent / earlier).is_file() else None
    source = Path(r["analysis_dir"]) / figure
    if not source.is_file():
        return None
    tag = r["name"].replace(".", "p")
    target = f"{Path(figure).stem}-{tag}.png"
    shutil.copy(source, figdir / target)
    return f"figures/{target}"


def has_mesh_ladder(ps: dict) -> bool:
    """Error against run time needs a ladder of meshes; a one-mesh profile (slab) has none."""
    return len(ps["cell_sizes"]) >= 2


def draw_figures(sel: Selection, th: dict, th_pt: dict | None, ps: dict,
                 figdir: Path) -> tuple[dict[str, str], dict | None]:
    """Every figure of both reports; the figures' relative paths and the frequency sweep."""
    figs: dict[str, str] = {}
    if sel.fig_rows:
        fig_models(sel.fig_rows, figdir / "validation-models.png")
        figs["models"] = "figures/validation-models.png"
    if sel.pairs:
        fig_fig4b(sel.pairs, figdir / "validation-fig4b.png")
        figs["fig4b"] = "figures/validation-fig4b.png"
    fcell = ps.get("frequency_cell", ps["reference_cell"])
    freq = fig_frequency(sel.freq_runs, th, figdir / "validation-frequency.png", fcell, sel.u_main)
    if freq:
        figs["frequency"] = "figures/validation-frequency.png"
    flow = flow_points(sel)
    if len(flow) >= 2:
        fig_flow(flow, figdir / "validation-flow.png", sel.u_main)
        figs["flow"] = "figures/validation-flow.png"
    for r in sel.model_rows + [x for x in (sel.free, sel.dem) if x]:
        rel = _copy_figure(r, figdir)
        if rel:
            r["snapshot_figure"] = rel
    for r in sel.model_rows:
        if "analysis_dir" in r and ((r.get("summary") or {}).get("row_passage") or {}).get("band") is None:
            continue                   # no void in any frame: an empty picture
        rel = _copy_figure(r, figdir, "row_passage.png", "passage_figure")
        if rel:
            r["passage_figure"] = rel
    if sel.ladder and has_mesh_ladder(ps):
        fig_error(sel.ladder, th_pt, sel.dem, figdir / "error-vs-runtime.png")
        figs["error"] = "figures/error-vs-runtime.png"
    return figs, freq


# ----------------------------------------------------------------------------- validation.md
def _dr(m: dict) -> float | None:
    """r(2T) - r(T), None when either is missing."""
    return (m["r2T"] - m["r1T"]) if (m["r2T"] is not None and m["r1T"] is not None) else None


#: code the validation runs' numbers do not depend on (the stability suite's scenes and runner)
NOT_VALIDATION_PATHS = ("postprocess/vibrobed/stability/",)


def runs_commit(runs: list[dict]) -> str:
    """The oldest commit the finished runs stand for ("unknown" if one did not record it): each
    run's own commit, or that of its later analysis when only the analysis changed since, or the
    commit at which its case was written again identically when only the generator changed."""
    return oldest_commit([regenerated_commit(effective_commit(r.get("commit"), r.get("analysis")),
                                             r.get("regenerates_at"),
                                             unrelated=NOT_VALIDATION_PATHS)
                          for r in runs if r["done"]])


def section_header(prof: str, ps: dict, op: dict, mach: dict, cmd: str, commit: str) -> list[str]:
    return ["<!-- vibroBed validation report, generated by bin/vibrobed-validate "
            "(vibrobed.validation.report). License: GPL-3.0-or-later -->",
            provenance_line(commit=commit),
            "# Validation against the paper (PNAS 2021)", "",
            f"**Profile: `{prof}`** — ladder cell sizes {', '.join(f'{c:g}' for c in ps['cell_sizes'])} mm"
            + (f" + {', '.join(f'{c:g}' for c in ps.get('extra_cells', []))} mm (scene `fine`)"
               if ps.get("extra_cells") else "") + ", "
            f"{ps['end_periods']:g} periods simulated ({ps['end_periods'] / 5:g} s at 5 Hz), "
            f"first {ps['spin_up_periods']:g} periods not correlated; "
            f"{ps.get('bed_text', '2D bed 0.20 × 0.35 m')}, "
            "h0 = 0.10 m, 238 µm glass, 5 Hz, A = 4.5 mm, phi = 28.5°"
            + (f", {ps['model_text']}" if ps.get("model_text") else "") + ", 1 rank per run. "
            + _operating_point_text(op)
            + (f" This is the **quick ladder** for a shared 2-core machine: "
               f"{ps['end_periods']:g}-period runs (a 20 mm bubble is "
               f"{20 / max(ps['cell_sizes']):.0f}–{20 / min(ps['cell_sizes']):.0f} cells wide), "
               "few correlated pairs — read every number below as a short-time result."
               if prof == "quick" else ""), "",
            f"Regenerate: `source etc/bashrc && {cmd}` (finished runs are reused; "
            "`--no-run` rewrites the report only). Full ladder: `bin/vibrobed-validate` "
            "(see docs/commands/vibrobed-validate.md).", "",
            f"Machine: {mach['nproc']} cores, {mach['cpu_model']}, load average at report time "
            f"{', '.join(f'{x:.1f}' for x in mach['load_average'])} (shared with other sessions: "
            "wall times are inflated and vary). "
            f"Commit `{mach['commit']}` ("
            + ("clean tree" if not mach["dirty_files"]
               else f"{mach['dirty_files']} uncommitted files in the tree") + "). "
            f"Date {mach['date']}.", "",
            f"Structure criterion (docs/physics.md, structure measure): **rows** when "
            f"r(2T) − r(T) ≥ {ROWS_DR} *and* "
            f"≥ {ROWS_PER_ROW:g} bubbles per row on average; **no bubbles** when fewer than 0.5 "
            "bubbles per frame are found (gas fraction > 0.8); **no rows (sloshing)** when the bed "
            "surface sloshes at f/2 (a standing surface mode cos(nπx/W), n = 1 or 2, anticorrelated "
            "one period on, r ≤ −0.5, with an rms of ≥ 10 % of the bed height): that gives r(2T) > r(T) "
            "without a lattice; otherwise **no rows**. "
            "Experiment (Table 1 row 2, 212–300 µm): D_b = 20 ± 3 mm, u_b = 0.31 ± 0.04 m/s, "
            "λ_V ≈ 62 mm, h_1,c = 44 mm; structured r(2T) ≈ 0.6–0.8 (Fig. 3, read from the figure: "
            "the text gives no number), free bubbling about an order of magnitude lower (Fig. 4B).",
            ""]


def section_models(sel: Selection, figs: dict[str, str]) -> list[str]:
    L = ["## 1. Frictional models at the paper's Fig. 6 conditions", "",
         "| run | r(2T) | r(T) | r(2T)−r(T) | D_b mm (spread sd) | u_b m/s | λ_H mm | λ_V mm (map / passage) | "
         "bubbles/row | bubbles/frame | D_b at gas fraction 0.7 / 0.85 mm | "
         "bubbles/row at 0.7 / 0.85 | verdict | paper (Fig. 6) | wall s |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sel.model_rows:
        m = r["m"]
        L.append(f"| {run_label(r)} | {_f(m['r2T'], 1, 3, sd=m['r2T_sd'])} | "
                 f"{_f(m['r1T'], 1, 3, sd=m['r1T_sd'])} | {_f(_dr(m), 1, 3)} | "
                 f"{_f(m['D_b'], 1e3, 1, m['D_b_sd'])} (n={m['D_b_n'] or 0}) | "
                 f"{_f(m['u_b'], 1, 2, m['u_b_sd'])} | {_f(m['lambda_H'], 1e3, 1)} | "
                 f"{_lambda_v_cell(m)} | "
                 f"{_f(m['per_row'], 1, 1)} | "
                 f"{_f(m['per_frame'], 1, 1)} | {_f(m.get('D_b_at_0.7'), 1e3, 1)} / "
                 f"{_f(m.get('D_b_at_0.85'), 1e3, 1)} | {_f(m.get('per_row_at_0.7'), 1, 1)} / "
                 f"{_f(m.get('per_row_at_0.85'), 1, 1)} | **{r['verdict']}** | "
                 f"{PAPER_FIG6.get(r['model'], '')} | {_f(r['clock_s'], 1, 0)} |")
    L += ["| experiment, Table 1 row 2 | ≈0.6–0.8 | - | - | 20 ± 3 | 0.31 ± 0.04 | - | ≈62 | - | "
          "- | - | - | rows | | |", ""]
    L += reused_note(sel.model_rows)
    if "models" in figs:
        L += [f"![models]({figs['models']})", ""]
    for r in sel.model_rows:
        if r.get("snapshot_figure"):
            L += [f"Snapshots {run_label(r)}: ![snap]({r['snapshot_figure']})", ""]
        if r.get("passage_figure"):
            L += [f"Rows' passage {run_label(r)} (void share against time and height; the "
                  f"passage λ_V): ![passage]({r['passage_figure']})", ""]
    return L


def section_gas_budget(sel: Selection, op: dict) -> list[str]:
    """Where the gas goes in each run with a budget (vibrobed gas-budget)."""
    rows = [r for r in sel.done if (r.get("gas_budget") or {}).get("emulsion_alpha") is not None]
    if not rows:
        return []
    L = [f"### Where the gas goes (`vibrobed gas-budget`, packing at U_mf {op.get('alpha_mf', '?')})", "",
         "The two-phase theory keeps the emulsion at U_mf and sends all of U − U_mf into bubbles; an "
         "emulsion that expands passes more gas (Ergun at its packing) and leaves less for them "
         "(docs/postprocess/gas-budget.md).", "",
         "| run | f Hz | emulsion α | gas through the emulsion, / U_mf | share of U − U_mf left for bubbles | "
         "area: bubbles / grey voids | visible bubble flow, share of U − U_mf |", "|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (r["model"], r["U_Umf"], r["frequency"], r["amplitude"])):
        b, umf = r["gas_budget"], (r.get("resolved") or {}).get("Umf")
        through = b["emulsion_flow"] / umf if umf else None
        L.append(f"| {run_label(r)} | {r['frequency']:g} | {_f(b['emulsion_alpha'], 1, 4)} | "
                 f"{_f(through, 1, 2)} | {_f(b['bubble_share'], 1, 2)} | "
                 f"{_f(b.get('bubble_fraction'), 1, 3)} / {_f(b.get('grey_fraction'), 1, 3)} | "
                 f"{_f(b.get('visible_share'), 1, 2)} |")
    return L + [""]


def section_free(sel: Selection, figs: dict[str, str]) -> list[str]:
    L = ["## 2. Free bubbling vs vibration (paper Fig. 4B)", ""]
    for fr, vb in sel.pairs:
        rf, rv = fr["m"]["r2T"], vb["m"]["r2T"]
        ratio = (rv / rf) if (rf and rv and rf > 0) else None
        L += [f"GuoBoyce, {fr['cell_mm']:g} mm, U/Umf {sel.u_main:g}: vibrated r(2T) = "
              f"{_f(rv, 1, 3, sd=vb['m']['r2T_sd'])}, r(T) = {_f(vb['m']['r1T'], 1, 3)}; free bubbling r(2T) = "
              f"{_f(rf, 1, 3, sd=fr['m']['r2T_sd'])}, r(T) = {_f(fr['m']['r1T'], 1, 3)}; ratio vibrated/free = "
              f"{_f(ratio)} (paper: ≈ 10). D_b free {_f(fr['m']['D_b'], 1e3, 1)} mm, vibrated "
              f"{_f(vb['m']['D_b'], 1e3, 1)} mm; bubbles/frame free {_f(fr['m']['per_frame'], 1, 1)}, "
              f"vibrated {_f(vb['m']['per_frame'], 1, 1)}; verdicts free **{fr['verdict']}**, "
              f"vibrated **{vb['verdict']}**.", ""]
    if not sel.pairs:
        return L + ["(free-bubbling or vibrated run missing)", ""]
    L += reused_note([x for pair in sel.pairs for x in pair])
    L += [f"![fig4b]({figs['fig4b']})", ""]
    if sel.free.get("snapshot_figure"):
        L += [f"Snapshots, free bubbling {sel.free['cell_mm']:g} mm: "
              f"![snap]({sel.free['snapshot_figure']})", ""]
    return L


def section_frequency(sel: Selection, freq: dict | None, figs: dict[str, str]) -> list[str]:
    L = ["## 3. Frequency sweep (paper Fig. 3A)", ""]
    if not freq:
        return L + ["(no frequency runs finished)", ""]
    L += ["| f Hz | periods | r(2T) | r(T) | r(2T)−r(T) | verdict | D_b mm | bubbles/frame | "
          "wall s |", "|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(sel.freq_runs, key=lambda r: (-r["cell_mm"], r["frequency"])):
        L.append(f"| {r['frequency']:g} ({r['cell_mm']:g} mm){reused_mark(r)} | {r['end_periods']:g} | "
                 f"{_f(r['m']['r2T'], 1, 3, sd=r['m']['r2T_sd'])} | "
                 f"{_f(r['m']['r1T'], 1, 3)} | {_f(_dr(r['m']), 1, 3)} | "
                 f"{r['verdict']} | {_f(r['m']['D_b'], 1e3, 1)} | "
                 f"{_f(r['m']['per_frame'], 1, 1)} | {_f(r['clock_s'], 1, 0)} |")
    for c, sw in freq["other_cells"].items():
        L += ["", f"At {c} mm: peak of r(2T) at {sw['peak_frequency']} Hz "
              f"(r = {_f(sw['peak_r2T'], 1, 3)}); verdicts {', '.join(sw['verdicts'])}."]
    L += ["", f"Primary sweep ({freq['cell_mm']:g} mm): peak of r(2T) at "
          f"**{freq['peak_frequency']} Hz** (r = {_f(freq['peak_r2T'], 1, 3)}) "
          f"on a {len(freq['frequencies'])}-point grid; paper optimum 5 Hz; analytical f_r* "
          f"(Eq. 1, h0 = 0.1 m) = {_f(freq['f_r_star_bed'])} Hz, f_r,c* (Eq. 2, h_1,c = 44 mm) "
          f"= {_f(freq['f_rc_star'])} Hz.", ""]
    L += reused_note(sel.freq_runs)
    if "frequency" in figs:
        L += [f"![frequency]({figs['frequency']})", ""]
    return L


def section_flow(sel: Selection, figs: dict[str, str] | None = None) -> list[str]:
    """The gas-flow window: the Guo-Boyce bed at the scene's U/Umf points and at the main one."""
    points = [r for r in sel.runs if "flow" in r["scenes"]]
    if not points:
        return []
    cell = points[0]["cell_mm"]
    rows = flow_points(sel)
    L = [f"## 3a. Gas-flow window (Guo–Boyce, {cell:g} mm, 5 Hz, 4.5 mm)", "",
         "| U/Umf | r(2T) | r(T) | r(2T)−r(T) | verdict | D_b mm | u_b m/s | λ_H mm | "
         "λ_V mm (map / passage) | bubbles/row | bubbles/frame | wall s |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        m = r["m"]
        L.append(f"| {r['U_Umf']:g}{reused_mark(r)} | {_f(m['r2T'], 1, 3, sd=m['r2T_sd'])} | "
                 f"{_f(m['r1T'], 1, 3)} | {_f(_dr(m), 1, 3)} | **{r['verdict']}** | "
                 f"{_f(m['D_b'], 1e3, 1)} | {_f(m['u_b'])} | {_f(m['lambda_H'], 1e3, 1)} | "
                 f"{_lambda_v_cell(m)} | "
                 f"{_f(m['per_row'], 1, 1)} | {_f(m['per_frame'], 1, 1)} | "
                 f"{_f(r.get('clock_s'), 1, 0)} |")
    L.append("")
    if (figs or {}).get("flow"):
        L += [f"![gas-flow window]({figs['flow']})", ""]
    missing = sorted((r for r in points if not r["done"]), key=lambda r: r["U_Umf"])
    if missing:
        L += ["Not finished for this report: " + ", ".join(
            f"U/Umf {r['U_Umf']:g} (`{r['name']}`)" for r in missing) + ".", ""]
    return L + reused_note(rows)


def _explicit_row(label: str, x: dict) -> str:
    if not x["done"]:
        return (f"| {run_label(x)} | {label} | stopped at t = "
                f"{_f(x.get('sim_time_s'), 1, 3)} s of {x['end_periods'] * 0.2:g} s "
                f"({x.get('time_steps') or 0} steps): {_stop_reason(x['case'])} | "
                f"- | - | - | - | - | - | - | {_f(x.get('clock_s'), 1, 0)} |")
    m = x["m"]
    return (f"| {run_label(x)} | {label} | {_f(m['r2T'], 1, 3, sd=m['r2T_sd'])} | "
            f"{_f(m['r1T'], 1, 3)} | {_f(_dr(m), 1, 3)} | "
            f"{_f(m['D_b'], 1e3, 1, m['D_b_sd'])} | {_f(m['u_b'])} | "
            f"{_f(m['lambda_H'], 1e3, 1)} | {_f(m['per_row'], 1, 1)} | "
            f"{x['verdict']} | {_f(x['clock_s'], 1, 0)} |")


def section_explicit(sel: Selection, figdir: Path) -> list[str]:
    if not sel.expl:
        return []
    L = ["## 3b. Explicit strain-rate part of ∇P_f (solver option "
         "`frictionalPressureGradient explicit`)", "",
         "| run | ∇P_f | r(2T) | r(T) | r(2T)−r(T) | D_b mm | u_b m/s | λ_H mm | "
         "bubbles/row | verdict | wall s |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sel.expl:
        base = sel.find(r["model"], r["cell_mm"])
        L += [_explicit_row(lab, x) for lab, x in (("implicit (pPrime ∇α)", base), ("explicit", r))
              if x is not None]
        rel = _copy_figure(r, figdir)
        if rel:
            L += ["", f"Snapshots, explicit ∇P_f: ![snap]({rel})"]
    return L + [""]


def section_dem(dem: dict | None, cmd: str = "bin/vibrobed-validate --quick") -> list[str]:
    L = ["## 4. CFD-DEM, reduced tutorial (tutorials/vibratedCfdDemFoam/vibratedBed2D)", ""]
    if not dem:
        return L + ["Not run in this report (scene `dem` not finished: it needs both cores for "
                    f"≈ 10 min; `{cmd} --scenes dem` adds it).", ""]
    m = dem["m"]
    L += ["40 × 80 × 4 mm slab, 3444 parcels (238 µm coarse-grained ×4), 5 Hz, A = 8 mm, "
          "U = 0.0895 m/s (1.39 × the Ergun Umf at voidage 0.42), 0.8 s, 2 ranks, generated "
          "from its params.toml — a much smaller bed than the paper's Fig. 5.", "",
          f"r(2T) = {_f(m['r2T'], 1, 3, sd=m['r2T_sd'])}, r(T) = {_f(m['r1T'], 1, 3, sd=m['r1T_sd'])}, "
          f"D_b = {_f(m['D_b'], 1e3, 1)} mm, u_b = {_f(m['u_b'])} m/s, "
          f"λ_H = {_f(m['lambda_H'], 1e3, 1)} mm, λ_V = {_f(m['lambda_V'], 1e3, 1)} mm, "
          f"bubbles/frame = {_f(m['per_frame'], 1, 1)}; verdict **{dem['verdict']}**; "
          f"solver wall {_f(dem['clock_s'], 1, 0)} s.", ""]
    if dem.get("snapshot_figure"):
        L += [f"![dem]({dem['snapshot_figure']})", ""]
    return L


def section_theory(th: dict) -> list[str]:
    tv = th.get("values", {})
    L = ["## 5. Analytical model, Table 1 (`vibrobed theory --table1`)", "", "```",
         th["table1_text"], "```", "",
         "Paper Table 1 (model columns): " + "; ".join(
             f"{t['particles']}: u_b* {t['u_b_star']}, f_r,c* {t['f_rc_star']}, "
             f"h_1,c* {t['h_1c_star']}" for t in PAPER_TABLE1) + ".", ""]
    if tv:
        L += [f"At D_b = 20 mm: u_b* = {_f(tv.get('u_b_star'), 1, 3)} m/s (exp. 0.31), "
              f"h_1,c* = {_f(tv.get('h_1c_star'), 1e3, 1)} mm (exp. 44), λ_V* = "
              f"{_f(tv.get('lambda_V_star'), 1e3, 1)} mm (exp. ≈ 62), f_r* (h0 = 0.1 m) = "
              f"{_f(tv.get('f_r_star_bed'))} Hz, f_r,c* (h_1,c = 44 mm) = {_f(tv.get('f_rc_star'))} Hz.",
              ""]
    return L


def section_runs(runs: list[dict]) -> list[str]:
    L = ["", "## All runs", "",
         "Solver build = modification time (UTC) of the solver executable when the run started.",
         "",
         "| run | scenes | cells | simulated s | solver clock s | "
         "cpu s | clock s per simulated s | finished | solver build | done |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        cells = (r.get("resolved") or {}).get("cells")
        L.append(f"| {r['name']} | {','.join(r['scenes'])} | {cells if cells else '-'} | "
                 f"{_f(r.get('sim_time_s'), 1, 2)} | {_f(r.get('clock_s'), 1, 0)} | "
                 f"{_f(r.get('cpu_s'), 1, 0)} | {_f(r.get('sim_per_clock'), 1, 0)} | "
                 f"{r.get('finished') or '-'} | {r.get('solver_build') or '-'} | "
                 f"{_done_text(r)} |")
    return L


def _done_text(r: dict) -> str:
    if r.get("reused_from"):
        return f"yes (earlier record, commit {(r.get('commit') or 'unknown')[:7]})"
    return "yes" if r["done"] else "no"


def notes_file(kind: str, profile: str) -> Path:
    """Hand-written notes beside the reports: docs/reports/notes-<profile>.md (validation) and
    notes-error-<profile>.md (error against run time)."""
    return REPO / "docs" / "reports" / (f"notes-{profile}.md" if kind == "validation"
                                        else f"notes-error-{profile}.md")


# ----------------------------------------------------------------------------- error-vs-runtime.md
def error_header(prof: str, ps: dict, u_main: float, mach: dict, commit: str,
                 ladder: list[dict]) -> list[str]:
    ratios = sorted(r["clock_s"] / r["cpu_s"] for r in ladder if r.get("clock_s") and r.get("cpu_s"))
    sharing = (f"the median clock/CPU ratio of these runs is {ratios[len(ratios) // 2]:.1f} "
               f"({ratios[0]:.1f}–{ratios[-1]:.1f}), the share of a core each run had"
               if ratios else "no run recorded both times")
    return ["<!-- vibroBed error-against-run-time report, generated by "
            "bin/vibrobed-validate (vibrobed.validation.report). "
            "License: GPL-3.0-or-later -->",
            provenance_line(commit=commit),
            "# Error against run time", "",
            f"**Profile `{prof}`**: {ps.get('bed_text', '2D bed 0.20 × 0.35 m')}"
            + (f", {ps['model_text']}" if ps.get("model_text") else "")
            + f"; scene = the paper's Fig. 6 conditions (the validation operating "
            f"point at U/Umf {u_main:g} (paper 1.37; see validation.md for the mapping), so the "
            "ladder shares its runs with the model "
            f"comparison), {ps['end_periods']:g} periods, first {ps['spin_up_periods']:g} not "
            f"correlated, 1 rank per run on {mach['nproc']} shared "
            f"cores ({mach['cpu_model']}), report commit `{mach['commit']}`. Wall time = the "
            "solver log's last ClockTime, CPU = its ExecutionTime; runs shared the cores with "
            f"each other and with other sessions: {sharing}.",
            "",
            "Error against the experiment: E_exp = mean of |x − x_exp|/x_exp over D_b "
            "(20 mm), u_b (0.31 m/s), λ_V (62 mm) and r(2T) (0.7, the middle of the "
            "paper's 0.6–0.8); a quantity the analysis did not find counts as 100 %. λ_V is "
            "the rows' passage spacing where the analysis finds one, else the row step of one "
            "frame. Against the finest run: E_fine, the same mean with the model's finest run "
            "as reference. The analytical model's point uses u_b* and λ_V* = h_1,c* + D_b "
            "at the measured D_b = 20 mm (it cannot predict D_b or r).", ""]


def error_table(sel: Selection, th_pt: dict | None, tv: dict) -> list[str]:
    E = ["| model | cell mm | cells | sim s | clock s | cpu s | clock s / sim s | "
         "r(2T) | r(T) | D_b mm | u_b m/s | λ_V mm (passage, else frame) | verdict | E_exp | E_fine |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(sel.ladder, key=lambda r: (r["model"], -r["cell_mm"])):
        m = r["m"]
        cells = (r.get("resolved") or {}).get("cells")
        E.append(f"| {r['model']} | {r['cell_mm']:g} | {cells} | {_f(r['sim_time_s'], 1, 2)} | "
                 f"{_f(r['clock_s'], 1, 0)} | {_f(r['cpu_s'], 1, 0)} | "
                 f"{_f(r['sim_per_clock'], 1, 0)} | {_f(m['r2T'], 1, 3)} | {_f(m['r1T'], 1, 3)} | "
                 f"{_f(m['D_b'], 1e3, 1)} | {_f(m['u_b'])} | {_f(error_metrics(m)['lambda_V'], 1e3, 1)} | "
                 f"{r['verdict']} | {r['err_exp'] * 100:.0f} % | {_fine(r)} |")
    if th_pt:
        E.append(f"| analytical (Eqs. 4–6) | - | - | - | {th_pt['wall_s']:.2f} | - | - | - | - | "
                 f"(input 20) | {_f(tv.get('u_b_star'), 1, 3)} | {_f(tv.get('lambda_V_star'), 1e3, 1)} "
                 f"| - | {th_pt['err_exp'] * 100:.0f} % | - |")
    dem = sel.dem
    if dem:
        E.append(f"| CFD-DEM tutorial | 4 | 200 | {_f(dem.get('sim_time_s'), 1, 2)} | "
                 f"{_f(dem.get('clock_s'), 1, 0)} | {_f(dem.get('cpu_s'), 1, 0)} | - | "
                 f"{_f(dem['m']['r2T'], 1, 3)} | {_f(dem['m']['r1T'], 1, 3)} | {_f(dem['m']['D_b'], 1e3, 1)} | "
                 f"{_f(dem['m']['u_b'])} | {_f(dem['m']['lambda_V'], 1e3, 1)} | {dem['verdict']} | "
                 f"{dem['err_exp'] * 100:.0f} % | - |")
    return E


# ----------------------------------------------------------------------------- writer
def write(data: dict, report_dir: Path, runs_dir: Path) -> None:
    """validation.md, error-vs-runtime.md, validation.json and the figures from runs.json."""
    report_dir = Path(report_dir)
    figdir = report_dir / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    prof = data["profile"]
    ps = data["profile_settings"]
    op = data.get("operating_point") or {"U_Umf": 1.37, "U_Umf_ss": 1.25, "Umf": "wen-yu",
                                         "paper_U_Umf": 1.37, "paper_U_Umf_ss": 1.25}
    mach = machine()
    th = theory()
    tv = th.get("values", {})
    th_pt = theory_point(th)
    sel = select(data["runs"], ps, op)
    figs, freq = draw_figures(sel, th, th_pt, ps, figdir)
    cmd = "bin/vibrobed-validate" + {"quick": " --quick", "full": ""}.get(prof, f" --profile {prof}")

    commit = runs_commit(sel.runs)
    L = section_header(prof, ps, op, mach, cmd, commit)
    L[2:2] = reused_banner(sel.runs)                 # under the marker, where tests/reports reads it
    L += section_models(sel, figs)
    L += section_gas_budget(sel, op)
    L += section_free(sel, figs)
    L += section_frequency(sel, freq, figs)
    L += section_flow(sel, figs)
    L += section_explicit(sel, figdir)
    L += section_dem(sel.dem, cmd)
    L += section_theory(th)
    L += ["## 6. Where the toolkit matches the paper and where it does not", ""]
    L += _statements(sel.model_rows, sel.free, sel.vib, freq, sel.dem, th_pt, tv, sel.u_ss)
    notes = notes_file("validation", prof)
    if notes.is_file():
        L += ["", f"## 7. Notes and figure descriptions (docs/reports/{notes.name})", "",
              notes.read_text().strip(), ""]
    L += section_runs(sel.runs)
    (report_dir / "validation.md").write_text("\n".join(L) + "\n")

    if has_mesh_ladder(ps):
        E = error_header(prof, ps, sel.u_main, mach, commit, sel.ladder) + error_table(sel, th_pt, tv)
        E += ["", f"![error vs run time]({figs.get('error', '')})", ""]
        E += _recommendation(sel.ladder, ps)
        enotes = notes_file("error", prof)
        if enotes.is_file():
            E += ["", "## Notes and figure description", "", enotes.read_text().strip()]
        (report_dir / "error-vs-runtime.md").write_text("\n".join(E) + "\n")

    # JSON: everything a reader needs to check the tables
    slim = [{k: v for k, v in r.items() if k != "summary"} for r in sel.runs]
    out = {"profile": prof, "profile_settings": ps, "machine": mach, "experiment": EXPERIMENT,
           "paper_table1": PAPER_TABLE1, "paper_fig6": PAPER_FIG6,
           "criterion": {"rows_dr": ROWS_DR, "rows_per_row": ROWS_PER_ROW,
                         "error_keys": ERROR_KEYS},
           "theory": th, "theory_point": th_pt, "frequency_sweep": freq, "figures": figs,
           "command": cmd, "runs": slim}
    (report_dir / "validation.json").write_text(json.dumps(out, indent=1, default=str))
    wrote = [report_dir / "validation.md", report_dir / "validation.json"]
    if has_mesh_ladder(ps):
        wrote.insert(1, report_dir / "error-vs-runtime.md")
    print(f"vibrobed-validate: wrote {', '.join(str(w) for w in wrote)}")


def _statements(model_rows, free, vib, freq, dem, th_pt, tv, u_ss: float) -> list[str]:
    S: list[str] = []
    want = {"SchaefferAlphaMax": "no rows", "GuoBoyce": "rows"}
    for r in model_rows:
        m = r["m"]
        exp = want.get(r["model"])
        if r["model"] == "SrivastavaSundaresan":
            exp = "rows" if abs(r["U_Umf"] - u_ss) < 1e-9 else "no rows"
        if r["verdict"] == exp or r["verdict"].startswith(f"{exp} ("):
            agree = "matches"
        elif exp == "no rows" and r["verdict"] == "no bubbles":
            agree = ("matches only trivially (no rows because no bubbles at all; the paper's bed "
                     "bubbles)")
        else:
            agree = "does NOT match"
        line = (f"- {run_label(r)}: verdict **{r['verdict']}**, paper expects **{exp}** → {agree}."
                f" r(2T) = {_f(m['r2T'], 1, 3)} vs ≈ 0.6–0.8")
        dr = _dr(m)
        if dr is not None:
            line += (f"; r(2T) − r(T) = {dr:.3f} (target ≥ {ROWS_DR:g}"
                     + (")" if dr >= ROWS_DR else f", short by {ROWS_DR - dr:.2f})"))
        if m["per_row"] is not None:
            line += (f"; {m['per_row']:.1f} bubbles per row (target ≥ {ROWS_PER_ROW:g})")
            # the count depends on the gas fraction that makes a bubble pixel: say where the
            # other thresholds would put it (the verdict stays the run's own threshold's)
            other = {t: v for t, v in sorted((m.get("per_row_by_threshold") or {}).items())
                     if v is not None
                     and (m.get("threshold") is None or abs(t - m["threshold"]) > 1e-9)}
            if other:
                line += ((f" at gas fraction {m['threshold']:g}" if m.get("threshold") else "")
                         + "; "
                         + ", ".join(f"{v:.1f} at {t:g}" for t, v in other.items()))
                if (dr is not None and dr >= ROWS_DR and m["per_row"] < ROWS_PER_ROW
                        and any(v >= ROWS_PER_ROW for v in other.values())):
                    line += " (rows by the criterion at that threshold)"
        if m["D_b"] is not None:
            lo, hi = (EXPERIMENT["D_b"] - EXPERIMENT["D_b_sd"], EXPERIMENT["D_b"] + EXPERIMENT["D_b_sd"])
            miss = max(lo - m["D_b"], m["D_b"] - hi, 0.0)
            line += (f"; D_b = {_f(m['D_b'], 1e3, 1)} mm (target 20 ± 3 mm"
                     + (")" if miss == 0 else f", outside by {miss * 1e3:.1f} mm)"))
        if m["u_b"] is not None:
            line += f"; u_b = {_f(m['u_b'])} m/s (exp. 0.31 ± 0.04)"
        if m["lambda_V"] is not None:
            dl = (m["lambda_V"] - EXPERIMENT["lambda_V"]) / EXPERIMENT["lambda_V"] * 100
            line += (f"; λ_V = {_f(m['lambda_V'], 1e3, 1)} mm ({dl:+.0f} % of 62 mm, target "
                     f"within ±{LAMBDA_V_TOL * 100:.0f} %"
                     + (f"; the autocorrelation map's nearest row: {m['lambda_V_map'] * 1e3:.0f} mm)"
                        if m.get("lambda_V_map") else ")"))
        if m.get("lambda_V_passage") is not None:
            dl = (m["lambda_V_passage"] - EXPERIMENT["lambda_V"]) / EXPERIMENT["lambda_V"] * 100
            within = abs(dl) <= LAMBDA_V_TOL * 100
            period = m.get("passage_period_T")
            line += (f"; from the rows' passage (a row every {period:.2f} T"
                     if period is not None else "; from the rows' passage (")
            line += (f"): λ_V = {m['lambda_V_passage'] * 1e3:.0f} mm ({dl:+.0f} %, "
                     + ("within" if within else "outside") + " the target)")
        S.append(line + ".")
    if free and vib:
        rf, rv = free["m"]["r2T"], vib["m"]["r2T"]
        if rf is not None and rv is not None and rf > 0:
            ratio = rv / rf
            S.append(f"- Fig. 4B gap: vibrated/free r(2T) = {ratio:.2f} (target ≥ {FIG4B_RATIO:g}, "
                     "paper ≈ 10) → " + ("matches." if ratio >= FIG4B_RATIO else
                                         f"does NOT match (short by a factor {FIG4B_RATIO / ratio:.1f})."))
        elif rf is None:
            S.append(f"- Fig. 4B gap: the free bed's r(2T) is undefined (it stays uniform: no "
                     f"bubbling to correlate; vibrated r(2T) = {_f(rv, 1, 3)}), so the ratio cannot be "
                     "formed → does NOT match (the paper's free bed bubbles chaotically).")
        elif rv is not None:
            # r <= 0: what the free bed does repeats at no lag of the (absent) vibration's clock
            bubbling = (free["m"]["per_frame"] or 0.0) >= 0.5
            S.append(f"- Fig. 4B gap: the free bed's r(2T) is {_f(rf, 1, 3)} (≤ 0"
                     + ("" if bubbling else ", and it forms no bubbles: "
                        f"{_f(free['m']['per_frame'], 1, 1)} a frame")
                     + f"; vibrated r(2T) = {_f(rv, 1, 3)}), so the ratio cannot be formed → does "
                     "NOT match (the paper's free bed bubbles chaotically, r(2T) about a tenth of "
                     "the vibrated one).")
    if freq and freq["peak_frequency"] is not None:
        fs = [f for f, r in zip(freq["frequencies"], freq["r2T"]) if r is not None]
        edge = freq["peak_frequency"] in (min(fs), max(fs))     # no maximum inside the sweep
        near = abs(freq["peak_frequency"] - 5.0) <= PEAK_TOL_HZ
        S.append(f"- Fig. 3A: r(2T) is highest at {freq['peak_frequency']:g} Hz (target: a peak "
                 f"within {PEAK_TOL_HZ:g} Hz of 5 Hz; f_r* Eq. 1 = {_f(freq['f_r_star_bed'])} Hz, "
                 f"f_r,c* = {_f(freq['f_rc_star'])} Hz) → "
                 + ("does NOT match: that is the end of the sweep, not a peak inside it."
                    if edge else "matches." if near else "does NOT match."))
    if th_pt:
        S.append(f"- Analytical model: reproduces Table 1's model columns (section 5); at D_b = 20 "
                 f"mm u_b* is {th_pt['parts']['u_b'] * 100:.1f} % and λ_V* "
                 f"{th_pt['parts']['lambda_V'] * 100:.1f} % from the experiment.")
    if dem:
        S.append(f"- CFD-DEM reduced tutorial: verdict **{dem['verdict']}** (r(2T) = "
                 f"{_f(dem['m']['r2T'], 1, 3)}, r(T) = {_f(dem['m']['r1T'], 1, 3)}): not a reproduction of "
                 "the paper's Fig. 5 bed.")
    return S


def _recommendation(ladder: list[dict], ps: dict) -> list[str]:
    R = ["## Recommendation", ""]
    if not ladder:
        return R + ["(no ladder runs finished)"]
    by_cell: dict[float, list[float]] = {}
    for r in ladder:
        if r.get("sim_per_clock"):
            by_cell.setdefault(r["cell_mm"], []).append(r["sim_per_clock"])
    cost = {c: sorted(v)[len(v) // 2] for c, v in by_cell.items()}
    cpu: dict[float, list[float]] = {}
    for r in ladder:
        if r.get("cpu_s") and r.get("sim_time_s"):
            cpu.setdefault(r["cell_mm"], []).append(r["cpu_s"] / r["sim_time_s"])
    cpu_med = {c: sorted(v)[len(v) // 2] for c, v in cpu.items()}
    R.append("Measured cost (median over models, 1 rank): "
             + ", ".join(f"{c:g} mm: {cost[c]:.0f} s wall ({cpu_med.get(c, float('nan')):.0f} s CPU)"
                         " per simulated second" for c in sorted(cost, reverse=True))
             + ". Wall time is CPU time × the share of a core a run had (the header's clock/CPU ratio).")
    steps: dict[float, list[float]] = {}
    for r in ladder:
        if r.get("time_steps") and r.get("sim_time_s"):
            steps.setdefault(r["cell_mm"], []).append(r["time_steps"] / r["sim_time_s"])
    if steps:
        R.append("Time steps per simulated second (median): " + ", ".join(
            f"{c:g} mm: {sorted(v)[len(v) // 2]:.0f}" for c, v in sorted(steps.items(), reverse=True))
            + " (maxDeltaT = T/200 gives 1000; more means the Courant number limits the step).")
    if len(cpu_med) >= 2:
        xs = [math.log(c) for c in cpu_med]
        ys = [math.log(v) for v in cpu_med.values()]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        p = -sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        a = math.exp(my + p * mx)
        R.append(f"CPU cost per simulated second fits ≈ {a:.3g} · Δ[mm]^-{p:.2f} s over the ladder; "
                 "extrapolated: " + ", ".join(f"{c:g} mm ≈ {a * c ** -p:.0f} s CPU" for c in (3.0, 2.0))
                 + " per simulated second (the Courant limit makes finer meshes costlier still).")
    R += ["", "| model | cells that bubbled (D_b found) | coarsest cell with E_fine < 20 % | "
          "verdict at the finest cell |", "|---|---|---|---|"]
    for model in sorted({r["model"] for r in ladder}):
        rs = sorted((r for r in ladder if r["model"] == model), key=lambda r: -r["cell_mm"])
        bub = [f"{r['cell_mm']:g}" for r in rs if r["m"]["D_b"] is not None]
        ok = [r for r in rs if r.get("err_fine") is not None and r["err_fine"] < 0.2
              and r["cell_mm"] != r["finest_cell_mm"]]
        R.append(f"| {model} | {', '.join(bub) or 'none'} | "
                 f"{(str(ok[0]['cell_mm']) + ' mm') if ok else '-'} | {rs[-1]['verdict']} "
                 f"({rs[-1]['cell_mm']:g} mm) |")
    R.append("")
    return R
