"""The evaluation record: one schema, derived from the dataclasses; no key is lost silently."""

from __future__ import annotations

import dataclasses
import math

import pytest

from tgpso.experiments.records import ROW_COLUMNS
from tgpso.gait.params import FIXED_GAIT, GaitParams
from tgpso.metrics import Metrics
from tgpso.results.rows import format_row
from tgpso.reward import RewardResult, failed_reward
from tgpso.tasks import EVALUATION_COLUMNS, Evaluation, Evaluator


def test_columns_cover_every_field_of_the_dataclasses() -> None:
    names = set(EVALUATION_COLUMNS)
    assert len(names) == len(EVALUATION_COLUMNS)
    assert {f.name for f in dataclasses.fields(Metrics)} <= names
    assert {f.name for f in dataclasses.fields(GaitParams)} <= names
    terms = {f.name for f in dataclasses.fields(RewardResult)} - {"weights", "failure_reason"}
    assert terms <= names and {"reason", "lambda_speed"} <= names


def test_a_record_has_exactly_the_columns_in_order(rock_evaluator: Evaluator) -> None:
    record = rock_evaluator.evaluate_one(FIXED_GAIT).to_dict()
    assert tuple(record) == EVALUATION_COLUMNS


def test_a_failed_record_keeps_the_schema() -> None:
    failed = Evaluation(FIXED_GAIT, "rock", None, None, failed_reward("nan: test"), (1.0, 6.0))
    record = failed.to_dict()
    assert tuple(record) == EVALUATION_COLUMNS
    assert math.isnan(record["speed_mps"]) and record["support_margin"] is None
    assert record["reason"] == "nan: test" and record["failed"] is True


def test_an_unknown_key_is_an_error_not_a_lost_value() -> None:
    row = {c: None for c in ROW_COLUMNS}
    assert format_row(row, ROW_COLUMNS).count(",") == len(ROW_COLUMNS) - 1
    with pytest.raises(ValueError, match=r"unknown key.*speed_kmh"):
        format_row({**row, "speed_kmh": 1.0}, ROW_COLUMNS)
