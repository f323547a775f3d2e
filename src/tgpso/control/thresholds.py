"""The robot-estimate threshold sets for the course's controller, by the names it used before.

The values live in the registry of the pure layer (``tgpso.terrain.threshold_sets``:
``estimate-table1`` and ``estimate-soil``); this module keeps the controller's choice of
one for a course.
"""

from __future__ import annotations

from tgpso.terrain.classify import Thresholds
from tgpso.terrain.estimate_thresholds import (
    ESTIMATE_SOIL as ROBOT_SOIL_THRESHOLDS,
)
from tgpso.terrain.estimate_thresholds import (
    ESTIMATE_SOIL_REFERENCE_M as ROBOT_SOIL_REFERENCE_M,
)
from tgpso.terrain.estimate_thresholds import (
    ESTIMATE_TABLE1 as ROBOT_TABLE1_THRESHOLDS,
)
from tgpso.terrain.estimate_thresholds import (
    ESTIMATE_TABLE1_REFERENCE_M as ROBOT_TABLE1_REFERENCE_M,
)

__all__ = ["ROBOT_SOIL_REFERENCE_M", "ROBOT_SOIL_THRESHOLDS", "ROBOT_TABLE1_REFERENCE_M",
           "ROBOT_TABLE1_THRESHOLDS", "robot_thresholds"]


def robot_thresholds(has_soil: bool) -> Thresholds:
    """The set for a course with (True, ``estimate-soil``) or without (``estimate-table1``)
    deformable soil patches: what ``tgpso course --thresholds auto`` takes."""
    return ROBOT_SOIL_THRESHOLDS if has_soil else ROBOT_TABLE1_THRESHOLDS
