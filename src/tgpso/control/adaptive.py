"""The terrain-adaptive controller: feel the ground, classify it, switch weights and gait.

Once per gait cycle (``decide`` is called at each cycle boundary) it

1. senses the last cycle's landings and debounces their classes
   (``tgpso.control.detection.GroundDetector``: robot sensors only, or, labelled ``oracle``,
   the true sinkage of the same feet, which it then declares in ``privileged_channels``);
2. when the accepted class changes, takes the reward weights of that class
   (``tgpso.terrain.weights_for``) and the class's gait from the gait table, indexed also by
   the ground's sensed slope and roughness when the table has bins for them
   (``GroundDetector.shape``; a table without bins gives the class's gait on any ground); the
   gait driver starts a new gait at the cycle boundary that begins now, with phase-continuous
   joint targets, in the gait family the controller walks (``family``, default tripod;
   its support groups are the landings the detector reads);
3. logs the decision: the class in force, the sinkage it classified last, the gait walked,
   the landings sensed.

Until the first class is accepted the robot walks ``initial_gait`` (default: the table's
rock gait), and the detection is None.  It implements ``tgpso.control.protocol.Controller``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tgpso.control.detection import (
    AdaptiveSettings,
    Debouncer,
    GroundDetector,
    Sensing,
    detection_record,
)
from tgpso.control.driver import GaitDriver
from tgpso.control.gait_table import GaitTable
from tgpso.control.oracle import oracle_sinkage_m
from tgpso.control.protocol import ControlContext, Decision, Landing
from tgpso.gait.families import TRIPOD, GaitFamily
from tgpso.gait.params import GaitParams
from tgpso.sim.sensed import SensedSoFar
from tgpso.terrain.classify import TerrainClass
from tgpso.terrain.weights import ObjectiveWeights, weights_for

__all__ = ["AdaptiveController", "AdaptiveSettings", "Debouncer", "Landing", "Sensing",
           "oracle_sinkage_m"]


class AdaptiveController:
    """Walks the gait table's gait for the sensed class (a ``control.Controller``)."""

    def __init__(self, table: GaitTable, settings: AdaptiveSettings, *,
                 initial_gait: GaitParams | None = None, family: GaitFamily = TRIPOD) -> None:
        self.table, self.settings, self.family = table, settings, family
        self.initial_gait = initial_gait or table.gait_for(TerrainClass.ROCK)
        self.privileged_channels = settings.privileged_channels
        self.log: list[Decision] = []
        self._walk: tuple[GaitDriver, GroundDetector] | None = None

    def reset(self, context: ControlContext) -> None:
        s = self.settings
        self._walk = (GaitDriver(context.dt_s, context.robot, ramp_cycles=s.ramp_cycles,
                                 transition_cycles=s.transition_cycles, family=self.family),
                      GroundDetector(s, context.dt_s, context.robot, self.family))
        self.log = []

    @property
    def detected(self) -> str | None:
        """The class accepted so far (None before the first)."""
        return None if self._walk is None else self._walk[1].accepted

    @property
    def weights(self) -> ObjectiveWeights | None:
        """The reward weights of the class accepted (None before the first)."""
        return None if self.detected is None else weights_for(self.detected)

    def decide(self, sensed: SensedSoFar, time_s: float) -> np.ndarray:
        if self._walk is None:
            raise ValueError("adaptive controller: call reset(context) before decide()")
        driver, detector = self._walk
        landings: tuple[Landing, ...] = ()
        if sensed.latest is not None and driver.gait is not None:
            landings = detector.sense(sensed.latest, driver.gait.period_s)
        detected = detector.accepted
        shape = detector.shape
        gait = (self.table.gait_for(detected, shape.slope_deg, shape.roughness_m)
                if detected is not None else driver.gait or self.initial_gait)
        cycle = driver.cycle(gait)
        self.log.append(Decision(time_s, detected, detector.sinkage_m, driver.gait, landings))
        return cycle.joint_targets_rad

    def describe(self) -> dict[str, Any]:
        family = {} if self.family == TRIPOD else {"gait_family": self.family.name}
        return {**detection_record(self.settings), **family,
                "gait_table": self.table.as_dict()}
