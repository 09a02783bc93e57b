"""vibroBed: generated reports cannot go stale silently.

Each report the validation and stability tools write records the commit it was made from
(vibrobed.provenance).  A report is current while the code paths that produce its figures did not
change after that commit; otherwise it must carry an "Out of date since <commit>" banner at its top
that lists the figures.  Checked on the committed reports and on a scratch git repository.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from vibrobed import provenance

REPO = Path(__file__).resolve().parents[2]
GENERATED = ("validation.md", "error-vs-runtime.md", "stability.md", "stability-full.md",
             "slab/validation.md")


def _git_available() -> bool:
    return subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True).returncode == 0


@pytest.mark.skipif(not _git_available(), reason="not a git checkout")
@pytest.mark.parametrize("name", GENERATED)
def test_report_is_current_or_says_what_is_out_of_date(name):
    state = provenance.report_state(REPO / "docs" / "reports" / name, REPO)
    assert state.commit, f"{name}: no '<!-- vibrobed-report commit=... -->' marker"
    assert state.honest, (
        f"{name} was made from {state.commit[:7]}, and since then {len(state.changed)} files of "
        f"{', '.join(provenance.CODE_PATHS)} changed (e.g. {', '.join(state.changed[:3])}): "
        "regenerate it, or add the out-of-date banner (vibrobed.provenance.out_of_date_banner) "
        "naming the figures")
    if state.banner_commit:
        assert state.commit.startswith(state.banner_commit) or state.banner_commit in state.commit


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=repo,
                          check=True, capture_output=True, text=True).stdout.strip()


def test_state_follows_code_changes_after_the_recorded_commit(tmp_path):
    repo = tmp_path / "repo"
    (repo / "src").mkdir(parents=True)
    (repo / "docs").mkdir()
    _git(repo, "init", "-q")
    (repo / "src" / "model.C").write_text("a\n")
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "one")
    report = repo / "docs" / "r.md"
    report.write_text(f"# R\n\n{provenance.provenance_line(repo)}\n\n| r | 0.7 |\n")
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "report")
    state = provenance.report_state(report, repo)
    assert state.current and state.honest                  # nothing changed since
    (repo / "docs" / "other.md").write_text("prose\n")      # not a code path
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "docs")
    assert provenance.report_state(report, repo).current
    (repo / "src" / "model.C").write_text("b\n")            # the code changes
    _git(repo, "commit", "-qam", "code")
    state = provenance.report_state(report, repo)
    assert not state.current and not state.honest and state.changed == ["src/model.C"]
    text = report.read_text().replace("# R\n", "# R\n\n" + provenance.out_of_date_banner(
        state.commit, "r in the table.", "the model changed.") + "\n", 1)
    report.write_text(text)
    state = provenance.report_state(report, repo)
    assert not state.current and state.honest and state.banner_figures == "r in the table."
    report.write_text(text.replace("Figures out of date: r in the table.", "Figures out of date: "))
    assert not provenance.report_state(report, repo).honest   # a banner must name the figures
    report.write_text("# R\n")
    assert not provenance.report_state(report, repo).honest   # no marker: not honest


def test_a_run_regenerated_unchanged_stands_for_the_later_commit_only_past_generator_changes(
        tmp_path):
    repo = tmp_path / "repo"
    for sub in ("src", "cases/vibrobed_cases", "postprocess/vibrobed/stability",
                "postprocess/vibrobed/validation"):
        (repo / sub).mkdir(parents=True)
    _git(repo, "init", "-q")
    files = {"src/model.C": "a\n", "cases/vibrobed_cases/schema.py": "a\n",
             "postprocess/vibrobed/stability/scenes.py": "a\n",
             "postprocess/vibrobed/validation/report.py": "a\n",
             "postprocess/vibrobed/analysis.py": "a\n"}
    for rel, text in files.items():
        (repo / rel).write_text(text)
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "runs")
    ran = _git(repo, "rev-parse", "HEAD")

    def commit(rel: str) -> str:
        (repo / rel).write_text((repo / rel).read_text() + "b\n")
        _git(repo, "commit", "-qam", rel)
        return _git(repo, "rev-parse", "HEAD")

    generator = commit("cases/vibrobed_cases/schema.py")
    assert provenance.regenerated_commit(ran, generator, repo) == generator
    assert provenance.regenerated_commit(ran, None, repo) == ran          # not written again
    writer = commit("postprocess/vibrobed/validation/report.py")
    assert provenance.regenerated_commit(ran, writer, repo) == writer     # applied on writing
    stability = commit("postprocess/vibrobed/stability/scenes.py")
    assert provenance.regenerated_commit(ran, stability, repo) == ran
    assert provenance.regenerated_commit(
        ran, stability, repo, unrelated=("postprocess/vibrobed/stability/",)) == stability
    analysis = commit("postprocess/vibrobed/analysis.py")                 # the numbers' code
    assert provenance.regenerated_commit(ran, analysis, repo,
                                         unrelated=("postprocess/vibrobed/stability/",)) == ran
    model = commit("src/model.C")
    assert provenance.regenerated_commit(analysis, model, repo) == analysis


def test_unknown_commit_is_refused(tmp_path):
    repo = tmp_path / "repo"
    repo.mkdir()
    _git(repo, "init", "-q")
    (repo / "f").write_text("x")
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "one")
    report = repo / "r.md"
    report.write_text("<!-- vibrobed-report commit=deadbeefdeadbeef -->\n")
    with pytest.raises(ValueError, match="not in this checkout"):
        provenance.report_state(report, repo)


def test_a_report_of_runs_from_several_commits_names_the_oldest(tmp_path):
    repo = tmp_path / "repo"
    (repo / "src").mkdir(parents=True)
    _git(repo, "init", "-q")
    commits = []
    for k in range(3):
        (repo / "src" / "model.C").write_text(f"{k}\n")
        _git(repo, "add", ".")
        _git(repo, "commit", "-qm", f"c{k}")
        commits.append(_git(repo, "rev-parse", "HEAD"))
    assert provenance.oldest_commit([commits[2], commits[0], commits[1]], repo) == commits[0]
    # a run without a recorded commit: no valid marker, the report cannot claim to be current
    assert provenance.oldest_commit([commits[2], ""], repo) == "unknown"
    report = repo / "r.md"
    report.write_text("# R\n" + provenance.provenance_line(repo, commit="unknown") + "\n")
    assert provenance.report_state(report, repo).commit is None
    # runs at c0 and c2, code changed in c1 and c2: the table is not current
    report.write_text("# R\n" + provenance.provenance_line(
        repo, commit=provenance.oldest_commit(commits[::2], repo)) + "\n")
    assert provenance.report_state(report, repo).changed == ["src/model.C"]


def _repo_with(tmp_path: Path, code: str) -> tuple[Path, Path, str]:
    """A scratch repository holding ``code`` (a path under the repo) and src/model.C, both "a",
    in one commit: the repository, the code file and that commit."""
    repo = tmp_path / "repo"
    code_file = repo / code
    code_file.parent.mkdir(parents=True)
    (repo / "src").mkdir()
    _git(repo, "init", "-q")
    code_file.write_text("a\n")
    (repo / "src" / "model.C").write_text("a\n")
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "runs")
    return repo, code_file, _git(repo, "rev-parse", "HEAD")


def test_writer_changes_before_the_report_was_written_are_applied(tmp_path):
    """Runs at c0; the report writer changes in c1; the report written at c1 is current. A solver
    change, or a writer change after the report was written, still makes it stale."""
    repo, writer, runs = _repo_with(tmp_path, "postprocess/vibrobed/validation/report.py")
    writer.write_text("b\n")
    _git(repo, "commit", "-qam", "writer")
    report = repo / "r.md"
    report.write_text("# R\n" + provenance.provenance_line(repo, commit=runs) + "\n")
    assert "written=" in report.read_text()
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "report")
    assert provenance.report_state(report, repo).current
    writer.write_text("c\n")                              # the writer changes again
    _git(repo, "commit", "-qam", "writer 2")
    assert not provenance.report_state(report, repo).current
    _git(repo, "revert", "--no-edit", "HEAD")
    assert provenance.report_state(report, repo).current
    (repo / "src" / "model.C").write_text("b\n")          # what the runs computed changes
    _git(repo, "commit", "-qam", "model")
    assert provenance.report_state(report, repo).changed == ["src/model.C"]


def test_a_run_analysed_again_stands_for_the_later_analysis_unless_its_solver_changed(tmp_path):
    """Run at c0; the analysis changes in c1 and the run is analysed again at c1: its numbers are
    those of c1. A solver change between c0 and the later analysis, or an analysis made on an
    uncommitted tree, leaves the run at c0."""
    repo, analysis, run = _repo_with(tmp_path, "postprocess/vibrobed/analysis.py")
    analysis.write_text("b\n")
    _git(repo, "commit", "-qam", "analysis")
    later = _git(repo, "rev-parse", "HEAD")
    stamp = provenance.analysis_stamp(repo)
    assert stamp == {"commit": later, "uncommitted": 0}
    assert provenance.effective_commit(run, stamp, repo) == later
    assert provenance.effective_commit(run, None, repo) == run            # never analysed again
    assert provenance.effective_commit(run, dict(stamp, uncommitted=1), repo) == run
    assert provenance.effective_commit(later, {"commit": run}, repo) == later   # older analysis
    assert provenance.effective_commit(None, stamp, repo) == "unknown"
    (repo / "src" / "model.C").write_text("b\n")                            # the solver changes
    _git(repo, "commit", "-qam", "solver")
    newest = {"commit": _git(repo, "rev-parse", "HEAD"), "uncommitted": 0}
    assert provenance.effective_commit(run, newest, repo) == run
    analysis.write_text("c\n")
    assert provenance.analysis_stamp(repo)["uncommitted"] == 1
