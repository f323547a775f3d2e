"""docs/USAGE.md's "From Gymnasium" examples run as written."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

USAGE = Path(__file__).resolve().parents[2] / "docs" / "USAGE.md"


def _examples() -> list[str]:
    section = USAGE.read_text().split("## From Gymnasium", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 2, "the section has one python example per environment"
    return blocks


def _run(code: str, capsys: pytest.CaptureFixture[str]) -> list[str]:
    assert len([ln for ln in code.splitlines() if ln.strip()]) <= 12  # "ten lines"
    exec(compile(code, str(USAGE), "exec"), {})
    return capsys.readouterr().out.splitlines()


def test_the_gymnasium_example_runs(capsys: pytest.CaptureFixture[str]) -> None:
    lines = _run(_examples()[0], capsys)
    # it walked off the rock onto the sand and stopped at the finish, before the time limit
    assert lines[0].startswith("rock:") and lines[-1].startswith("sand:")
    assert 2 <= len(lines) < 6


def test_the_joint_level_example_runs(capsys: pytest.CaptureFixture[str]) -> None:
    lines = _run(_examples()[1], capsys)
    # holding the standing action, the feet carry the robot's weight (121.2 kg: 1189 N)
    assert len(lines) == 1 and lines[0].startswith("standing: reward ")
    carried_n = float(re.findall(r"feet carry (\d+) N", lines[0])[0])
    assert abs(carried_n - 121.2 * 9.81) < 30
