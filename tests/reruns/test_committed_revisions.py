"""Every committed results file under docs/ names a clean revision of this repository.

A results file records the code it was made with (``git_revision`` in JSON, plain or gzipped;
``Git revision `SHA``` in a generated report, ``code SHA`` or ``revision SHA`` in a README or
a benchmark's Markdown).  Each must be a commit without local changes (no ``-dirty`` mark,
not ``unknown``) that this clone holds (``git cat-file -e SHA^{commit}``), so that anyone can
check out the code behind a number.  Outside a git checkout, or in a shallow clone (which
lacks the older commits), the existence check is skipped with the reason.  Default suite:
well under a second.
"""

from __future__ import annotations

import gzip
import json
import re
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"

REVISION = r"[0-9A-Za-z]{7,40}(?:-dirty)?"
MARKDOWN_REVISION = re.compile(
    rf"\b(?:[Gg]it revision|code|revision)\s+`?(?P<rev>{REVISION})`?(?![0-9A-Za-z-])")
"""How the Markdown files name a revision: a word that says so, then the hash."""
CLEAN = re.compile(r"[0-9a-f]{7,40}")


def _json_revisions(value: Any) -> Iterator[str]:
    if isinstance(value, dict):
        for key, item in value.items():
            if key == "git_revision":
                yield str(item)
            else:
                yield from _json_revisions(item)
    elif isinstance(value, list):
        for item in value:
            yield from _json_revisions(item)


def markdown_revisions(text: str) -> list[str]:
    """The revisions a Markdown text names (only hex words: 'code review' is no revision)."""
    return [m["rev"] for m in MARKDOWN_REVISION.finditer(text)
            if re.fullmatch(r"[0-9a-f]{7,40}(?:-dirty)?", m["rev"]) or "unknown" in m["rev"]]


def recorded_revisions(docs: Path) -> dict[str, set[str]]:
    """revision -> the files (relative to ``docs``) that record it."""
    found: dict[str, set[str]] = {}
    for path in sorted(p for p in docs.rglob("*") if p.is_file()):
        name = path.name
        if name.endswith(".json"):
            revs = list(_json_revisions(json.loads(path.read_text(encoding="utf-8"))))
        elif name.endswith(".json.gz"):
            with gzip.open(path, "rt", encoding="utf-8") as fh:
                revs = list(_json_revisions(json.load(fh)))
        elif name.endswith(".md"):
            revs = markdown_revisions(path.read_text(encoding="utf-8"))
        else:
            continue
        for rev in revs:
            found.setdefault(rev, set()).add(str(path.relative_to(docs)))
    return found


def test_the_scanner_sees_what_it_must_refuse() -> None:
    assert markdown_revisions("Git revision `4f5034bf340af0323dfecb4042b0b9b3240bd83b`. "
                              "(code 6e1d80d), code 68e978a-dirty; revision 1234abcd.") == [
        "4f5034bf340af0323dfecb4042b0b9b3240bd83b", "6e1d80d", "68e978a-dirty", "1234abcd"]
    assert markdown_revisions("the code review; code readable; revision history") == []
    assert list(_json_revisions({"a": [{"versions": {"git_revision": "unknown"}}]})) == [
        "unknown"]


def test_every_recorded_revision_is_clean() -> None:
    found = recorded_revisions(DOCS)
    # the results index's folders record revisions: a scan that finds none is broken
    assert len(found) >= 5, found
    assert any("calibration-survey.json" in files for files in found.values())
    assert any(f.endswith("report.md") for files in found.values() for f in files)
    unclean = {rev: sorted(files) for rev, files in found.items() if not CLEAN.fullmatch(rev)}
    assert not unclean, f"revisions with local changes or none: {unclean}"


def _git(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True,
                          check=False)


def test_every_recorded_revision_is_in_the_history() -> None:
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    inside = _git("rev-parse", "--is-inside-work-tree")
    if inside.returncode != 0 or inside.stdout.strip() != "true":
        pytest.skip("not a git checkout: the revisions cannot be looked up")
    if _git("rev-parse", "--is-shallow-repository").stdout.strip() == "true":
        pytest.skip("a shallow clone lacks older commits: fetch with --unshallow to check")
    missing = {rev: sorted(files) for rev, files in recorded_revisions(DOCS).items()
               if CLEAN.fullmatch(rev)
               and _git("cat-file", "-e", f"{rev}^{{commit}}").returncode != 0}
    assert not missing, f"revisions this repository does not hold: {missing}"
