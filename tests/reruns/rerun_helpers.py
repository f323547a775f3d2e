"""Checking committed results against a re-run (shared by this folder's tests; no test_
prefix, so not collected): run a command as a user does (``tgpso ...`` or ``python
benchmarks/...``, in a subprocess on this checkout's sources) and compare every number."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from collections.abc import Collection
from pathlib import Path
from typing import Any

import tgpso

ROOT = Path(__file__).resolve().parents[2]
SOURCES = Path(tgpso.__file__).resolve().parents[1]
"""The tree the tests import tgpso from: the subprocesses run the same code."""

NOT_COMPARED = frozenset({"wall_s", "versions", "git_revision"})
"""What differs between runs of the same code on the same seed, or names the code."""


def differences(committed: Any, rerun: Any, skip: Collection[str] = NOT_COMPARED,
                where: str = "") -> list[str]:
    """Every place where ``rerun`` differs from ``committed`` (JSON values): a number must be
    equal bit for bit (NaN equals NaN), a key present in both, a list as long; keys in
    ``skip`` are left out at any depth."""
    if isinstance(committed, dict) and isinstance(rerun, dict):
        out: list[str] = []
        for key in sorted(set(committed) | set(rerun)):
            if key in skip:
                continue
            if key not in committed or key not in rerun:
                out.append(f"{where}/{key}: only in the {'re-run' if key in rerun else 'file'}")
            else:
                out += differences(committed[key], rerun[key], skip, f"{where}/{key}")
        return out
    if isinstance(committed, list) and isinstance(rerun, list):
        out = [f"{where}: {len(committed)} items, re-run {len(rerun)}"] \
            if len(committed) != len(rerun) else []
        for i, (a, b) in enumerate(zip(committed, rerun, strict=False)):
            out += differences(a, b, skip, f"{where}[{i}]")
        return out
    both_nan = (isinstance(committed, float) and isinstance(rerun, float)
                and math.isnan(committed) and math.isnan(rerun))
    if both_nan or (type(committed) is type(rerun) and committed == rerun):
        return []
    return [f"{where}: committed {committed!r}, re-run {rerun!r}"]


def assert_same(committed: Any, rerun: Any, what: str,
                skip: Collection[str] = NOT_COMPARED) -> None:
    found = differences(committed, rerun, skip)
    shown = "\n".join(found[:30]) + (f"\n... and {len(found) - 30} more" if len(found) > 30
                                     else "")
    assert not found, f"{what} does not re-run to its committed numbers:\n{shown}"


def run(argv: list[str], cwd: Path = ROOT) -> str:
    """Run ``argv`` (its first word ``tgpso`` or a script path) on this checkout's sources,
    from the repository root as the results index writes it; its standard output, after
    asserting it succeeded."""
    command = ([sys.executable, "-m", "tgpso.cli", *argv[1:]] if argv[0] == "tgpso"
               else [sys.executable, *argv])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(SOURCES), *filter(None, [os.environ.get("PYTHONPATH")])]), "MPLBACKEND": "Agg"}
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True,
                          check=False)
    assert done.returncode == 0, f"{' '.join(argv)} failed:\n{done.stderr[-3000:]}"
    return done.stdout


WALL_TIME = re.compile(r"Wall time [0-9]+ s\.")


def without_wall_times(text: str) -> list[str]:
    """The lines of a benchmark report but its ``Wall time N s.`` lines (each with the blank
    line after it) and its trailing blank lines: what a re-run or a rewrite changes."""
    lines = text.splitlines()
    kept: list[str] = []
    for i, line in enumerate(lines):
        if WALL_TIME.fullmatch(line):
            continue
        if line == "" and i > 0 and WALL_TIME.fullmatch(lines[i - 1]):
            continue  # the blank line that follows a wall time
        kept.append(line)
    while kept and kept[-1] == "":
        kept.pop()
    return kept
