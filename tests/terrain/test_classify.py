"""Terrain classification from sinkage, and its thresholds."""

from __future__ import annotations

import pytest

from tgpso.terrain import PAPER_THRESHOLDS, PAPER_THRESHOLDS_MM, Thresholds, classify


@pytest.mark.parametrize(
    ("sinkage_m", "expected"),
    [(-1e-6, "rock"), (0.0, "rock"), (0.049, "rock"), (0.05, "sand"), (0.0999, "sand"),
     (0.1, "clay"), (3.0, "clay")],
)
def test_paper_thresholds_read_as_metres(sinkage_m: float, expected: str) -> None:
    assert classify(sinkage_m, PAPER_THRESHOLDS) == expected


def test_paper_thresholds_read_as_millimetres() -> None:
    assert PAPER_THRESHOLDS_MM.sand_m == pytest.approx(5e-5)
    assert PAPER_THRESHOLDS_MM.clay_m == pytest.approx(1e-4)
    # The SPEC prototype's fixed-gait sinkage: rock 0.015 mm, sand 0.05 mm, clay 0.25 mm.
    assert [classify(v, PAPER_THRESHOLDS_MM) for v in (0.015e-3, 0.06e-3, 0.25e-3)] == [
        "rock", "sand", "clay"]
    assert classify(0.25e-3, PAPER_THRESHOLDS) == "rock"  # metres: never anything but rock
    assert "millimetres" in PAPER_THRESHOLDS_MM.source and "metres" in PAPER_THRESHOLDS.source


@pytest.mark.parametrize(
    ("sand_m", "clay_m"),
    [(0.1, 0.05), (0.05, 0.05), (0.0, 0.1), (-0.01, 0.1), (float("nan"), 0.1),
     (0.01, float("inf"))],
)
def test_thresholds_must_be_positive_and_ascending(sand_m: float, clay_m: float) -> None:
    with pytest.raises(ValueError, match="thresholds"):
        Thresholds(sand_m, clay_m, "test")


def test_thresholds_need_a_source() -> None:
    with pytest.raises(ValueError, match="source"):
        Thresholds(0.01, 0.02, "")


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_classify_rejects_non_finite_sinkage(bad: float) -> None:
    with pytest.raises(ValueError, match="finite"):
        classify(bad, PAPER_THRESHOLDS)


def test_a_terrain_class_is_its_plain_string_everywhere_it_is_written() -> None:
    import csv
    import io
    import json

    from tgpso.terrain import TERRAIN_CLASSES, TerrainClass

    got = classify(1.0, PAPER_THRESHOLDS_MM)
    assert got is TerrainClass.CLAY and got == "clay" and {"clay": 1}[got] == 1
    assert [c.value for c in TerrainClass] == ["rock", "sand", "clay"] == list(TERRAIN_CLASSES)
    assert (str(got), f"{got}", f"{got:>5}", "-".join([got, got])) == (
        "clay", "clay", " clay", "clay-clay")
    assert json.dumps({got: [got]}) == '{"clay": ["clay"]}'
    buf = io.StringIO()
    csv.writer(buf).writerow([got])
    assert buf.getvalue().strip() == "clay"
    assert TerrainClass("sand") is TerrainClass.SAND
