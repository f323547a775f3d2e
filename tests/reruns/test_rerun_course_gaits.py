"""The course gait tables' optima (docs/results/course/gaits/{table1,soil}/*) re-run.

Each distinct terrain (rock is the same run in both tables) is optimised again with the
README's command, ``tgpso optimize --terrain T --algorithm tgpso --particles 20 --iterations
30 --seed 0 --weights-from true --workers 2``, into a temporary folder; its ``result.json``
(the best record, the whole history, the events) and ``config.json`` must equal the
committed files number for number (``versions`` and wall times left out).  The committed runs
were made with one worker (timing.json), the re-run uses two: the same bytes either way.  That
the built-in tables are these folders' optima is checked in the default suite
(tests/control/test_adaptive.py, the built-in tables rebuilt from the committed runs), and the
README's table against result.json here, also in the default suite.

Measured (CPU seconds, one core; the committed timing.json says 56-77 s each on one worker):
rock 72 s, about 390 s for the five runs; on the shared 2-core machine with other jobs running
a run took 2-9 min of wall time.  All five re-ran identically at the time of writing.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from rerun_helpers import ROOT, assert_same, run

GAITS = ROOT / "docs" / "results" / "course" / "gaits"
RUNS = {p.parent.name: sorted(str(q.relative_to(GAITS)) for q in GAITS.glob(f"*/{p.parent.name}"))
        for p in sorted(GAITS.glob("*/*/result.json"))}
"""terrain -> the committed folders holding its run (rock: table1/rock and soil/rock)."""


def test_every_committed_run_is_covered() -> None:
    assert RUNS == {"clay": ["table1/clay"], "dry-sand": ["soil/dry-sand"],
                    "rock": ["soil/rock", "table1/rock"], "sand": ["table1/sand"],
                    "wet-loam": ["soil/wet-loam"]}


@pytest.mark.rerun
@pytest.mark.parametrize("terrain", sorted(RUNS))
def test_a_gait_table_optimum_re_runs(terrain: str, tmp_path: Path) -> None:
    out = tmp_path / terrain
    run(["tgpso", "optimize", "--terrain", terrain, "--algorithm", "tgpso", "--particles", "20",
         "--iterations", "30", "--seed", "0", "--weights-from", "true", "--workers", "2",
         "--out", str(out), "--quiet"])
    for folder in RUNS[terrain]:
        for name in ("result.json", "config.json"):
            assert_same(json.loads((GAITS / folder / name).read_text()),
                        json.loads((out / name).read_text()),
                        f"docs/results/course/gaits/{folder}/{name}")


def test_the_readme_table_is_the_results() -> None:
    readme = (GAITS / "README.md").read_text()
    assert ("tgpso optimize --terrain $t --algorithm tgpso --particles 20 --iterations 30 "
            "--seed 0 \\\n    --weights-from true") in readme
    for terrain, folders in RUNS.items():
        best = json.loads((GAITS / folders[0] / "result.json").read_text())["best"]
        row = next(line for line in readme.splitlines() if line.startswith(f"| {terrain} ("))
        cells = [c.strip() for c in row.split("|")[2:-1]]
        assert cells[:6] == [f"{best['step_length_m']:.3f}", f"{best['step_height_m']:.4f}",
                             f"{best['step_frequency_hz']:.3f}", f"{best['reward']:.3f}",
                             f"{best['speed_mps']:.3f}", f"{best['cot']:.2f}"], terrain
