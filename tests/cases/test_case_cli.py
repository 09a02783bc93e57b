"""vibroBed: the ``vibrobed-case`` command line: one handler per command and its exit codes.

0 success, 1 bad input data (parameter file, the user's folders, SLURM), 2 usage (argparse);
130 (interrupted) is checked on a sweep in test_sweep.py. The messages themselves are checked in test_params.py, test_sweep.py and
tests/badinput; here each error class is provoked for real and its exit code and one-line,
traceback-free report checked.

License: GPL-3.0-or-later
"""
from __future__ import annotations

from pathlib import Path

import pytest

from vibrobed_cases import cli
from vibrobed_cases.cli import build_parser, main
from vibrobed_cases.schema import markdown_reference

EXAMPLE = Path(__file__).resolve().parents[2] / "cases" / "examples" / "vibratedBed.toml"


@pytest.mark.parametrize("argv, handler", [
    (["new", "p.toml", "-o", "c"], "cmd_new"),
    (["check", "p.toml"], "cmd_check"),
    (["sweep", "s.toml"], "cmd_sweep"),
    (["status", "d"], "cmd_status"),
    (["umf", "p.toml"], "cmd_umf"),
    (["schema"], "cmd_schema"),
    (["example"], "cmd_example"),
])
def test_every_command_has_its_handler(argv, handler):
    assert build_parser().parse_args(argv).handler is getattr(cli, handler)


def test_schema_and_example_print_their_text(capsys):
    assert main(["schema"]) == 0
    assert capsys.readouterr().out == markdown_reference() + "\n"
    assert main(["example"]) == 0
    assert capsys.readouterr().out == EXAMPLE.read_text()


def test_check_succeeds_on_the_example(capsys):
    assert main(["check", str(EXAMPLE)]) == 0
    assert capsys.readouterr().out.startswith(f"{EXAMPLE}: valid\n")


def test_check_names_the_numerics_and_the_seed_a_two_fluid_case_takes(capsys):
    assert main(["check", str(EXAMPLE)]) == 0
    line = next(l for l in capsys.readouterr().out.splitlines() if "numerics" in l)
    assert "momentum on faces" in line and "both phases > 0.01" in line
    assert "alpha_init +- 0.02 (seed 1)" in line
    assert main(["check", str(EXAMPLE), "--set", "numerics.face_momentum=false",
                 "--set", "numerics.ur_courant_min_alpha=0",
                 "--set", "perturbation.alpha_amplitude=0"]) == 0
    line = next(l for l in capsys.readouterr().out.splitlines() if "numerics" in l)
    assert "cell-centred" in line and "every face" in line and line.endswith("initial bed uniform")


def _bad_parameter_file(tmp_path: Path) -> list[str]:
    bad = tmp_path / "bad.toml"
    bad.write_text("[flow]\nU_Umf = 0\n")
    return ["check", str(bad)]


def _existing_foreign_folder(tmp_path: Path) -> list[str]:
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("not a case\n")
    return ["new", str(EXAMPLE), "-o", str(tmp_path / "mine"), "-q"]


def _folder_without_cases(tmp_path: Path) -> list[str]:
    (tmp_path / "empty").mkdir()
    return ["status", str(tmp_path / "empty")]


def _plateau_tolerance_out_of_range(tmp_path: Path) -> list[str]:
    # refused before any column is written or run
    return ["umf", str(EXAMPLE), "-o", str(tmp_path / "umf"), "--plateau-tolerance", "1.5"]


@pytest.mark.parametrize("make_argv, words", [
    (_bad_parameter_file, ["vibrobed-case: invalid parameters in", "flow.U_Umf: must be > 0"]),
    (_existing_foreign_folder, ["vibrobed-case: error:", "is not a vibrobed-case case"]),
    (_folder_without_cases, ["vibrobed-case:", "neither a sweep folder nor a vibrobed-case"]),
    (_plateau_tolerance_out_of_range, ["vibrobed-case umf: error:",
                                       "--plateau-tolerance must be in (0, 1) (got 1.5)"]),
], ids=["ParamError", "FileExistsError", "SlurmError", "UmfError"])
def test_bad_data_exits_1(tmp_path, capsys, make_argv, words):
    argv = make_argv(tmp_path)
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    for w in words:
        assert w in err, err
    if argv[0] == "new":                              # the user's folder is left as it was
        assert [p.name for p in (tmp_path / "mine").iterdir()] == ["notes.txt"]
    if argv[0] == "umf":                              # nothing written, nothing run
        assert not (tmp_path / "umf").exists()


@pytest.mark.parametrize("argv", [
    ["new", str(EXAMPLE)],                        # -o missing
    ["frobnicate"],                               # no such command
    ["umf", str(EXAMPLE), "--jobs", "3"],         # out of the choices
    [],
])
def test_usage_errors_exit_2(argv, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert "usage: vibrobed-case" in capsys.readouterr().err
