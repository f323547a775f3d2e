"""The sensing calibration's decision: keep a reproduced set, version a changed one (no
simulation: the measurements are given)."""

from __future__ import annotations

import math

import pytest

from tgpso.experiments.course_sensing import (
    ESTIMATE_SET_DEFINITIONS,
    new_calibration,
    recalibrated,
    reproduces,
)
from tgpso.terrain.estimate_thresholds import (
    ESTIMATE_CALIBRATIONS,
    estimate_calibrations_text,
    read_estimate_calibrations,
)

SOIL = next(d for d in ESTIMATE_SET_DEFINITIONS if d.name == "estimate-soil")
V3 = ESTIMATE_CALIBRATIONS["estimate-soil"]
MEASURED = {"rock": 1.859920494775535e-05, "sand": 0.02211452430319316,
            "clay": 0.1175394769745106}
"""What benchmarks/course_sensing.py measured for the soil set (MuJoCo 4.0.1)."""


def test_the_definitions_are_the_registrys_estimate_sets() -> None:
    assert [d.name for d in ESTIMATE_SET_DEFINITIONS] == list(ESTIMATE_CALIBRATIONS)
    for d in ESTIMATE_SET_DEFINITIONS:
        assert dict(d.references) == dict(ESTIMATE_CALIBRATIONS[d.name].references)


def test_a_measurement_that_agrees_keeps_the_set_as_written() -> None:
    assert reproduces(V3, SOIL, MEASURED)
    assert recalibrated(SOIL, V3, MEASURED, 9, "cmd", "now") is V3
    assert recalibrated(SOIL, V3, MEASURED, None, "cmd", "now") is V3


def test_a_changed_measurement_needs_a_higher_version() -> None:
    moved = {**MEASURED, "clay": 0.1181}
    assert not reproduces(V3, SOIL, moved)
    for version in (None, 3, 2):
        with pytest.raises(ValueError, match="differs from set v3") as err:
            recalibrated(SOIL, V3, moved, version, "cmd", "now")
        assert "\n" not in str(err.value)
    new = recalibrated(SOIL, V3, moved, 4, "python benchmarks/course_sensing.py --write "
                       "--version 4", "MuJoCo x")
    refs = new.reference_estimate_m
    assert new.version == 4 and dict(refs) == {"rock": 1.8599e-05, "sand": 0.022115,
                                               "clay": 0.1181}
    assert new.thresholds.sand_m == math.sqrt(refs["rock"] * refs["sand"])
    assert new.thresholds.clay_m == math.sqrt(refs["sand"] * refs["clay"])
    assert new.thresholds.source == ("robot estimate, soil set v4: rock 0.0186 mm, dry-sand "
                                     "22.11 mm, wet-loam 118.1 mm with the built-in soil gaits")


def test_a_new_set_round_trips_through_the_file(tmp_path: object) -> None:
    from pathlib import Path

    path = Path(str(tmp_path)) / "e.toml"
    new = new_calibration(SOIL, {**MEASURED, "sand": 0.03}, 4, 'say "x"', "MuJoCo x")
    path.write_text(estimate_calibrations_text([new]), encoding="utf-8")
    assert read_estimate_calibrations(path) == {"estimate-soil": new}
