"""The committed course walks (docs/results/course/*_course*.json) re-run to the same numbers.

Each file is re-made by the command in docs/results/course/README.md, read off its own keys
(``course.spec``, ``sensing``, a ``comparison`` only where --compare was given; the gait
table and the confirmation count are the defaults, which the test checks the file recorded,
and the recorded thresholds are compared with the re-run's --thresholds auto), and
every recorded number (segments, every cycle and landing, the comparison) must be equal bit
for bit; only ``wall_s`` and the ``versions`` block may differ.

Measured (CPU seconds on one core; the shared 2-core machine ran other jobs, so wall time was
2-4 x longer): table1_course 7 s, table1_course_oracle 2 s, soil_course 13 s,
soil_course_oracle 3 s.  All four re-ran identically at the time of writing.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from rerun_helpers import ROOT, assert_same, run

COURSE = ROOT / "docs" / "results" / "course"
FILES = ("table1_course", "table1_course_oracle", "soil_course", "soil_course_oracle")

pytestmark = pytest.mark.rerun


def command(record: dict) -> list[str]:
    """The ``tgpso course`` command that made ``record`` (the README's, from its keys)."""
    assert record["confirm_landings"] == 3  # the default: the README's command names none
    assert record["gait_table"]["source"].startswith("built-in")
    return ["tgpso", "course", "--course", record["course"]["spec"], "--sensing",
            record["sensing"], *(["--compare"] if "comparison" in record else []), "--json"]


@pytest.mark.parametrize("name", FILES)
def test_a_course_record_re_runs(name: str) -> None:
    committed = json.loads((COURSE / f"{name}.json").read_text())
    again = json.loads(run(command(committed)))
    assert_same(committed, again, f"docs/results/course/{name}.json")


def test_the_commands_are_the_readmes() -> None:
    readme = (COURSE / "README.md").read_text()
    assert "tgpso course --course rock:4,dry-sand:4,wet-loam:4 --compare" in readme
    assert "`--sensing oracle` for the `*_oracle.json` runs" in readme
    specs = {n: json.loads(Path(COURSE / f"{n}.json").read_text())["course"]["spec"]
             for n in FILES}
    assert specs["soil_course"] == specs["soil_course_oracle"] == "rock:4,dry-sand:4,wet-loam:4"
    assert specs["table1_course"] == specs["table1_course_oracle"] == "rock:4,sand:4,clay:4"
