"""Evaluator settings read back from their JSON record are the settings that were recorded."""

from __future__ import annotations

import json
import re

import pytest

from tgpso.model.scene import PhysicsSettings
from tgpso.tasks import EvaluatorSettings
from tgpso.tasks.protocol import Protocol
from tgpso.terrain.thresholds import SOIL_THRESHOLDS


def _record(settings: EvaluatorSettings) -> dict:
    return json.loads(json.dumps(settings.to_dict()))  # as a results file holds it


@pytest.mark.parametrize("settings", [
    EvaluatorSettings(),
    EvaluatorSettings(thresholds=SOIL_THRESHOLDS, weights_from="true"),
    EvaluatorSettings(protocol=Protocol(walk_s=6.0), physics=PhysicsSettings(timestep_s=5e-4),
                      swing_profile="ground-cycloid"),
])
def test_a_record_gives_back_the_same_settings(settings: EvaluatorSettings) -> None:
    back = EvaluatorSettings.from_dict(_record(settings))
    assert back == settings and hash(back) == hash(settings)


def test_a_key_added_since_the_record_takes_its_default() -> None:
    record = _record(EvaluatorSettings(thresholds=SOIL_THRESHOLDS))
    del record["swing_profile"], record["protocol"]["tail_s"]
    assert EvaluatorSettings.from_dict(record) == EvaluatorSettings(thresholds=SOIL_THRESHOLDS)


@pytest.mark.parametrize(("change", "message"), [
    (lambda r: r["physics"].update(magic=1), "evaluator.physics: unknown key(s) magic"),
    (lambda r: r["protocol"].update(version=1), "evaluator.protocol.version: recorded 1"),
    (lambda r: r.update(thresholds=0.5), "evaluator.thresholds: expected an object"),
    (lambda r: r.update(weights_from="nope"), "weights_from must be"),
])
def test_a_record_it_cannot_rebuild_is_one_clear_error(change, message: str) -> None:  # type: ignore[no-untyped-def]
    record = _record(EvaluatorSettings())
    change(record)
    with pytest.raises(ValueError, match=re.escape(message)) as info:
        EvaluatorSettings.from_dict(record)
    assert "\n" not in str(info.value)
