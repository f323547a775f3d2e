"""Sinkage thresholds for the robot's own estimate, calibrated on reference grounds.

The one-gait task's thresholds (``tgpso.terrain.CALIBRATED_THRESHOLDS``) are calibrated on the
true sinkage of the fixed gait.  An online controller classifies what the robot estimates
(``tgpso.control.sensing``: the larger of two successive landing estimates) while walking its
gait table's gaits, so its thresholds are calibrated on exactly that: the mean classified value
on one reference ground per class, each walked for 10 s with that class's table gait
(``tgpso.tasks.course_sensing.calibrate``), thresholds at the geometric means of neighbours.

Sinkage alone cannot order all grounds by class: Table 1 clay sinks 0.25 mm, dry sand (class
sand) 25 mm, and the clayey-soil preset (class clay) only 2-5 mm.  So there are two sets, one
per family of grounds, chosen for a course by the family its patches belong to (a mission
setting, like the paper's thresholds; never from where the robot is):

- ``ESTIMATE_TABLE1`` (``estimate-table1``) for courses of Table 1 spring-damper grounds
  (references rock, sand, clay with the built-in Table 1 gaits);
- ``ESTIMATE_SOIL`` (``estimate-soil``) for courses with deformable soil (references rock,
  dry-sand, wet-loam with the built-in soil gaits).

Set v3 is calibrated with the gait tables made under physics version 2 (joint work from the
applied servo torque, soil presets 2); v2 used the protocol 2 tables of physics version 1, v1
the protocol 1 tables.
"""

from __future__ import annotations

from types import MappingProxyType

from tgpso.terrain.classify import Thresholds
from tgpso.terrain.thresholds import thresholds_from_reference

__all__ = ["ESTIMATE_SOIL", "ESTIMATE_SOIL_REFERENCE_M", "ESTIMATE_TABLE1",
           "ESTIMATE_TABLE1_REFERENCE_M"]

ESTIMATE_TABLE1_REFERENCE_M = MappingProxyType(
    {"rock": 1.8599e-05, "sand": 4.2688e-05, "clay": 2.4015e-04})
"""Mean classified estimate (m) on rock, sand, clay (MuJoCo 4.0.1, dt 1 ms, terrain presets
v1, physics v2)."""
ESTIMATE_SOIL_REFERENCE_M = MappingProxyType(
    {"rock": 1.8599e-05, "sand": 2.2115e-02, "clay": 1.17539e-01})
"""Mean classified estimate (m) on rock, dry-sand, wet-loam (same conditions, soil presets
v2)."""

ESTIMATE_TABLE1: Thresholds = thresholds_from_reference(
    ESTIMATE_TABLE1_REFERENCE_M,
    source="robot estimate, Table 1 set v3: rock 0.0186 mm, sand 0.0427 mm, clay 0.2402 mm "
           "with the built-in Table 1 gaits")
"""0.0282 mm (rock/sand), 0.1013 mm (sand/clay)."""
ESTIMATE_SOIL: Thresholds = thresholds_from_reference(
    ESTIMATE_SOIL_REFERENCE_M,
    source="robot estimate, soil set v3: rock 0.0186 mm, dry-sand 22.11 mm, wet-loam 117.5 mm "
           "with the built-in soil gaits")
"""0.641 mm (rock/sand), 51.0 mm (sand/clay)."""
