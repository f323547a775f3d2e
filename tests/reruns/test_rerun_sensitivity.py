"""The soil study's sensitivity bands (docs/results/soil/quick/sensitivity/*) re-run.

Each ``sensitivity.json`` records the command that made it (``command``); it is run again with
``--out`` a temporary folder, and ``sensitivity.json`` must equal the committed file number for
number (``versions`` left out) and ``README.md`` line for line, once the ``--out`` folder in
the recorded command is put back.  The nominal gait is read from the committed landscape
folder, as the command says.

Measured: dry-sand 25 CPU seconds (246 evaluations), wet-loam 31 (287); on the shared 2-core
machine with other jobs running, 3-6 min of wall time each.  Both re-ran identically at the
time of writing.
"""

from __future__ import annotations

import json
import shlex
from pathlib import Path

import pytest
from rerun_helpers import ROOT, assert_same, run

SENSITIVITY = ROOT / "docs" / "results" / "soil" / "quick" / "sensitivity"
TERRAINS = sorted(p.parent.name for p in SENSITIVITY.glob("*/sensitivity.json"))

pytestmark = pytest.mark.rerun


def test_both_soils_are_checked() -> None:
    assert TERRAINS == ["dry-sand", "wet-loam"]


@pytest.mark.parametrize("terrain", TERRAINS)
def test_a_sensitivity_band_re_runs(terrain: str, tmp_path: Path) -> None:
    folder = SENSITIVITY / terrain
    committed = json.loads((folder / "sensitivity.json").read_text())
    argv = shlex.split(committed["command"])
    at = argv.index("--out")
    recorded_out, out = argv[at + 1], tmp_path / terrain
    assert recorded_out == str(folder.relative_to(ROOT))
    run([*argv[:at + 1], str(out), *argv[at + 2:], "--quiet"])
    again = json.loads((out / "sensitivity.json").read_text())
    again["command"] = again["command"].replace(str(out), recorded_out)
    assert_same(committed, again, f"{folder.relative_to(ROOT)}/sensitivity.json")
    readme = (out / "README.md").read_text().replace(str(out), recorded_out)
    assert readme.splitlines() == (folder / "README.md").read_text().splitlines()
