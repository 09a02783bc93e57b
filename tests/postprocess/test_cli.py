"""vibroBed tests: the `vibrobed` command end to end on synthetic cases, and its error messages.

License: GPL-3.0-or-later
"""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from synthetic import HeavingBed, Lattice, bed_frame, heaving_frames, random_centres
from vtk_cases import write_frames_case, write_vtkwrite_series
from vibrobed.cli import main
from vibrobed.frames import PixelGrid

CELL = 0.0025
LATTICE = Lattice()


def _write_lattice_case(case: Path, periods: float = 8, per_period: int = 10, frequency: float | None = 5.0) -> Path:
    """A case folder with vtkWrite-like output of the synthetic triangular lattice."""
    grid = PixelGrid(0.0, 0.2, 0.0, 0.35, CELL)  # pixel centres = cell centres
    times = [k * LATTICE.period / per_period for k in range(int(periods * per_period) + 1)]
    frames = (bed_frame(grid, LATTICE.centres(t, 0.2), LATTICE.diameter, t) for t in times)
    return write_frames_case(case, frames, frequency)


@pytest.fixture(scope="module")
def lattice_case(tmp_path_factory):
    return _write_lattice_case(tmp_path_factory.mktemp("cases") / "lattice")


def test_analyse_case_finds_frames_and_frequency(lattice_case, tmp_path, capsys):
    output = tmp_path / "analysis"
    code = main(["analyse", str(lattice_case), "--output", str(output), "--pixel-size", str(CELL),
                 "--spin-up", "1.0", "--quiet"])
    assert code == 0, capsys.readouterr().err
    summary = json.loads((output / "summary.json").read_text())
    assert summary["parameters"]["frequency"] == 5.0  # read from constant/frameMotionProperties
    r = summary["correlation"]["r"]
    assert r["2T"]["mean"] > 0.999 and r["1T"]["mean"] < r["2T"]["mean"] - 0.15
    bubbles = summary["bubbles"]
    assert bubbles["D_b"]["mean"] == pytest.approx(0.02, abs=CELL)
    assert bubbles["lambda_H"]["mean"] == pytest.approx(0.05, abs=CELL)
    assert bubbles["lambda_V"]["mean"] == pytest.approx(0.06, abs=CELL)
    assert bubbles["u_b"]["mean"] == pytest.approx(0.3, rel=0.02)
    assert [s["gas_threshold"] for s in summary["sensitivity"]] == [0.7, 0.8, 0.85]
    for name in ("correlation.csv", "correlation.png", "bubbles.json", "table1.csv", "snapshots.png",
                 "bubble_sizes.png", "bubble_sizes.csv"):
        assert (output / name).stat().st_size > 0, name
    rows = (output / "correlation.csv").read_text().splitlines()
    assert rows[0] == "t,r_2T,r_1T,rf_2T,rf_1T,rl_2T,rl_1T" and len(rows) == 1 + 71  # pairs at lag T: 81 frames - 10
    # A second run may not overwrite the first one's results ...
    code = main(["analyse", str(lattice_case), "--output", str(output), "--quiet"])
    assert code == 1 and "already holds results" in capsys.readouterr().err
    # ... unless asked to; the default spin-up is 5 periods.
    assert main(["analyse", str(lattice_case), "--output", str(output), "--quiet", "--overwrite",
                 "--pixel-size", "0.005"]) == 0
    assert json.loads((output / "summary.json").read_text())["parameters"]["spin_up"] == pytest.approx(1.0)


def test_correlate_bubbles_plot_and_report(lattice_case, tmp_path, capsys):
    for frequency in (5.0, 4.0):
        code = main(["correlate", str(lattice_case), "--frequency", str(frequency), "--pixel-size", "0.005",
                     "--output", str(tmp_path / f"f{frequency:g}"), "--quiet", "--spin-up", "1",
                     "--time-tolerance", "1e-6", "--interpolate", "--param", f"amplitude={frequency / 1000}",
                     "--param", "model=GuoBoyce"])
        assert code == 0, capsys.readouterr().err
    r5 = json.loads((tmp_path / "f5" / "summary.json").read_text())["correlation"]["r"]["2T"]["mean"]
    r4 = json.loads((tmp_path / "f4" / "summary.json").read_text())["correlation"]["r"]["2T"]["mean"]
    assert r5 > 0.999 and r4 < r5 - 0.1  # the wrong period breaks the repetition
    assert main(["plot", "sweep", str(tmp_path / "f5"), str(tmp_path / "f4"), "--parameter", "frequency",
                 "--output", str(tmp_path / "sweep.png")]) == 0
    points = json.loads((tmp_path / "sweep.json").read_text())["points"]
    assert sorted(p["parameter"] for p in points) == [4.0, 5.0]
    assert (tmp_path / "sweep.png").stat().st_size > 0 and (tmp_path / "sweep.csv").exists()
    # Both lags, and the peak: at 5 Hz (the lattice's own period), on the edge of a two-point sweep.
    capsys.readouterr()
    assert main(["plot", "sweep", str(tmp_path / "f4"), str(tmp_path / "f5"), "--parameter", "frequency",
                 "--lag", "2T", "1T", "--output", str(tmp_path / "sweep2.png")]) == 0
    swept = json.loads((tmp_path / "sweep2.json").read_text())
    assert swept["lags"] == ["2T", "1T"] and swept["peak"]["parameter"] == 5.0 and not swept["peak"]["interior"]
    assert [p["parameter"] for p in swept["points"]] == [4.0, 5.0]
    assert swept["points"][1]["r_2T_mean"] == pytest.approx(r5) and "r_1T_mean" in swept["points"][0]
    assert "peaks at frequency = 5" in capsys.readouterr().out
    # A sweep grows from an earlier sweep's JSON by a new run: the same points as from the folders.
    assert main(["plot", "sweep", str(tmp_path / "f5"), "--parameter", "frequency", "--lag", "2T", "1T",
                 "--output", str(tmp_path / "one.png")]) == 0
    assert main(["plot", "sweep", str(tmp_path / "one.json"), str(tmp_path / "f4"), "--parameter", "frequency",
                 "--lag", "2T", "1T", "--output", str(tmp_path / "grown.png")]) == 0
    assert json.loads((tmp_path / "grown.json").read_text())["points"] == swept["points"]
    capsys.readouterr()
    assert main(["plot", "sweep", str(tmp_path / "one.json"), "--parameter", "amplitude",
                 "--output", str(tmp_path / "wrong.png")]) == 1
    assert "a sweep over 'frequency', not 'amplitude'" in capsys.readouterr().err
    assert main(["plot", "sweep", str(tmp_path / "sweep.json"), str(tmp_path / "f4"), "--parameter", "frequency",
                 "--lag", "1T", "--output", str(tmp_path / "wrong.png")]) == 1
    assert "has no r(1T)" in capsys.readouterr().err
    assert main(["plot", "sweep", str(tmp_path / "f5"), str(tmp_path / "f4"), "--parameter", "amplitude",
                 "--output", str(tmp_path / "amplitude.png")]) == 0
    points = json.loads((tmp_path / "amplitude.json").read_text())["points"]
    assert sorted(p["parameter"] for p in points) == [0.004, 0.005]
    assert main(["correlate", str(lattice_case), "--frequency", "5", "-o", str(tmp_path / "bad"), "-q",
                 "--param", "amplitude"]) == 1
    assert "NAME=VALUE" in capsys.readouterr().err
    assert main(["plot", "rt", str(tmp_path / "f5"), "--output", str(tmp_path / "rt.png")]) == 0
    code = main(["bubbles", str(lattice_case), "--pixel-size", "0.0025", "--output", str(tmp_path / "b"),
                 "--quiet", "--frequency", "5", "--spin-up", "1"])
    assert code == 0
    assert main(["plot", "histogram", str(tmp_path / "b"), "--output", str(tmp_path / "h.png")]) == 0
    assert main(["report", str(tmp_path / "f5"), str(tmp_path / "b"), "--output", str(tmp_path / "r.md")]) == 0
    report = (tmp_path / "r.md").read_text()
    assert "| f5 |" in report and "| b |" in report and "snapshots.png" in report
    assert main(["report", str(tmp_path / "f5"), "--output", str(tmp_path / "r.md")]) == 1
    assert "exists" in capsys.readouterr().err


def test_lag_scan_finds_the_repeat_time_whatever_the_assumed_frequency(lattice_case, heaving_case, tmp_path,
                                                                      capsys):
    # The lattice repeats every 0.4 s: after 2T at 5 Hz, after 1.6T when its frames are read at 4 Hz
    # (T = 0.25 s is not a whole number of its 0.02 s frames: those pairs are interpolated).
    scans = {"f5": ("5", ["0.5", "1", "1.5", "2", "3", "4"]),
             "f4": ("4", ["0.4", "0.8", "1", "1.2", "1.4", "1.6", "1.8", "2", "3.2"])}
    for name, (frequency, lags) in scans.items():
        assert main(["correlate", str(lattice_case), "--frequency", frequency, "--pixel-size", "0.005",
                     "--spin-up", "0.4", "--time-tolerance", "1e-6", "--interpolate", "--lags", *lags,
                     "-o", str(tmp_path / name), "-q"]) == 0, capsys.readouterr().err
    # Independent random bubbles in every frame of a heaving bed: nothing repeats.
    assert main(["correlate", str(heaving_case), "--frequency", "5", "--pixel-size", str(CELL), "--spin-up", "0.6",
                 "--lags", "0.5", "1", "1.5", "2", "3", "-o", str(tmp_path / "chaos"), "-q"]) == 0
    capsys.readouterr()
    assert main(["plot", "lags", str(tmp_path / "f5"), str(tmp_path / "f4"), str(tmp_path / "chaos"),
                 "-o", str(tmp_path / "lags.png")]) == 0
    out = capsys.readouterr().out
    f5, f4, chaos = json.loads((tmp_path / "lags.json").read_text())["runs"]
    assert f5["lags"] == pytest.approx([0.5, 1, 1.5, 2, 3, 4]) and f5["rf_mean"][3] > 0.95
    assert f5["repeat"]["lag"] == pytest.approx(2.0)  # not 4T, where it repeats as well
    assert f4["repeat"]["lag"] == pytest.approx(1.6)
    for run in (f5, f4):
        assert run["repeat"]["frequency"] == pytest.approx(2.5) and run["repeat"]["seconds"] == pytest.approx(0.4)
    assert chaos["repeat"] is None and max(abs(v) for v in chaos["rf_mean"][1:]) < 0.1
    assert f5["label"] != f4["label"]  # the same case name twice: told apart by their folders
    assert "repeats best after 2 T = 0.4 s (2.5 Hz" in out and "repeats best after 1.6 T = 0.4 s" in out
    assert "heaving: no repeat found" in out
    assert len((tmp_path / "lags.csv").read_text().splitlines()) == 1 + 6 + 9 + 5
    assert (tmp_path / "lags.png").stat().st_size > 0
    # One lag is no scan.
    assert main(["correlate", str(lattice_case), "--frequency", "5", "--pixel-size", "0.005", "--spin-up", "0.4",
                 "--lags", "2", "-o", str(tmp_path / "one"), "-q"]) == 0
    capsys.readouterr()
    assert main(["plot", "lags", str(tmp_path / "one"), "-o", str(tmp_path / "one.png")]) == 1
    assert "a lag scan needs several" in capsys.readouterr().err


@pytest.fixture(scope="module")
def heaving_case(tmp_path_factory):
    """Chaotic bubbles in a 0.12 m bed (heaving +-10 mm at 5 Hz, starting 30 mm lower) in a 0.30 m
    domain, as VTK frames of a case folder."""
    grid = PixelGrid(0.0, 0.2, 0.0, 0.30, CELL)
    bed = HeavingBed()
    times = [k * bed.period / 10 for k in range(81)]
    case = tmp_path_factory.mktemp("cases") / "heaving"
    return write_frames_case(case, heaving_frames(grid, bed, times, random_centres(grid, bed, 8)), 5.0)


def test_analyse_defaults_to_the_bed_window(heaving_case, tmp_path, capsys):
    common = ["--pixel-size", str(CELL), "--spin-up", "0.6", "--quiet", "--sensitivity"]
    assert main(["analyse", str(heaving_case), "-o", str(tmp_path / "bed"), *common]) == 0
    out = capsys.readouterr().out
    assert "window (bed) x 0..0.2 m, y 0.005.." in out and "bed surface y = " in out
    assert "fluctuation r(2T) = " in out
    bed = json.loads((tmp_path / "bed" / "summary.json").read_text())
    window = bed["window"]
    assert window["mode"] == "bed" and window["y0"] == pytest.approx(2 * CELL)
    assert HeavingBed().lowest_after_transient - 3 * CELL - 1e-9 <= window["y1"] <= HeavingBed(
    ).lowest_after_transient - 2 * CELL + 1e-9
    assert window["surface"]["mean"] == pytest.approx(0.12, abs=CELL)
    r_bed = bed["correlation"]["r"]["2T"]["mean"]
    assert abs(r_bed) < 0.1 and abs(bed["correlation"]["r_fluctuation"]["2T"]["mean"]) < 0.1
    for name in ("snapshots.png", "bed_surface.csv", "correlation.png"):
        assert (tmp_path / "bed" / name).stat().st_size > 0, name
    assert json.loads((tmp_path / "bed" / "correlation.json").read_text())["window"]["mode"] == "bed"
    assert main(["analyse", str(heaving_case), "-o", str(tmp_path / "full"), "--window-mode", "full", *common]) == 0
    full = json.loads((tmp_path / "full" / "summary.json").read_text())
    assert full["window"]["mode"] == "full" and full["correlation"]["r"]["2T"]["mean"] > 0.6
    print(f"CLI heaving case r(2T): bed window {r_bed:.3f}, whole domain {full['correlation']['r']['2T']['mean']:.3f}")
    # --window overrides; with --window-mode bed the bed window is searched inside it.
    assert main(["correlate", str(heaving_case), "-o", str(tmp_path / "given"), "--window", "0.05", "0.15", "0.02",
                 "0.1", *common[:-1]]) == 0
    given = json.loads((tmp_path / "given" / "summary.json").read_text())["window"]
    assert given["mode"] == "given" and [given[k] for k in ("x0", "x1", "y0", "y1")] == pytest.approx(
        [0.05, 0.15, 0.02, 0.1])
    assert main(["bubbles", str(heaving_case), "-o", str(tmp_path / "margins"), "--surface-margin", "0.01",
                 "--distributor-margin", "0.02", "--wall-margin", "0.005", "--frequency", "5", *common]) == 0
    margins = json.loads((tmp_path / "margins" / "summary.json").read_text())
    assert [margins["window"][k] for k in ("x0", "x1", "y0")] == pytest.approx([0.005, 0.195, 0.02])
    assert margins["window"]["y1"] <= HeavingBed().lowest_after_transient - 0.01 + 1e-9
    assert margins["bubbles"]["free_surface_height"]["mean"] == pytest.approx(0.12, abs=CELL)
    # A bed too shallow for the margins: one line, exit code 1.
    assert main(["analyse", str(heaving_case), "-o", str(tmp_path / "shallow"), "--surface-margin", "0.1",
                 *common]) == 1
    err = capsys.readouterr().err
    assert "bed too shallow for a window" in err and len(err.strip().splitlines()) == 1


def test_theory_command_prints_table_and_json(capsys):
    assert main(["theory", "--Db", "0.02", "--eps", "0.63", "--h1c", "0.041", "--json", "-"]) == 0
    out = capsys.readouterr().out
    content = json.loads(out[out.index("{"):])
    assert content["u_b_star"] == pytest.approx(0.71 * np.sqrt(9.81 * 0.02))
    assert content["f_rc_star"] == pytest.approx(5.167, abs=1e-3) and "h_1c_star" in out
    assert main(["theory", "--table1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[2].split()[-6:] == ["0.29", "0.29", "5.05", "5.05", "35", "35"]


def test_frictional_curves_plot(tmp_path, capsys):
    alpha = np.linspace(0.45, 0.62, 50)
    for model, scale in (("GuoBoyce", 1.0), ("SrivastavaSundaresan", 0.1)):
        pf = np.where(alpha > 0.5, scale * 0.05 * (alpha - 0.5) ** 2 / (0.63 - alpha) ** 5, 0.0)
        lines = [f"# model: {model}", "# gammaDot: 1", "alpha,Pc,Pf,PfPrime,nuf,muf"]
        lines += [f"{a},{p},{p},{p},{1e-3},{2.5}" for a, p in zip(alpha, pf)]
        (tmp_path / f"{model}.csv").write_text("\n".join(lines) + "\n")
    assert main(["plot", "frictional", str(tmp_path / "GuoBoyce.csv"), str(tmp_path / "SrivastavaSundaresan.csv"),
                 "--output", str(tmp_path / "fig6g.png")]) == 0
    described = json.loads((tmp_path / "fig6g.json").read_text())["curves"]
    assert [c["metadata"]["model"] for c in described] == ["GuoBoyce", "SrivastavaSundaresan"]
    assert described[0]["Pf_max"] > described[1]["Pf_max"]
    (tmp_path / "bad.csv").write_text("# model: x\nalpha,Pf\n0.5,1\n")
    assert main(["plot", "frictional", str(tmp_path / "bad.csv"), "--output", str(tmp_path / "bad.png")]) == 1
    assert "header lacks column(s) Pc" in capsys.readouterr().err


@pytest.fixture
def small_case(tmp_path):
    case = tmp_path / "small"
    write_vtkwrite_series(case, [0.0, 0.1, 0.2, 0.3, 0.4, 0.5])
    return case


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--window", "1.0", "1.1", "1.0", "1.1", "--pixel-size", "0.01"], "empty window"),
        (["--window", "0", "0.2", "0", "0.2", "--pixel-size", "0.003"], "inconsistent pixel spacing"),
        (["--window", "0.1", "0.1", "0", "0.2"], "empty window"),
        (["--field", "alpha.air"], "unknown field name 'alpha.air'"),
        (["--frequency", "4.1"], "needs a frame at"),
        (["--frequency", "-5"], "--frequency must be positive"),
        (["--threshold", "1.5"], "threshold must lie in (0, 1)"),
    ],
)
def test_bad_input_gives_one_line_message_and_exit_code_1(small_case, tmp_path, capsys, extra, message):
    args = ["analyse", str(small_case), "--output", str(tmp_path / "out"), "--quiet", "--pixel-size", "0.01"]
    if "--frequency" not in extra:
        args += ["--frequency", "5"]
    code = main(args + extra)
    err = capsys.readouterr().err
    assert code == 1
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_missing_frames_corrupt_file_and_missing_frequency(small_case, tmp_path, capsys):
    out = str(tmp_path / "o")
    assert main(["correlate", str(tmp_path / "nowhere"), "--frequency", "5", "-o", out]) == 1
    assert "missing frames" in capsys.readouterr().err
    assert main(["correlate", str(small_case), "-o", out, "--quiet"]) == 1
    assert "no --frequency given" in capsys.readouterr().err
    vtu = next((small_case / "postProcessing").rglob("internal.vtu"))
    vtu.write_bytes(b"\x00garbage" * 10)
    assert main(["correlate", str(small_case), "--frequency", "5", "-o", out, "--quiet", "--overwrite"]) == 1
    assert "corrupt VTK file" in capsys.readouterr().err
    shutil.rmtree(small_case / "postProcessing")
    assert main(["correlate", str(small_case), "--frequency", "5", "-o", out, "--overwrite"]) == 1
    assert "missing frames" in capsys.readouterr().err


def test_console_script_help_and_usage_errors(tmp_path):
    exe = Path(sys.executable).parent / "vibrobed"
    for command in ("analyse", "correlate", "bubbles", "theory", "plot", "report"):
        result = subprocess.run([str(exe), command, "--help"], capture_output=True, text=True)
        assert result.returncode == 0 and "usage: vibrobed " + command in result.stdout
    result = subprocess.run([str(exe), "analyse", str(tmp_path)], capture_output=True, text=True)
    assert result.returncode == 2 and "--output" in result.stderr
    result = subprocess.run([str(exe), "analyse", str(tmp_path / "x"), "-o", str(tmp_path / "o")],
                            capture_output=True, text=True)
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith("vibrobed analyse: error: missing frames")


def test_bubbles_from_liggghts_dumps(tmp_path, capsys):
    from vtk_cases import write_liggghts_dump

    # 1 mm particles on a 1 mm lattice, 10 layers in a 10 mm slab (alpha = pi/6), with a
    # 20 mm hole rising 3 mm per dump (1000 steps of 1e-5 s): u_b = 0.3 m/s.
    axes = (np.arange(0.0005, 0.1, 0.001), np.arange(0.0005, 0.08, 0.001), np.arange(0.0005, 0.01, 0.001))
    points = np.column_stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")])
    dumps = tmp_path / "post"
    dumps.mkdir()
    for k in range(6):
        keep = np.hypot(points[:, 0] - 0.05, points[:, 1] - (0.02 + 0.003 * k)) > 0.01
        write_liggghts_dump(dumps / f"dump{1000 * k}.vtk", points[keep], np.full(keep.sum(), 0.0005))
    code = main(["bubbles", str(dumps), "--dem-timestep", "1e-5", "--window", "0", "0.1", "0", "0.1",
                 "--pixel-size", "0.002", "--threshold", "0.7", "--sensitivity", "-o", str(tmp_path / "out"), "-q"])
    assert code == 0, capsys.readouterr().err
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())["bubbles"]
    assert summary["D_b"]["mean"] == pytest.approx(0.02, abs=0.002)
    assert summary["u_b"]["mean"] == pytest.approx(0.3, rel=0.02)
    assert summary["free_surface_height"]["mean"] == pytest.approx(0.08, abs=0.002)
    assert main(["bubbles", str(dumps), "--dem-timestep", "1e-5", "-o", str(tmp_path / "o2"), "-q"]) == 1
    assert "need --window" in capsys.readouterr().err


def test_camera_images_bright_bubbles(tmp_path, capsys):
    import cv2

    folder = tmp_path / "images"
    folder.mkdir()
    for k in range(4):
        image = np.full((400, 200), 60, np.uint8)  # dark bed, 0.5 mm per camera pixel
        image[:80] = 230  # bright freeboard at the top of the picture
        cv2.circle(image, (100, 300 - 10 * k), 24, 220, -1)  # radius 24 px = 12 mm
        cv2.imwrite(str(folder / f"frame_{k:04d}.png"), image)
    code = main(["bubbles", str(folder), "--camera-pixel-size", "5e-4", "--fps", "100", "-o", str(tmp_path / "o"),
                 "-q", "--sensitivity"])
    assert code == 0, capsys.readouterr().err
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())["bubbles"]
    assert summary["D_b"]["count"] == 4
    assert summary["D_b"]["mean"] == pytest.approx(0.024, abs=5e-4)  # within one camera pixel
    assert summary["free_surface_height"]["mean"] == pytest.approx(0.16, abs=1e-3)
    assert main(["bubbles", str(folder), "--camera-pixel-size", "5e-4", "-o", str(tmp_path / "o3"), "-q"]) == 1
    assert "need --fps" in capsys.readouterr().err
