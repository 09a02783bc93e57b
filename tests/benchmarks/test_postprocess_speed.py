"""vibroBed benchmark: speed and memory of the post-processing (figures, not pass/fail).

Frames of 400 x 700 pixels (0.2 x 0.35 m at 0.5 mm) of the synthetic
triangular lattice; targets: >= 500 frames/s for r, >= 100 frames/s
for bubble statistics, memory flat in the number of frames.  VTK reading
(vtkWrite-like multiblock files sampled onto the pixel grid) is timed apart.
Run: tests/run --benchmarks, or pytest -m benchmark -s tests/benchmarks/test_postprocess_speed.py

License: GPL-3.0-or-later
"""

from __future__ import annotations

import sys
import time
import tracemalloc
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "postprocess"))

from synthetic import Lattice, lattice_frames  # noqa: E402
from vtk_cases import write_vtkwrite_series  # noqa: E402
from vibrobed import readers  # noqa: E402
from vibrobed.bubbles import BubbleStatistics, DetectionSettings, TrackingSettings  # noqa: E402
from vibrobed.correlation import PeriodicCorrelator  # noqa: E402
from vibrobed.frames import Frame, PixelGrid  # noqa: E402

GRID = PixelGrid(0.0, 0.2, 0.0, 0.35, 5e-4)  # 400 x 700 pixels
LATTICE = Lattice()
PER_PERIOD = 20
FRAMES = 1000


@pytest.fixture(scope="module")
def pool():
    """Two periods of distinct frames (after the rows filled the bed); the lattice repeats with 2T."""
    frames = list(lattice_frames(LATTICE, GRID, PER_PERIOD, 6))
    return [f.data for f in frames[-2 * PER_PERIOD:]]


def _stream(pool, count):
    dt = LATTICE.period / PER_PERIOD
    for k in range(count):
        yield Frame(pool[k % len(pool)], k * dt, GRID)


def _report(label: str, value: float, unit: str) -> None:
    print(f"BENCHMARK {label}: {value:.4g} {unit}")


def _run_correlation(pool, count):
    correlator = PeriodicCorrelator(LATTICE.period, (2.0, 1.0))
    for frame in _stream(pool, count):
        correlator.push(frame)
    return correlator


def _run_bubbles(pool, count, thresholds=(0.8,)):
    stats = [BubbleStatistics(DetectionSettings(gas_threshold=t), TrackingSettings(), GRID.pixel_size) for t in thresholds]
    for frame in _stream(pool, count):
        for s in stats:
            s.push(frame)
    return [s.summary() for s in stats]


def _peak_mib(function, *args) -> float:
    tracemalloc.start()
    function(*args)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


@pytest.mark.benchmark
def test_correlation_speed_and_memory(pool):
    start = time.perf_counter()
    correlator = _run_correlation(pool, FRAMES)
    elapsed = time.perf_counter() - start
    _report("r (lags 2T and T), 400x700 frames", FRAMES / elapsed, "frames/s")
    r = correlator.summary(1.0)["r"]
    _report("r(2T) of the lattice", r["2T"]["mean"], "")
    small, large = _peak_mib(_run_correlation, pool, 250), _peak_mib(_run_correlation, pool, FRAMES)
    _report("r peak traced memory, 250 frames", small, "MiB")
    _report("r peak traced memory, 1000 frames", large, "MiB")
    assert r["2T"]["count"] > 0


@pytest.mark.benchmark
def test_bubble_statistics_speed_and_memory(pool):
    start = time.perf_counter()
    summary = _run_bubbles(pool, FRAMES)[0]
    elapsed = time.perf_counter() - start
    _report("bubble statistics (1 threshold), 400x700 frames", FRAMES / elapsed, "frames/s")
    start = time.perf_counter()
    _run_bubbles(pool, 300, (0.7, 0.8, 0.85))
    _report("bubble statistics (3 thresholds), 400x700 frames", 300 / (time.perf_counter() - start), "frames/s")
    small, large = _peak_mib(_run_bubbles, pool, 250), _peak_mib(_run_bubbles, pool, FRAMES)
    _report("bubbles peak traced memory, 250 frames", small, "MiB")
    _report("bubbles peak traced memory, 1000 frames", large, "MiB")
    _report("bubbles D_b", 1000 * summary["D_b"]["mean"], "mm")
    assert summary["D_b"]["count"] > 0


@pytest.mark.benchmark
def test_vtk_reading_speed(tmp_path):
    from vtk_cases import slab_mesh

    count = 40
    mesh = slab_mesh(0.2, 0.35, 0.0025)  # 80 x 140 cells, as a 2.5 mm TFM mesh
    series = write_vtkwrite_series(tmp_path / "case", [0.01 * k for k in range(count)], mesh=mesh)
    timed = readers.vtk_timed_files(series)
    stream = readers.openfoam_frames(timed, "alpha.particles", GRID)
    start = time.perf_counter()
    first = next(stream)  # includes locating the 280000 pixel centres in the mesh (once per run)
    setup = time.perf_counter() - start
    start = time.perf_counter()
    frames = 1 + sum(1 for _ in stream)
    elapsed = time.perf_counter() - start
    _report("VTK first frame incl. pixel->cell map (11200 cells -> 280000 pixels)", setup, "s")
    _report("VTK reading + sampling after the first frame, 400x700 pixels", (frames - 1) / elapsed, "frames/s")
    assert frames == count and first.data.shape == GRID.shape
