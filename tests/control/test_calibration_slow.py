"""The robot-estimate thresholds re-measured (slow: six 10 s walks)."""

from __future__ import annotations

import pytest

from tgpso.control import SOIL_GAITS, TABLE1_GAITS
from tgpso.control.thresholds import ROBOT_SOIL_REFERENCE_M, ROBOT_TABLE1_REFERENCE_M
from tgpso.experiments.course_sensing import calibrate
from tgpso.ground import resolve_terrain


@pytest.mark.slow
@pytest.mark.parametrize(("refs", "table", "want"), [
    ({"rock": "rock", "sand": "sand", "clay": "clay"}, TABLE1_GAITS, ROBOT_TABLE1_REFERENCE_M),
    ({"rock": "rock", "sand": "dry-sand", "clay": "wet-loam"}, SOIL_GAITS,
     ROBOT_SOIL_REFERENCE_M)])
def test_reference_estimates_are_reproduced(refs: dict, table: object, want: dict) -> None:
    _, reports = calibrate({c: resolve_terrain(t) for c, t in refs.items()}, table, "test")  # type: ignore[arg-type]
    for cls, value in want.items():
        assert reports[cls].classified_m == pytest.approx(value, rel=1e-3)
