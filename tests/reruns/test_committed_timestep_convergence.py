"""docs/timestep-convergence.md follows from its committed record: ``python
benchmarks/timestep_convergence.py --from-json docs/timestep-convergence.json.gz`` writes
every table again, digit for digit.  The record holds no wall times, so the rewrite has none:
the committed report's ``Wall time N s.`` lines (one per terrain, each with the blank line
around it) are the only lines left out of the comparison.

Default suite: about 0.5 CPU seconds (it simulates nothing).  Re-running the record itself
(60 gaits at four time steps on five grounds) takes minutes and is not done here.
"""

from __future__ import annotations

from pathlib import Path

from rerun_helpers import ROOT, WALL_TIME, run, without_wall_times

REPORT = ROOT / "docs" / "timestep-convergence.md"
RECORD = ROOT / "docs" / "timestep-convergence.json.gz"


def test_the_report_follows_from_its_record(tmp_path: Path) -> None:
    committed = REPORT.read_text()
    assert len(WALL_TIME.findall(committed)) == 5  # one per terrain: what is left out
    out = tmp_path / "timestep-convergence.md"
    run(["benchmarks/timestep_convergence.py", "--from-json", str(RECORD), "--out", str(out)])
    rewritten = out.read_text()
    assert not WALL_TIME.search(rewritten)
    assert without_wall_times(rewritten) == without_wall_times(committed)
