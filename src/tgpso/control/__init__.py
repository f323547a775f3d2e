"""Control policies for closed-loop walking: they implement ``tgpso.sim.Controller`` (next
targets from the signals so far) and choose gaits.

- ``scheduled``: a fixed gait schedule;
- ``sensing``: sinkage as the robot senses it (encoders, IMU, foot forces);
- ``adaptive``: feel the ground, classify it (debounced), switch weights and gait;
- ``gait_table``: terrain class -> gait, built in or from results; ``thresholds``: the
  course's choice of the sets calibrated on the robot's own estimate (values in
  ``tgpso.terrain.threshold_sets``: ``estimate-table1``, ``estimate-soil``).
"""

from tgpso.control.adaptive import AdaptiveController, AdaptiveSettings, Debouncer
from tgpso.control.gait_table import (
    SOIL_GAITS,
    TABLE1_GAITS,
    GaitTable,
    gait_table_from_results,
    gait_table_from_toml,
)
from tgpso.control.scheduled import GaitSchedule
from tgpso.control.sensing import EstimatorSettings, SinkageEstimate, estimate_sinkage
from tgpso.control.thresholds import (
    ROBOT_SOIL_THRESHOLDS,
    ROBOT_TABLE1_THRESHOLDS,
    robot_thresholds,
)

__all__ = [
    "ROBOT_SOIL_THRESHOLDS",
    "ROBOT_TABLE1_THRESHOLDS",
    "SOIL_GAITS",
    "TABLE1_GAITS",
    "AdaptiveController",
    "AdaptiveSettings",
    "Debouncer",
    "EstimatorSettings",
    "GaitSchedule",
    "GaitTable",
    "SinkageEstimate",
    "estimate_sinkage",
    "gait_table_from_results",
    "gait_table_from_toml",
    "robot_thresholds",
]
