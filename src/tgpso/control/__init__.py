"""Controllers behind one protocol, and what they are built from.

- ``protocol``: ``Controller`` (``reset``, ``decide`` per interval, a ``log`` of
  ``Decision``), ``ControlContext``; what a course walks and scores, built in or a user's;
- ``adaptive``: feel the ground, classify it (debounced), switch weights and gait;
- ``scheduled``: a fixed gait schedule (optionally sensing for the record: the course's
  fixed-gait strategies);
- ``detection``: sinkage per landing -> a debounced class; ``sensing``: sinkage as the robot
  senses it (encoders, IMU, foot forces); ``oracle``: the truth of the same landing (the
  judge's, or a controller's given privileged access on purpose);
- ``driver``: gait choices -> joint targets through the phase oscillator; ``stepping``: a
  controller stepped by the closed loop (``tgpso.sim``); ``plugin``: a user's controller
  loaded from ``module:Class``;
- ``gait_table``: terrain class -> gait, built in or from results; ``thresholds``: the
  course's choice of the sets calibrated on the robot's own estimate (values in
  ``tgpso.terrain.threshold_sets``: ``estimate-table1``, ``estimate-soil``).

A controller sees only sensed traces (``tgpso.sim.sensed.SensedSoFar``); one that names
privileged ones in ``privileged_channels`` is given them, and nothing else is.
"""

from tgpso.control.adaptive import AdaptiveController
from tgpso.control.detection import AdaptiveSettings, Debouncer, GroundDetector
from tgpso.control.driver import GaitDriver
from tgpso.control.gait_table import (
    SOIL_GAITS,
    TABLE1_GAITS,
    GaitTable,
    gait_table_from_results,
    gait_table_from_toml,
)
from tgpso.control.oracle import oracle_sinkage_m
from tgpso.control.protocol import Action, ControlContext, Controller, Decision, Landing
from tgpso.control.scheduled import GaitSchedule
from tgpso.control.sensing import EstimatorSettings, SinkageEstimate, estimate_sinkage
from tgpso.control.stepping import ControllerError, Stepping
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
    "Action",
    "AdaptiveController",
    "AdaptiveSettings",
    "ControlContext",
    "Controller",
    "ControllerError",
    "Debouncer",
    "Decision",
    "EstimatorSettings",
    "GaitDriver",
    "GaitSchedule",
    "GaitTable",
    "GroundDetector",
    "Landing",
    "SinkageEstimate",
    "Stepping",
    "estimate_sinkage",
    "gait_table_from_results",
    "gait_table_from_toml",
    "oracle_sinkage_m",
    "robot_thresholds",
]
