"""The robot-estimate thresholds re-measured (slow-marked: six 10 s walks, ~6 s on one core):
the data file's references are reproduced at the digits they are written with."""

from __future__ import annotations

import pytest

from tgpso.experiments.course_sensing import (
    ESTIMATE_SET_DEFINITIONS,
    EstimateSetDefinition,
    measure_references,
    reproduces,
)
from tgpso.terrain.estimate_thresholds import ESTIMATE_CALIBRATIONS


@pytest.mark.slow
@pytest.mark.parametrize("definition", ESTIMATE_SET_DEFINITIONS, ids=lambda d: d.name)
def test_reference_estimates_are_reproduced(definition: EstimateSetDefinition) -> None:
    measured = {c: r.classified_m for c, r in measure_references(definition).items()}
    assert reproduces(ESTIMATE_CALIBRATIONS[definition.name], definition, measured), measured
