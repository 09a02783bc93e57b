"""etc/bashrc, wmake in a library folder, and the MPI helper."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def test_user_bins_inside_checkout(foam_env: dict[str, str]) -> None:
    options = foam_env["WM_OPTIONS"]
    assert foam_env["FOAM_USER_LIBBIN"] == str(REPO / "platforms" / options / "lib")
    assert foam_env["FOAM_USER_APPBIN"] == str(REPO / "platforms" / options / "bin")
    assert foam_env["LD_LIBRARY_PATH"].split(":")[0] == foam_env["FOAM_USER_LIBBIN"]
    assert foam_env["WM_PROJECT_VERSION"] == "v1912"
    assert Path(foam_env["WM_PROJECT_DIR"], "bin", "tools", "RunFunctions").is_file()


@pytest.mark.foam
def test_wmake_libso_in_a_library_folder(tmp_path: Path, run_foam) -> None:
    """A user's own library folder builds with `wmake libso`, as OpenFOAM users expect."""
    lib = tmp_path / "myLib"
    (lib / "Make").mkdir(parents=True)
    (lib / "answer.C").write_text(
        '#include "scalar.H"\nnamespace Foam { scalar vibroBedAnswer() { return 42; } }\n'
    )
    (lib / "Make" / "files").write_text("answer.C\n\nLIB = $(FOAM_USER_LIBBIN)/libmyAnswer\n")
    (lib / "Make" / "options").write_text("EXE_INC =\nLIB_LIBS =\n")
    libbin = tmp_path / "lib"
    run_foam("wmake libso", cwd=lib, log="log.wmake", env={"FOAM_USER_LIBBIN": str(libbin)})
    built = libbin / "libmyAnswer.so"
    assert built.is_file()
    symbols = run_foam(["nm", "-DC", str(built)], cwd=tmp_path).stdout
    assert "Foam::vibroBedAnswer()" in symbols


def _write_box_case(case: Path) -> None:
    (case / "system").mkdir(parents=True)
    (case / "constant").mkdir()
    header = "FoamFile { version 2.0; format ascii; class dictionary; object %s; }\n"
    (case / "system" / "controlDict").write_text(
        header % "controlDict"
        + "application checkMesh; startFrom startTime; startTime 0; stopAt endTime;"
          " endTime 1; deltaT 1; writeControl timeStep; writeInterval 1;\n"
    )
    (case / "system" / "blockMeshDict").write_text(
        header % "blockMeshDict"
        + "scale 0.01; vertices ((0 0 0) (4 0 0) (4 8 0) (0 8 0) (0 0 1) (4 0 1) (4 8 1) (0 8 1));"
          " blocks (hex (0 1 2 3 4 5 6 7) (4 8 1) simpleGrading (1 1 1));"
          " boundary (walls { type wall; faces ((0 4 7 3) (1 2 6 5) (0 1 5 4) (3 7 6 2)); }"
          " frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); });\n"
    )
    (case / "system" / "decomposeParDict").write_text(
        header % "decomposeParDict" + "numberOfSubdomains 2; method simple;"
        " coeffs { n (1 2 1); }\n"
    )
    (case / "system" / "fvSchemes").write_text(
        header % "fvSchemes" + "ddtSchemes {} gradSchemes {} divSchemes {}"
        " laplacianSchemes {} interpolationSchemes {} snGradSchemes {}\n"
    )
    (case / "system" / "fvSolution").write_text(header % "fvSolution")


@pytest.mark.foam
@pytest.mark.mpi
def test_mpi_helper_runs_two_ranks(tmp_path: Path, run_foam, repo_dir: Path) -> None:
    case = tmp_path / "box"
    _write_box_case(case)
    run_foam(["blockMesh"], cwd=case, log="log.blockMesh")
    run_foam(["decomposePar"], cwd=case, log="log.decomposePar")
    out = run_foam([str(repo_dir / "bin" / "vibrobed-mpirun"), "-np", "2",
                    "checkMesh", "-parallel"], cwd=case, log="log.checkMesh").stdout
    assert "nProcs : 2" in out
    assert "Mesh OK." in out
    assert re.search(r"^\s*cells:\s+32$", out, re.M)


def test_sourcing_again_in_a_child_shell_keeps_the_vibrobed_python_first() -> None:
    """A script that sources etc/bashrc again (Allrun wrappers, nohup jobs) must still find the
    vibrobed package: OpenFOAM's own bashrc puts its platform bin/ (with a python3) first."""
    import subprocess
    script = (f"source {REPO}/etc/bashrc > /dev/null 2>&1; "
              f"bash -c 'source {REPO}/etc/bashrc > /dev/null 2>&1; "
              "python3 -c \"import vibrobed, sys; print(sys.prefix)\"; echo \"$PATH\"'")
    proc = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    prefix, path = proc.stdout.strip().splitlines()[-2:]
    entries = path.split(":")
    assert entries[0].endswith("/bin") and Path(entries[0]).parent == Path(prefix)
    assert len(entries) == len(set(entries))          # each folder once
