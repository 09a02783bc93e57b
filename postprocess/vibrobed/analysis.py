"""vibroBed: two streaming passes over a run's frames -> correlation, bubbles, figures, summaries.

Used by ``vibrobed analyse`` (everything), ``correlate`` and ``bubbles``.

1. First pass (when the window is found from the frames or r is computed):
   the bed surface of every frame (:func:`vibrobed.frames.bed_surface_height`)
   and the running sum for the time-mean field <G>_t.  The frames analysed are
   those within [start_time, end_time]; the lowest surface and the time mean are
   taken over those after the spin-up (all of them if none is).
2. The window: by default the bed window (full width, from a margin above the
   distributor to a margin below the lowest surface), so that every r measures
   the bed's structure and not the bed/freeboard contrast of a moving surface;
   'full' keeps the whole frame, a window given by the user is used as it is.
3. Second pass on the window: correlation (r and the fluctuation r), bubbles,
   snapshots, the lateral profile of the upper bed, whose r one and two
   periods on and lateral shift show whether rows alternate (a lattice), and
   the mean spatial autocorrelation map (:mod:`vibrobed.pattern`), whose peaks
   give the lattice's spacings without grouping bubbles into rows, and the
   packing at the base, where the next row forms, against the bubbles above
   it (:mod:`vibrobed.rowbirth`), and the emulsion's packing and the bubble
   fraction (:mod:`vibrobed.gasbudget`, for ``vibrobed gas-budget``).

Memory grows with the run length only by a few numbers per frame: the
correlator keeps the frames within the largest lag, the bubble statistics keep
running sums, the snapshot strip a handful of frames, the first pass one summed
frame and one surface height per frame, the row measure one pixel row per
frame, the base packing two numbers per window row per frame, the pattern one
summed autocorrelation map.

License: GPL-3.0-or-later
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from . import plots
from .bubbles import BubbleStatistics, DetectionSettings, TrackingSettings, table1_row
from .correlation import DEFAULT_VARIANCE_FLOOR, PeriodicCorrelator, pearson_r
from .errors import VibrobedError
from .frames import (ROW_BAND, SLOSHING_MODES, BedWindowSettings, Frame, PixelGrid, Window, bed_surface_height,
                     bed_window, lateral_profile, row_band, surface_mode_amplitudes)
from .gasbudget import PhaseFractions
from .pattern import PatternAutocorrelation
from .provenance import analysis_stamp
from .report import SUMMARY_NAME, write_csv, write_json
from .rowbirth import RowBirth, RowBirthSettings
from .rowpassage import RowPassage, RowPassageSettings
from .sources import FrameSource

#: Window modes: 'auto' = 'bed' unless the source's grid is a window the user gave.
WINDOW_MODES = ("auto", "bed", "full")


@dataclass
class AnalysisSettings:
    frequency: float | None = None
    spin_up: float = 0.0
    lags_in_periods: tuple[float, ...] = (2.0, 1.0)
    interpolate: bool = False
    time_tolerance: float | None = None
    thresholds: tuple[float, ...] = (0.8, 0.7, 0.85)  # first = the reported one
    detection: DetectionSettings = field(default_factory=DetectionSettings)
    tracking: TrackingSettings = field(default_factory=TrackingSettings)
    eps_s: float = 0.63
    snapshots: int = 6
    correlate: bool = True
    bubbles: bool = True
    progress: bool = True
    extra_parameters: dict = field(default_factory=dict)  # recorded in summary.json (sweeps)
    start_time: float = float("-inf")
    end_time: float = float("inf")
    window_mode: str = "auto"
    bed_window: BedWindowSettings = field(default_factory=BedWindowSettings)
    variance_floor: float = DEFAULT_VARIANCE_FLOOR


@dataclass
class FirstPass:
    """Per-frame bed surfaces and the time-mean field of the analysed frames."""

    times: np.ndarray
    surfaces: np.ndarray  # [m], one per frame read
    modes: np.ndarray  # [m] sloshing-mode amplitudes of the surface (frames x SLOSHING_MODES)
    late: np.ndarray  # frames after the spin-up (those the window and the mean are taken over)
    time_mean: np.ndarray  # on the source grid

    @property
    def used(self) -> np.ndarray:
        return self.late if self.late.any() else np.ones_like(self.late)


def first_pass(source: FrameSource, settings: AnalysisSettings, desc: str = "") -> FirstPass:
    """Bed surface of every frame in the time range, and <G>_t over those after the spin-up."""
    from tqdm import tqdm

    gas_is_bright = not settings.detection.dark_bubbles
    times, surfaces, modes, late = [], [], [], []
    total_late = total_all = None
    with tqdm(total=source.count, unit="frame", disable=not settings.progress, desc=desc or "surfaces",
              leave=False) as progress:
        for frame in source:
            progress.update()
            if not settings.start_time <= frame.time <= settings.end_time:
                continue
            times.append(frame.time)
            surfaces.append(bed_surface_height(frame, gas_is_bright))
            modes.append(surface_mode_amplitudes(frame, gas_is_bright))
            late.append(frame.time >= settings.spin_up)
            data = frame.data.astype(np.float64)
            total_all = data if total_all is None else total_all + data
            if late[-1]:
                total_late = data.copy() if total_late is None else total_late + data
    if not times:
        raise VibrobedError("missing frames: no frame was read")
    late_array = np.asarray(late, dtype=bool)
    mean = total_late / late_array.sum() if total_late is not None else total_all / len(times)
    return FirstPass(np.asarray(times), np.asarray(surfaces), np.asarray(modes).reshape(len(times), -1),
                     late_array, mean)


#: sloshing: a surface mode comes back with the opposite sign one period on (its lag-T
#: correlation at most this) ...
SLOSHING_MAX_R1T = -0.5
#: ... and its rms is at least this fraction of the mean bed height (and at least 2 pixels): the
#: CFD-DEM beds that slosh reach 40-50 %, a two-fluid bed's weak f/2 surface wave 5 %
SLOSHING_MIN_RMS = 0.10


def _lag_correlation(times: np.ndarray, values: np.ndarray, lag: float, tolerance: float) -> tuple[float | None, int]:
    """Pearson r of values(t) and values(t + lag) over the frames that have a partner."""
    partner = np.searchsorted(times, times + lag - tolerance)
    ok = partner < times.size
    ok[ok] = np.abs(times[partner[ok]] - (times[ok] + lag)) <= tolerance
    a, b = values[ok], values[partner[ok]]
    r = pearson_r(a, b) if a.size >= 3 else float("nan")
    return (None if not np.isfinite(r) else r), int(a.size)


def sloshing_summary(first: FirstPass, period: float | None, pixel_size: float) -> dict:
    """Sloshing diagnostic of the frames after the spin-up: per surface mode, the rms of its
    amplitude and its correlation one and two periods on; ``detected`` when a mode sloshes at f/2."""
    used = first.used
    times, surfaces = first.times[used], first.surfaces[used]
    floor = max(2 * pixel_size, SLOSHING_MIN_RMS * float(np.mean(surfaces))) if surfaces.size else None
    out: dict = {"modes": [], "detected": False, "mode": None, "min_rms": floor, "max_r1T": SLOSHING_MAX_R1T}
    for column, n in enumerate(SLOSHING_MODES):
        amplitude = first.modes[used, column]
        entry = {"n": n, "rms": float(np.sqrt(np.mean(amplitude ** 2))) if amplitude.size else None, "r": {}}
        if period is not None and amplitude.size:
            for name, lag in (("1T", period), ("2T", 2 * period)):
                r, pairs = _lag_correlation(times, amplitude, lag, 1e-3 * period)
                entry["r"][name] = {"mean": r, "pairs": pairs}
            r1 = entry["r"]["1T"]["mean"]
            if entry["rms"] >= floor and r1 is not None and r1 <= SLOSHING_MAX_R1T and not out["detected"]:
                out["detected"], out["mode"] = True, n
        out["modes"].append(entry)
    return out


def lateral_rows_summary(profiles: list[Frame], period: float, settings: AnalysisSettings,
                         window_grid: PixelGrid) -> dict:
    """The rows in the upper bed from the lateral profiles of the frames (frames.lateral_profile):
    their Pearson r one and two periods on (a triangular lattice: r(T) < 0 < r(2T)), the
    dominant lateral wavelength (the spacing of the bubbles in a row) and the median lateral
    shift that best maps a profile onto the one a period later (half the spacing in a lattice)."""
    # the frames' own pairing rules (interpolation, time tolerance) as for the frames' r
    correlator = PeriodicCorrelator(period, (2.0, 1.0), settings.interpolate, settings.time_tolerance,
                                    variance_floor=settings.variance_floor)
    for profile in profiles:
        correlator.push(profile)
    spin_up = settings.spin_up
    r0, r1 = row_band(window_grid)
    size = window_grid.pixel_size
    out: dict = {"band": {"fractions": list(ROW_BAND), "y0": window_grid.to_y(r0) - 0.5 * size,
                          "y1": window_grid.to_y(r1 - 1) + 0.5 * size},
                 "r": correlator.summary(spin_up)["r"], "wavelength": None, "shift_1T": None,
                 "shift_over_wavelength": None, "shift_pairs": 0}
    late = [p for p in profiles if p.time >= spin_up] or profiles
    data = np.array([p.data[0] for p in late], dtype=np.float64)
    data = np.where(np.isfinite(data), data, np.nanmean(data, axis=1, keepdims=True))
    deviation = data - data.mean(axis=1, keepdims=True)
    power = np.mean(np.abs(np.fft.rfft(deviation, axis=1)) ** 2, axis=0)
    columns = data.shape[1]
    if power.size < 2 or not np.isfinite(power[1:]).all() or power[1:].max() <= 0:
        return out
    wavelength = columns * size / (1 + int(np.argmax(power[1:])))
    out["wavelength"] = wavelength
    times = np.array([p.time for p in late])
    partner = np.searchsorted(times, times + period - 1e-3 * period)
    reach = int(min(columns // 2, max(1, round(0.6 * wavelength / size))))
    shifts = []
    for i, j in enumerate(partner):
        if j >= times.size or abs(times[j] - times[i] - period) > 1e-3 * period:
            continue
        a, b = deviation[i], deviation[j]
        score = [np.dot(a[max(0, -k):columns - max(0, k)], b[max(0, k):columns - max(0, -k)]) / (columns - abs(k))
                 for k in range(-reach, reach + 1)]
        shifts.append(abs(int(np.argmax(score)) - reach) * size)
    if shifts:
        out["shift_1T"] = float(np.median(shifts))
        out["shift_over_wavelength"] = out["shift_1T"] / wavelength
        out["shift_pairs"] = len(shifts)
    return out


def window_mode(source: FrameSource, settings: AnalysisSettings) -> str:
    """'bed' or 'full': the settings' mode with 'auto' resolved for this source."""
    if settings.window_mode not in WINDOW_MODES:
        raise VibrobedError(f"unknown window mode '{settings.window_mode}' (choose from {', '.join(WINDOW_MODES)})")
    if settings.window_mode == "auto":
        return "full" if source.window_given else "bed"
    return settings.window_mode


def choose_window(source: FrameSource, settings: AnalysisSettings, first: FirstPass | None) -> Window:
    """The analysis window of the source's frames (see the module text)."""
    mode = window_mode(source, settings)
    surfaces = None if first is None else first.surfaces[first.used]
    stats = None if surfaces is None else {"min": float(surfaces.min()), "mean": float(surfaces.mean()),
                                           "max": float(surfaces.max()), "count": int(surfaces.size)}
    if mode == "full":
        if source.window_given:
            return Window.whole(source.grid, "given", "the window given (--window)", stats)
        return Window.whole(source.grid, "full", "the whole frame (window mode full)", stats)
    if first is None:
        raise VibrobedError("the bed window needs the first pass over the frames")
    where = (f"surfaces of the {int(first.late.sum())} frames after the spin-up" if first.late.any()
             else f"surfaces of all {first.late.size} frames (none after the spin-up)")
    if source.window_given:
        where += ", inside the window given (--window)"
    return bed_window(source.grid, surfaces, settings.bed_window, where)


class _SnapshotPicker:
    """The last ``count`` frames of a chain half a period apart after spin-up (paper Fig. 2B).

    The last ones, not the first: the frames right after the spin-up still carry the start-up,
    and the strip is where a reader looks for the developed pattern.
    """

    def __init__(self, count: int, spacing: float | None, start: float) -> None:
        self.count, self.spacing, self.start = count, spacing, start
        self._kept: deque[tuple[Frame, object]] = deque(maxlen=max(count, 1))
        self._last: float | None = None

    @property
    def kept(self) -> list[tuple[Frame, object]]:
        return list(self._kept) if self.count > 0 else []

    def wants(self, frame: Frame) -> bool:
        if self.count <= 0 or frame.time < self.start:
            return False
        if self._last is None or self.spacing is None:
            return True
        return frame.time - self._last >= self.spacing * (1 - 1e-6) - 1e-12

    def keep(self, frame: Frame, found) -> None:
        self._kept.append((frame, found))
        self._last = frame.time


def run_analysis(source: FrameSource, settings: AnalysisSettings, output: Path, name: str = "") -> dict:
    from tqdm import tqdm

    if settings.correlate and not settings.frequency:
        raise VibrobedError("the correlation needs the vibration frequency: pass --frequency")
    period = 1.0 / settings.frequency if settings.frequency else None
    needs_first = window_mode(source, settings) == "bed" or settings.correlate
    first = first_pass(source, settings, f"{name} surfaces" if name else "") if needs_first else None
    window = choose_window(source, settings, first)
    rows_, cols_ = window.rows, window.columns
    correlator = (PeriodicCorrelator(period, settings.lags_in_periods, settings.interpolate, settings.time_tolerance,
                                     first.time_mean[rows_[0]:rows_[1], cols_[0]:cols_[1]],
                                     settings.variance_floor, lateral=True)
                  if settings.correlate else None)
    statistics = []
    if settings.bubbles:
        for threshold in settings.thresholds:
            detection = replace(settings.detection, gas_threshold=threshold)
            statistics.append(BubbleStatistics(detection, settings.tracking, window.grid.pixel_size, settings.spin_up))
    picker = _SnapshotPicker(settings.snapshots if settings.bubbles else 0,
                             None if period is None else 0.5 * period, settings.spin_up)
    profiles: list[Frame] = []  # lateral profiles of the upper bed (lateral_rows_summary)
    pattern = PatternAutocorrelation(settings.spin_up)
    phases = PhaseFractions(settings.spin_up, settings.thresholds[0])
    birth = RowBirth(RowBirthSettings(period, settings.spin_up)) if period else None
    passage = RowPassage(RowPassageSettings(replace(settings.detection, gas_threshold=settings.thresholds[0]),
                                                    settings.spin_up, period))
    frames_read = 0
    voids: list[dict] = []  # every void of the primary threshold after the spin-up (voids.csv)
    progress = tqdm(total=source.count, unit="frame", disable=not settings.progress, desc=name or "frames",
                    leave=False)
    try:
        for full in source:
            progress.update()
            if not settings.start_time <= full.time <= settings.end_time:
                continue
            surface = None
            if first is not None:
                if frames_read >= first.times.size or abs(first.times[frames_read] - full.time) > 1e-9 * max(
                        1.0, abs(full.time)):
                    raise VibrobedError(f"inconsistent frames: the second reading of the source gave a frame at "
                                        f"t={full.time:g} s the first did not")
                surface = float(first.surfaces[frames_read]) if window.mode == "bed" else None
            frames_read += 1
            frame = full if window.is_whole else full.cropped(window)
            pattern.push(frame)
            phases.push(frame)
            passage.push(frame)
            if birth is not None:
                birth.push(frame)
            if correlator is not None:
                correlator.push(frame)
                profiles.append(lateral_profile(frame))
            if statistics:
                keep = picker.wants(frame)
                found = statistics[0].push(frame, keep_labels=keep, surface_height=surface)
                if frame.time >= settings.spin_up:
                    voids += [{"t": frame.time, "x": x, "y": y, "D": d}
                              for x, y, d in zip(found.x.tolist(), found.y.tolist(), found.diameter.tolist())]
                for extra in statistics[1:]:
                    extra.push(frame, surface_height=surface)
                if keep:
                    picker.keep(full, found)
    finally:
        progress.close()
    if frames_read == 0:
        raise VibrobedError("missing frames: no frame was read")

    output = Path(output)
    output.mkdir(parents=True, exist_ok=True)
    summary: dict = {
        "name": name,
        "source": source.description,
        "grid": source.grid.as_dict(),
        "window": window.as_dict(),
        "frames": frames_read,
        "parameters": {**settings.extra_parameters, "frequency": settings.frequency, "spin_up": settings.spin_up,
                       "eps_s": settings.eps_s},
        "figures": [],
        "code": analysis_stamp(),          # which analysis made these numbers
    }
    if first is not None:
        write_csv(output / "bed_surface.csv",
                  [{"t": t, "surface": h, **{f"a{n}": a for n, a in zip(SLOSHING_MODES, amplitudes)},
                    "after_spin_up": int(late)}
                   for t, h, amplitudes, late in zip(first.times.tolist(), first.surfaces.tolist(),
                                                     first.modes.tolist(), first.late.tolist())])
        summary["sloshing"] = sloshing_summary(first, period, source.grid.pixel_size)
        plots.surface_series(first.times, first.surfaces, {f"a{n}": first.modes[:, k] for k, n in
                                                           enumerate(SLOSHING_MODES)},
                             output / "bed_surface.png", settings.spin_up,
                             window.grid.y1 if window.mode == "bed" else None, f"{name} bed surface".strip())
        summary["figures"].append("bed_surface.png")
    if correlator is not None:
        rows = correlator.rows()
        summary["correlation"] = correlator.summary(settings.spin_up)
        if not rows:
            raise VibrobedError(
                f"missing frames: the run ({frames_read} frames) is shorter than the lag "
                f"{max(settings.lags_in_periods):g} periods"
            )
        summary["lateral_rows"] = lateral_rows_summary(profiles, period, settings, window.grid)
        write_csv(output / "correlation.csv", rows)
        write_json(output / "correlation.json", {**summary["correlation"], "window": summary["window"]})
        plots.correlation_series(rows, output / "correlation.png", settings.spin_up,
                                 f"{name} ({window.mode} window)".strip())
        summary["figures"].append("correlation.png")
    summary["pattern"] = pattern.spacing().as_dict()
    summary["phases"] = phases.summary()
    summary["row_passage"] = passage.summary()
    if passage.times:
        plots.row_passage(np.asarray(passage.times), window.grid.y_centres(), np.array(passage.shares),
                          summary["row_passage"], output / "row_passage.png", period,
                          f"{name} ({window.mode} window)".strip())
        summary["figures"].append("row_passage.png")
    if birth is not None and birth.grid is not None and birth.grid.ny >= 2:
        summary["row_birth"] = birth.summary()
        plots.row_birth(summary["row_birth"], output / "row_birth.png", f"{name} ({window.mode} window)".strip())
        summary["figures"].append("row_birth.png")
    if pattern.frames:
        plots.pattern_map(pattern.mean(), window.grid.pixel_size, summary["pattern"], output / "pattern.png",
                          f"{name} ({window.mode} window)".strip())
        summary["figures"].append("pattern.png")
    if statistics:
        results = [s.summary() for s in statistics]
        primary = results[0]
        summary["bubbles"] = {k: v for k, v in primary.items() if k != "histogram"}
        summary["sensitivity"] = sorted(({k: v for k, v in r.items() if k != "histogram"} for r in results),
                                        key=lambda r: r["gas_threshold"])
        summary["table1"] = table1_row(primary, settings.eps_s)
        write_json(output / "bubbles.json", {"thresholds": results, "window": summary["window"]})
        write_csv(output / "bubble_sizes.csv",
                  [{"D_low": lo, "D_high": hi, "count": c}
                   for lo, hi, c in zip(primary["histogram"]["edges"][:-1], primary["histogram"]["edges"][1:],
                                        primary["histogram"]["counts"])])
        write_csv(output / "table1.csv", [summary["table1"]])
        if voids:
            write_csv(output / "voids.csv", voids)
        plots.bubble_size_histogram(primary["histogram"]["edges"], primary["histogram"]["counts"],
                                    output / "bubble_sizes.png", f"{name} threshold {primary['gas_threshold']:g}")
        summary["figures"].append("bubble_sizes.png")
        if picker.kept:
            plots.snapshot_strip(picker.kept, output / "snapshots.png", name, window)
            summary["figures"].append("snapshots.png")
            summary["snapshot_times"] = [frame.time for frame, _ in picker.kept]
    write_json(output / SUMMARY_NAME, summary)
    return summary
