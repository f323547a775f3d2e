"""Thresholds from reference sinkages, and their JSON file."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from tgpso.terrain import (
    CALIBRATED_THRESHOLDS,
    MEASURED_REFERENCE_SINKAGE_M,
    Thresholds,
    classify,
    read_thresholds,
    thresholds_from_reference,
    write_thresholds,
)


def test_thresholds_at_geometric_means() -> None:
    got = thresholds_from_reference({"rock": 1e-6, "sand": 1e-4, "clay": 4e-4, "mud": 1.0})
    assert got.sand_m == pytest.approx(1e-5)
    assert got.clay_m == pytest.approx(2e-4)
    assert got.source


def test_default_thresholds_separate_their_own_references() -> None:
    refs = MEASURED_REFERENCE_SINKAGE_M
    assert CALIBRATED_THRESHOLDS.sand_m == pytest.approx(math.sqrt(refs["rock"] * refs["sand"]))
    assert CALIBRATED_THRESHOLDS.clay_m == pytest.approx(math.sqrt(refs["sand"] * refs["clay"]))
    assert [classify(refs[k], CALIBRATED_THRESHOLDS) for k in ("rock", "sand", "clay")] == [
        "rock", "sand", "clay"]


@pytest.mark.parametrize(
    "refs",
    [
        {"rock": 1e-5, "sand": 1e-5, "clay": 1e-4},  # not strictly increasing
        {"rock": 1e-4, "sand": 1e-5, "clay": 1e-3},
        {"rock": 0.0, "sand": 1e-5, "clay": 1e-4},  # geometric mean needs positive values
        {"rock": 1e-6, "sand": float("nan"), "clay": 1e-4},
    ],
)
def test_bad_references_are_rejected(refs: dict[str, float]) -> None:
    with pytest.raises(ValueError, match="calibrate"):
        thresholds_from_reference(refs)


def test_missing_reference_is_named() -> None:
    with pytest.raises(ValueError, match="clay"):
        thresholds_from_reference({"rock": 1e-6, "sand": 1e-5})


def test_json_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "thresholds.json"
    refs = {"rock": 1e-6, "sand": 1e-5, "clay": 1e-4}
    thresholds = thresholds_from_reference(refs, source="unit test")
    write_thresholds(path, thresholds, refs)
    assert read_thresholds(path) == thresholds
    record = json.loads(path.read_text())
    assert record["reference_sinkage_m"] == refs and record["format"] == 1
    assert list(tmp_path.iterdir()) == [path]  # no temporary file left behind


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("not json", "cannot read"),
        ("[1, 2]", "JSON object"),
        ('{"format": 2, "sand_m": 1e-5, "clay_m": 1e-4, "source": "x"}', "format"),
        ('{"format": 1, "sand_m": 1e-5, "source": "x"}', "clay_m"),
        ('{"format": 1, "sand_m": "1e-5", "clay_m": 1e-4, "source": "x"}', "number"),
        ('{"format": 1, "sand_m": 1e-4, "clay_m": 1e-5, "source": "x"}', "sand_m < clay_m"),
        ('{"format": 1, "sand_m": 1e-5, "clay_m": 1e-4, "source": 3}', "source"),
    ],
)
def test_bad_files_give_clear_errors(tmp_path: Path, text: str, match: str) -> None:
    path = tmp_path / "t.json"
    path.write_text(text)
    with pytest.raises(ValueError, match=match) as info:
        read_thresholds(path)
    assert str(path) in str(info.value)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="cannot read"):
        read_thresholds(tmp_path / "absent.json")


def test_thresholds_equal_by_value() -> None:
    assert Thresholds(1e-5, 1e-4, "a") == Thresholds(1e-5, 1e-4, "a")
