"""The committed landscapes' summaries follow from their committed evaluations.

For each landscape folder of a physics version 2 study (docs/results/quick/landscape/*,
docs/results/soil/quick/landscape/*), its ``config.json`` and ``evaluations.csv.gz`` are copied
to a temporary folder and ``tgpso landscape --resume`` (the README's command, with the soil
thresholds where the README names them) finishes it: the grid and the polish are read back
from the file (none is simulated: the test checks the file is unchanged and timing.json
records no evaluation), then the optimum's numerics (the same gait at half the time step,
and on rock at the paper-exact contact) are simulated again: 1 evaluation, on rock 3.
``landscape.json`` must come out byte for byte.  The figures are not compared (their pixels
depend on the matplotlib version; tests/analysis draws figures).

The README tables are written by hand from landscape.json; the test checks that each row's
optimum, reward and polish gain are landscape.json's, rounded as printed.

Measured (CPU seconds, one core; wall time 2-4 x that on the shared machine): 4-6 s per
folder, about 30 s for the six.  Marked ``rerun``: they simulate.  The version 1 copies in
docs/results/full/landscape and docs/results/soil/full/landscape are not re-run (physics
version 1 is not today's code).  All six re-derived identically at the time of writing.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from rerun_helpers import ROOT, run

RESULTS = ROOT / "docs" / "results"
STUDIES = {"quick/landscape": (), "soil/quick/landscape": ("--thresholds", "soil")}
FOLDERS = [(study, p.name) for study in STUDIES
           for p in sorted((RESULTS / study).iterdir()) if (p / "landscape.json").is_file()]


def test_every_version_2_landscape_is_checked() -> None:
    assert FOLDERS == [("quick/landscape", t) for t in ("clay", "rock", "sand")] + [
        ("soil/quick/landscape", t) for t in ("dry-sand", "rock", "wet-loam")]
    readme = (RESULTS / "soil/quick/landscape/README.md").read_text()
    assert "--thresholds soil" in readme  # the flag the soil folders are finished with


@pytest.mark.rerun
@pytest.mark.parametrize(("study", "terrain"), FOLDERS, ids=[f"{s}/{t}" for s, t in FOLDERS])
def test_a_landscape_summary_follows_from_its_evaluations(study: str, terrain: str,
                                                          tmp_path: Path) -> None:
    committed = RESULTS / study / terrain
    out = tmp_path / terrain
    out.mkdir()
    for name in ("config.json", "evaluations.csv.gz"):
        shutil.copyfile(committed / name, out / name)
    run(["tgpso", "landscape", "--terrain", terrain, *STUDIES[study], "--out", str(out),
         "--resume", "--no-figures", "--workers", "1", "--quiet"])
    assert (out / "evaluations.csv.gz").read_bytes() == \
        (committed / "evaluations.csv.gz").read_bytes()
    assert json.loads((out / "timing.json").read_text())["evaluations_this_session"] == 0
    assert (out / "landscape.json").read_bytes() == (committed / "landscape.json").read_bytes()


@pytest.mark.parametrize("study", list(STUDIES))
def test_the_readme_table_is_the_summaries(study: str) -> None:
    rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:-1]]
            for line in (RESULTS / study / "README.md").read_text().splitlines()
            if line.startswith("| ") and not line.startswith("| terrain")}
    terrains = [t for s, t in FOLDERS if s == study]
    assert sorted(rows) == terrains
    for terrain in terrains:
        summary = json.loads((RESULTS / study / terrain / "landscape.json").read_text())
        best = summary["best"]
        optimum, reward, *_ = rows[terrain]
        assert optimum == (f"{best['step_length_m']:.3f}, {best['step_height_m']:.4f}, "
                           f"{best['step_frequency_hz']:.3f}"), terrain
        assert reward == f"{best['reward']:.4f}", terrain
        assert f"{summary['polish_gain']:+.4f}" in rows[terrain], terrain
