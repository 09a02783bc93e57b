"""vibroBed: which commit a generated report was made from, and whether it is still current.

Every report the validation and stability tools write (docs/reports/*.md) carries one marker
line ``<!-- vibrobed-report commit=<sha> -->``.  A report is *current* while none of the code
that produces its figures (``CODE_PATHS``) changed in the commits after that one.  A report that
is not current must say so at its top, in a banner that names the commit and the figures:
``> **Out of date since <sha>** ... Figures out of date: ...``; tests/reports checks both.

Workflow: commit the code, regenerate the report, commit the report.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

from .foamenv import repo_root

#: The code paths whose changes can change a report's figures.
CODE_PATHS = ("applications/solvers", "src", "cases/vibrobed_cases", "postprocess/vibrobed")

#: The code that only writes a report from finished runs (tables, figures, statements): a change
#: there after the runs is applied by regenerating the report, recorded as ``written=<commit>``.
WRITER_PATHS = ("postprocess/vibrobed/validation/", "postprocess/vibrobed/stability/table.py",
                "postprocess/vibrobed/provenance.py")

#: The code that makes a run's fields (solver, models, case generator).  A run analysed again
#: later stands for the analysis commit as long as none of these changed in between.
RUN_PATHS = ("applications/solvers", "src", "cases/vibrobed_cases")

_MARKER = re.compile(r"<!-- vibrobed-report commit=([0-9a-f]{7,40})(?: [^>]*)? -->")
_WRITTEN = re.compile(r"<!-- vibrobed-report [^>]*\bwritten=([0-9a-f]{7,40})")
_BANNER = re.compile(r"^> \*\*Out of date since ([0-9a-f]{7,40})\*\*.*?Figures out of date: (.+)$",
                     re.M)


def _git(*args: str, repo: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(["git", *args], cwd=repo or repo_root(), capture_output=True, text=True)


def head_commit(repo: Path | None = None) -> str:
    """The checkout's HEAD commit ("unknown" outside a git checkout)."""
    proc = _git("rev-parse", "HEAD", repo=repo)
    return proc.stdout.strip() if proc.returncode == 0 else "unknown"


def uncommitted_code(repo: Path | None = None) -> list[str]:
    """Files of CODE_PATHS with uncommitted changes (a report made now is not reproducible)."""
    proc = _git("status", "--porcelain", "--", *CODE_PATHS, repo=repo)
    return [line[3:] for line in proc.stdout.splitlines() if line.strip()]


def oldest_commit(commits: list[str], repo: Path | None = None) -> str:
    """The commit of ``commits`` that all the others descend from (a report assembled from runs
    made at several commits is only as current as its oldest run).  "unknown" when a run did
    not record its commit (the report then has no valid marker and tests/reports says so)."""
    if not commits or any(not c or c == "unknown" for c in commits):
        return "unknown"
    unique = sorted(set(commits))
    for c in unique:
        if all(_git("merge-base", "--is-ancestor", c, d, repo=repo).returncode == 0 for d in unique):
            return c
    return unique[0]


def analysis_stamp(repo: Path | None = None) -> dict[str, object]:
    """What an analysis records about the code that made it: HEAD and how many code files had
    uncommitted changes (such an analysis stands for no commit)."""
    try:
        return {"commit": head_commit(repo), "uncommitted": len(uncommitted_code(repo))}
    except OSError:                          # no git on this machine
        return {"commit": "unknown", "uncommitted": 0}


def effective_commit(run_commit: str | None, analysis: dict | None, repo: Path | None = None) -> str:
    """The commit a run's numbers stand for.  A run is analysed in its own Allrun, at the commit
    it ran; analysed again later (``analysis``, an analysis_stamp) it stands for that later
    commit when the analysis was made on a clean tree, descends from the run's commit, and no
    solver, model or case-generator file changed in between.  Otherwise: the run's commit."""
    run_commit = run_commit or "unknown"
    later = (analysis or {}).get("commit")
    if (run_commit == "unknown" or not later or later in ("unknown", run_commit)
            or (analysis or {}).get("uncommitted")):
        return run_commit
    if _git("merge-base", "--is-ancestor", run_commit, later, repo=repo).returncode != 0:
        return run_commit
    proc = _git("diff", "--name-only", run_commit, later, "--", *RUN_PATHS, repo=repo)
    return later if proc.returncode == 0 and not proc.stdout.strip() else run_commit


#: The case generator: a change there leaves a run's fields alone when the run's case, written
#: again by the later generator, is the same file for file.
GENERATOR_PATHS = ("cases/vibrobed_cases/",)


def regenerated_commit(stands_for: str, regenerated: str | None, repo: Path | None = None,
                       unrelated: tuple[str, ...] = ()) -> str:
    """The commit a run stands for once its case was written again at ``regenerated`` and came
    out the same file for file: that later commit, when it descends from ``stands_for`` and the
    code changed in between is only the case generator's, the report writer's (applied when the
    report is written) or ``unrelated`` (paths the report's numbers do not depend on).
    Otherwise ``stands_for``."""
    if not regenerated or regenerated in ("unknown", stands_for) or stands_for == "unknown":
        return stands_for
    if _git("merge-base", "--is-ancestor", stands_for, regenerated, repo=repo).returncode != 0:
        return stands_for
    proc = _git("diff", "--name-only", stands_for, regenerated, "--", *CODE_PATHS, repo=repo)
    if proc.returncode != 0:
        return stands_for
    allowed = (*GENERATOR_PATHS, *WRITER_PATHS, *unrelated)
    changed = [f for f in proc.stdout.splitlines() if f.strip()]
    return regenerated if all(f.startswith(allowed) for f in changed) else stands_for


def provenance_line(repo: Path | None = None, commit: str | None = None) -> str:
    """The marker line a generated report carries: ``commit`` (the runs' oldest commit; default
    HEAD), ``written`` (HEAD, whose report-writing code made the tables and figures) and a note
    of uncommitted code in the tree now."""
    dirty = uncommitted_code(repo)
    note = f" uncommitted={len(dirty)}" if dirty else ""
    head = head_commit(repo)
    written = f" written={head}" if commit and commit != head else ""
    return f"<!-- vibrobed-report commit={commit or head}{written}{note} -->"


def out_of_date_banner(commit: str, figures: str, reason: str) -> str:
    """The banner line for the top of a report whose figures the code changed after ``commit``."""
    return (f"> **Out of date since {commit[:7]}**: {reason} Figures out of date: {figures}")


@dataclass(frozen=True)
class ReportState:
    path: Path
    commit: str | None             # from the marker; None: the report has no marker
    changed: list[str]             # code files changed after that commit
    banner_commit: str | None      # commit named by an out-of-date banner
    banner_figures: str | None

    @property
    def current(self) -> bool:
        return self.commit is not None and not self.changed

    @property
    def honest(self) -> bool:
        """Current, or says at its top since which commit and which figures are out of date."""
        return self.current or (self.commit is not None and self.banner_figures is not None
                                and bool(self.banner_figures.strip()))


def code_changed_since(commit: str, repo: Path | None = None) -> list[str]:
    """Files of CODE_PATHS that differ between ``commit`` and HEAD (committed history only)."""
    proc = _git("diff", "--name-only", commit, "HEAD", "--", *CODE_PATHS, repo=repo)
    if proc.returncode != 0:
        raise ValueError(f"commit {commit} is not in this checkout: {proc.stderr.strip()}")
    return proc.stdout.split()


def report_state(path: Path, repo: Path | None = None) -> ReportState:
    """Marker, code changes since it and the out-of-date banner (first 40 lines) of a report."""
    text = Path(path).read_text()
    marker = _MARKER.search(text)
    head = "\n".join(text.splitlines()[:40])
    banner = _BANNER.search(head)
    commit = marker.group(1) if marker else None
    changed = code_changed_since(commit, repo) if commit else []
    written = _WRITTEN.search(text)
    if written and changed:
        # writer code changed after the runs but before the report was written: applied
        later = set(code_changed_since(written.group(1), repo))
        changed = [f for f in changed if f in later or not f.startswith(WRITER_PATHS)]
    return ReportState(Path(path), commit, changed, banner.group(1) if banner else None,
                       banner.group(2) if banner else None)
