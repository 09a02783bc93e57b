"""vibroBed: one streaming pass over a run's frames -> correlation, bubbles, figures, summaries.

Used by ``vibrobed analyse`` (everything), ``correlate`` and ``bubbles``.  Frames
are read once; the correlator keeps the frames within the largest lag, the
bubble statistics keep running sums, and the snapshot strip keeps a handful
of frames: memory is independent of the run length.

License: GPL-3.0-or-later
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

from . import plots
from .bubbles import BubbleStatistics, DetectionSettings, TrackingSettings, table1_row
from .correlation import PeriodicCorrelator
from .errors import VibrobedError
from .frames import Frame
from .report import SUMMARY_NAME, write_csv, write_json
from .sources import FrameSource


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


class _SnapshotPicker:
    """Keeps up to ``count`` frames after spin-up, half a period apart (paper Fig. 2B)."""

    def __init__(self, count: int, spacing: float | None, start: float) -> None:
        self.count, self.spacing, self.start = count, spacing, start
        self.kept: list[tuple[Frame, object]] = []
        self._last: float | None = None

    def wants(self, frame: Frame) -> bool:
        if len(self.kept) >= self.count or frame.time < self.start:
            return False
        if self._last is None or self.spacing is None:
            return True
        return frame.time - self._last >= self.spacing * (1 - 1e-6) - 1e-12

    def keep(self, frame: Frame, found) -> None:
        self.kept.append((frame, found))
        self._last = frame.time


def run_analysis(source: FrameSource, settings: AnalysisSettings, output: Path, name: str = "") -> dict:
    from tqdm import tqdm

    if settings.correlate and not settings.frequency:
        raise VibrobedError("the correlation needs the vibration frequency: pass --frequency")
    period = 1.0 / settings.frequency if settings.frequency else None
    correlator = (PeriodicCorrelator(period, settings.lags_in_periods, settings.interpolate, settings.time_tolerance)
                  if settings.correlate else None)
    statistics = []
    if settings.bubbles:
        for threshold in settings.thresholds:
            detection = replace(settings.detection, gas_threshold=threshold)
            statistics.append(BubbleStatistics(detection, settings.tracking, source.grid.pixel_size, settings.spin_up))
    picker = _SnapshotPicker(settings.snapshots if settings.bubbles else 0,
                             None if period is None else 0.5 * period, settings.spin_up)
    frames_read = 0
    progress = tqdm(total=source.count, unit="frame", disable=not settings.progress, desc=name or "frames",
                    leave=False)
    try:
        for frame in source:
            progress.update()
            if not settings.start_time <= frame.time <= settings.end_time:
                continue
            frames_read += 1
            if correlator is not None:
                correlator.push(frame)
            if statistics:
                keep = picker.wants(frame)
                found = statistics[0].push(frame, keep_labels=keep)
                for extra in statistics[1:]:
                    extra.push(frame)
                if keep:
                    picker.keep(frame, found)
    finally:
        progress.close()
    if frames_read == 0:
        raise VibrobedError("missing frames: no frame was read")

    output = Path(output)
    summary: dict = {
        "name": name,
        "source": source.description,
        "grid": source.grid.as_dict(),
        "frames": frames_read,
        "parameters": {**settings.extra_parameters, "frequency": settings.frequency, "spin_up": settings.spin_up,
                       "eps_s": settings.eps_s},
        "figures": [],
    }
    if correlator is not None:
        rows = correlator.rows()
        summary["correlation"] = correlator.summary(settings.spin_up)
        if not rows:
            raise VibrobedError(
                f"missing frames: the run ({frames_read} frames) is shorter than the lag "
                f"{max(settings.lags_in_periods):g} periods"
            )
        write_csv(output / "correlation.csv", rows)
        write_json(output / "correlation.json", summary["correlation"])
        plots.correlation_series(rows, output / "correlation.png", settings.spin_up, name)
        summary["figures"].append("correlation.png")
    if statistics:
        results = [s.summary() for s in statistics]
        primary = results[0]
        summary["bubbles"] = {k: v for k, v in primary.items() if k != "histogram"}
        summary["sensitivity"] = sorted(({k: v for k, v in r.items() if k != "histogram"} for r in results),
                                        key=lambda r: r["gas_threshold"])
        summary["table1"] = table1_row(primary, settings.eps_s)
        write_json(output / "bubbles.json", {"thresholds": results})
        write_csv(output / "bubble_sizes.csv",
                  [{"D_low": lo, "D_high": hi, "count": c}
                   for lo, hi, c in zip(primary["histogram"]["edges"][:-1], primary["histogram"]["edges"][1:],
                                        primary["histogram"]["counts"])])
        write_csv(output / "table1.csv", [summary["table1"]])
        plots.bubble_size_histogram(primary["histogram"]["edges"], primary["histogram"]["counts"],
                                    output / "bubble_sizes.png", f"{name} threshold {primary['gas_threshold']:g}")
        summary["figures"].append("bubble_sizes.png")
        if picker.kept:
            plots.snapshot_strip(picker.kept, output / "snapshots.png", name)
            summary["figures"].append("snapshots.png")
    write_json(output / SUMMARY_NAME, summary)
    return summary
