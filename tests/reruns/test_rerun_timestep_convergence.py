"""docs/timestep-convergence.json.gz re-runs: ``python benchmarks/timestep_convergence.py``
with the options its first line names (60 gaits, seed 0, five grounds, dt 1 ms) writes a record
equal to the committed one number for number (every gait's values at every step, every
summary; ``versions`` left out) and the report (docs/timestep-convergence.md) line for line
but for the revision and the wall times.  (That the report follows from the committed record
is checked in the default suite: test_committed_timestep_convergence.py.)

Measured: 355 CPU seconds (two rollout threads); the committed report's wall times add up to
2.7 min on 2 cores, and it took 21 min on the shared 2-core machine while other jobs ran.  It
re-ran identically (record and report) at the time of writing.
"""

from __future__ import annotations

import gzip
import json
import re
from pathlib import Path

import pytest
from rerun_helpers import ROOT, assert_same, run, without_wall_times

REPORT = ROOT / "docs" / "timestep-convergence.md"
RECORD = ROOT / "docs" / "timestep-convergence.json.gz"
REVISION = re.compile(r"\brevision [0-9a-f]{7,40}(?:-dirty)?")

pytestmark = pytest.mark.rerun


def test_the_convergence_record_re_runs(tmp_path: Path) -> None:
    committed_report = REPORT.read_text()
    made_by = re.search(r"Made by `python (benchmarks/timestep_convergence\.py[^`]*)`",
                        committed_report)
    assert made_by is not None, "the report no longer names its command"
    record, report = tmp_path / "record.json", tmp_path / "timestep-convergence.md"
    run([*made_by[1].split(), "--json", str(record), "--out", str(report)])
    with gzip.open(RECORD, "rt", encoding="utf-8") as fh:
        committed = json.load(fh)
    assert_same(committed, json.loads(record.read_text()), "docs/timestep-convergence.json.gz")

    def comparable(text: str) -> list[str]:
        return without_wall_times(REVISION.sub("revision REVISION", text))

    assert comparable(report.read_text()) == comparable(committed_report)
