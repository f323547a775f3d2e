"""docs/soil-survey.md re-runs to the same text: ``python benchmarks/soil_survey.py --gaits 120
--seed 1`` (the command its first line names) writes every table again, digit for digit; only
the code revision in the first line may differ.

Measured: 78 CPU seconds (the script runs two rollout threads; 1.5-5 min of wall time on the
shared 2-core machine while other jobs ran).  It re-ran identically at the time of writing.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from rerun_helpers import ROOT, run

SURVEY = ROOT / "docs" / "soil-survey.md"
REVISION = re.compile(r"\bcode [0-9a-f]{7,40}(?:-dirty)?")

pytestmark = pytest.mark.rerun


def without_revision(text: str) -> str:
    return REVISION.sub("code REVISION", text)


def test_without_revision_masks_only_the_revision() -> None:
    line = "soil v2 thresholds; code 4b7be6e13d542c87c05b9ced4c020771ec2faa62)."
    assert without_revision(line) == "soil v2 thresholds; code REVISION)."
    assert without_revision("| rock | 0.0129 |") == "| rock | 0.0129 |"


def test_the_soil_survey_re_runs(tmp_path: Path) -> None:
    committed = SURVEY.read_text()
    made_by = re.search(r"Made by `python (benchmarks/soil_survey\.py[^`]*)`", committed)
    assert made_by is not None, "the survey no longer names its command"
    out = tmp_path / "soil-survey.md"
    run([*made_by[1].split(), "--out", str(out)])
    assert without_revision(out.read_text()).splitlines() == \
        without_revision(committed).splitlines()
