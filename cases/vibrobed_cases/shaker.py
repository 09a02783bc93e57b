"""vibroBed: a measured shaker-table signal as the container motion.

``vibration.table = "shaker.dat"`` (path relative to the parameter file) replaces
the sine by frameMotion ``table`` (src/frameMotion/table): a two-column text
file "t value" (``#`` comments and blank lines skipped, times strictly
increasing), the value being the displacement [m] or the acceleration [m/s^2]
along ``vibration.direction`` (``vibration.table_quantity``).  The file is
checked here the way the solver reads it, copied into the case as
``constant/shaker.dat`` and summarised (samples, time span, peak displacement
and acceleration, the Gamma it implies) in the resolved parameters.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from vibrobed.theory import GRAVITY as G

#: where the case keeps the signal (frameMotion table reads "<constant>/shaker.dat")
CASE_FILE = "constant/shaker.dat"
KEY = "vibration.table"


def read(path: Path) -> tuple[list[float], list[float], str]:
    """Times, values and the text of a table; ValueError naming the line on bad input."""
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise ValueError(f"cannot read '{path}': {getattr(err, 'strerror', None) or err}") \
            from None
    ts: list[float] = []
    vs: list[float] = []
    for no, line in enumerate(text.splitlines(), start=1):
        body = line.strip()
        if not body or body.startswith("#"):
            continue
        cols = body.split()
        if len(cols) != 2:
            raise ValueError(f"line {no} of '{path.name}' has {len(cols)} columns, expected 2 "
                             "('t value')")
        try:
            t, val = float(cols[0]), float(cols[1])
        except ValueError:
            raise ValueError(f"line {no} of '{path.name}' is not two numbers: '{body}'") from None
        if not (math.isfinite(t) and math.isfinite(val)):
            raise ValueError(f"line {no} of '{path.name}' holds a non-finite number: '{body}'")
        if ts and t <= ts[-1]:
            raise ValueError(f"times must increase strictly: line {no} of '{path.name}' has "
                             f"t = {t:g} s after t = {ts[-1]:g} s")
        ts.append(t)
        vs.append(val)
    if len(ts) < 2:
        raise ValueError(f"'{path.name}' holds {len(ts)} sample(s), at least 2 are needed")
    return ts, vs, text


def _nodal_slope(t: list[float], f: list[float]) -> list[float]:
    """df/dt at the samples from the quadratic through each sample and its neighbours."""
    n = len(t)
    if n == 2:
        s = (f[1] - f[0]) / (t[1] - t[0])
        return [s, s]
    out = []
    for i in range(n):
        j = min(max(i - 1, 0), n - 3)          # the three samples j, j+1, j+2 around i
        t0, t1, t2 = t[j], t[j + 1], t[j + 2]
        f0, f1, f2 = f[j], f[j + 1], f[j + 2]
        x = t[i]
        # derivative of the Lagrange quadratic at x
        out.append(f0 * (2 * x - t1 - t2) / ((t0 - t1) * (t0 - t2))
                   + f1 * (2 * x - t0 - t2) / ((t1 - t0) * (t1 - t2))
                   + f2 * (2 * x - t0 - t1) / ((t2 - t0) * (t2 - t1)))
    return out


def load(values: dict[str, dict[str, Any]], base_dir: Path | None, end_time: float,
         problems: list[str], warnings: list[str]) -> tuple[dict[str, str], dict[str, Any] | None]:
    """Check the table a parameter set names; return the case files and its summary."""
    vib = values["vibration"]
    name = vib.get("table")
    if name is None:
        for k in ("table_quantity", "table_beyond"):
            if vib.get(k) is not None:
                warnings.append(f"vibration.{k}: ignored without vibration.table")
        return {}, None
    path = Path(name)
    if not path.is_absolute():
        path = (base_dir or Path.cwd()) / path
    if not path.is_file():
        problems.append(f"{KEY}: no such file '{name}' (looked for {path}; a relative path is "
                        "taken from the parameter file's folder)")
        return {}, None
    try:
        ts, vs, text = read(path)
    except ValueError as err:
        problems.append(f"{KEY}: {err}")
        return {}, None
    quantity = vib.get("table_quantity") or "displacement"
    beyond = vib.get("table_beyond") or "clamp"
    if quantity == "displacement":
        acc = _nodal_slope(ts, _nodal_slope(ts, vs))
        peak_x = max(abs(x) for x in vs)
    else:
        acc = list(vs)
        peak_x = None
    peak_a = max(abs(a) for a in acc)
    t0, t1 = ts[0], ts[-1]
    if beyond == "error":
        if t0 > 0:
            problems.append(f"{KEY}: the signal starts at t = {t0:g} s, after the run starts "
                            "(t = 0), and vibration.table_beyond = 'error' refuses times outside "
                            "the table")
        if t1 < end_time:
            problems.append(f"{KEY}: the signal ends at t = {t1:g} s, before the end time "
                            f"{end_time:g} s (time.end_periods), and vibration.table_beyond = "
                            "'error' refuses times outside the table")
    elif beyond == "clamp":
        if t1 < end_time:
            warnings.append(f"{KEY}: the signal ends at t = {t1:g} s, before the end time "
                            f"{end_time:g} s: from then on the frame keeps its last "
                            f"{quantity} (table_beyond = 'clamp')")
        if t0 > 0:
            warnings.append(f"{KEY}: the signal starts at t = {t0:g} s: before it the frame "
                            f"keeps its first {quantity} (table_beyond = 'clamp')")
    unused = [k for k in ("phase", "start", "ramp_periods") if vib[k] != 0]
    if unused:
        warnings.append(f"{KEY}: vibration.{', vibration.'.join(unused)} not used with a table "
                        "(the table's times are the simulation times)")
    summary = {
        "file": CASE_FILE, "quantity": quantity, "beyond": beyond,
        "samples": len(ts), "t_first": t0, "t_last": t1, "span": t1 - t0,
        "peak_displacement": peak_x, "peak_acceleration": peak_a, "Gamma": peak_a / G,
    }
    return {CASE_FILE: text}, summary
