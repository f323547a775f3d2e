"""docs/calibration-survey.json re-runs: ``tgpso calibrate --survey 200 --seed 1 --json``.

The survey was made under physics version 2 with reward constants version 1 (its
``frozen_constants``), and constants version 2 were read off it (COT_max 2.7 -> 1.7; every
other constant kept).  So today's command, which scores with version 2, cannot reproduce the
numbers the reward constants enter, and can reproduce all the others:

- re-run and compared bit for bit: the thresholds and the fixed gait's reference sinkages;
  every metric percentile (speed, sigma_z, COT, support margin, force balance, sinkage); the
  walking, failed and violation counts; the classification accuracies; the suggested
  constants; and the score terms whose constants did not change (speed_score,
  stability_score, stability_sigma_term);
- not compared: ``frozen_constants`` (today's, version 2) and, in ``terms_walking``, the
  efficiency score and the reward (they depend on COT_max).  The test first checks that
  COT_max and the version are the only constants that changed, so that this split holds.

Measured: 74 CPU seconds with one rollout thread (600 evaluations and the three fixed-gait
ones; the command's default, used here, is two threads), 1.5-7 min of wall time on the
shared 2-core machine while other jobs ran.  It re-ran to the same numbers (those above) at
the time of writing.
"""

from __future__ import annotations

import json

import pytest
from rerun_helpers import ROOT, assert_same, run

SURVEY = ROOT / "docs" / "calibration-survey.json"
CONSTANTS_DEPENDENT = ("efficiency_score", "reward")
"""The terms_walking entries that COT_max enters (the efficiency term and the sum)."""

pytestmark = pytest.mark.rerun


def _reproducible(record: dict) -> dict:
    kept = {k: v for k, v in record.items() if k != "frozen_constants"}
    kept["survey"] = json.loads(json.dumps(record["survey"]))
    for terrain in kept["survey"]["terrains"].values():
        for key in CONSTANTS_DEPENDENT:
            del terrain["terms_walking"][key]
    return kept


def test_the_calibration_survey_re_runs() -> None:
    committed = json.loads(SURVEY.read_text())
    assert committed["survey"]["n_gaits"] == 200 and committed["survey"]["seed"] == 1
    again = json.loads(run(["tgpso", "calibrate", "--survey", "200", "--seed", "1", "--json"]))
    made, today = committed["frozen_constants"], again["frozen_constants"]
    assert made["version"] == "1" and today["version"] == "2"
    changed = sorted(k for k in made if made[k] != today[k])
    assert changed == ["cot_max", "version"], changed
    assert_same(_reproducible(committed), _reproducible(again),
                "docs/calibration-survey.json (the numbers constants 2 leave unchanged)")
