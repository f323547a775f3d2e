"""docs/USAGE.md's "From Gymnasium" example runs as written."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

USAGE = Path(__file__).resolve().parents[2] / "docs" / "USAGE.md"


def _example() -> str:
    section = USAGE.read_text().split("## From Gymnasium", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1, "the section has one python example"
    return blocks[0]


def test_the_gymnasium_example_runs(capsys: pytest.CaptureFixture[str]) -> None:
    code = _example()
    assert len([ln for ln in code.splitlines() if ln.strip()]) <= 12  # "ten lines"
    exec(compile(code, str(USAGE), "exec"), {})
    lines = capsys.readouterr().out.splitlines()
    # it walked off the rock onto the sand and stopped at the finish, before the time limit
    assert lines[0].startswith("rock:") and lines[-1].startswith("sand:")
    assert 2 <= len(lines) < 6
