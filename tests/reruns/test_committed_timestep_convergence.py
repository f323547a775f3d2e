"""docs/timestep-convergence.md follows from its committed record: ``python
benchmarks/timestep_convergence.py --from-json docs/timestep-convergence.json.gz`` writes
every table again, digit for digit.  The record holds no wall times, so the rewrite has none:
the committed report's ``Wall time N s.`` lines (one per terrain, each with the blank line
around it) are the only lines left out of the comparison.

Default suite: about 0.5 CPU seconds (it simulates nothing).  Re-running the record itself
(60 gaits at four time steps on five grounds) takes minutes and is not done here.
"""

from __future__ import annotations

import re
from pathlib import Path

from rerun_helpers import ROOT, run

REPORT = ROOT / "docs" / "timestep-convergence.md"
RECORD = ROOT / "docs" / "timestep-convergence.json.gz"
WALL_TIME = re.compile(r"Wall time [0-9]+ s\.")


def _without_wall_times(text: str) -> list[str]:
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


def test_the_report_follows_from_its_record(tmp_path: Path) -> None:
    committed = REPORT.read_text()
    assert len(WALL_TIME.findall(committed)) == 5  # one per terrain: what is left out
    out = tmp_path / "timestep-convergence.md"
    run(["benchmarks/timestep_convergence.py", "--from-json", str(RECORD), "--out", str(out)])
    rewritten = out.read_text()
    assert not WALL_TIME.search(rewritten)
    assert _without_wall_times(rewritten) == _without_wall_times(committed)
