"""A controller that walks a fixed schedule of gaits, changing at cycle boundaries.

The simplest policy: it acts on nothing it senses, but exercises the whole closed-loop path
(a decision per gait cycle, phase-continuous gait changes).  It implements
``tgpso.control.protocol.Controller``; with ``detection`` settings it also runs the ground
detector (``tgpso.control.detection``) and logs what it would have detected, never acting on
it: the course's fixed-gait strategies, scored on their detection like the adaptive one.

Given ``dt_s`` at construction it is reset for that step and is also a ``tgpso.sim``
controller (``next_targets``), to walk it with ``Simulator.closed_loop`` directly.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

import numpy as np

from tgpso.control.detection import AdaptiveSettings, GroundDetector, detection_record
from tgpso.control.driver import GaitDriver
from tgpso.control.gait_table import GaitTable
from tgpso.control.protocol import ControlContext, Decision, Landing
from tgpso.gait.families import TRIPOD, GaitFamily
from tgpso.gait.params import GaitParams
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry
from tgpso.sim.sensed import SensedSoFar

__all__ = ["GaitSchedule"]


class GaitSchedule:
    """Walk ``first``; at the start of cycle k switch to ``changes[k]`` (cycle 0 = the first);
    every gait in ``family`` (default tripod)."""

    def __init__(self, first: GaitParams, dt_s: float | None = None,
                 changes: Mapping[int, GaitParams] = MappingProxyType({}),
                 robot: RobotGeometry = DEFAULT_ROBOT, *, ramp_cycles: float = 1.0,
                 transition_cycles: float = 1.0, detection: AdaptiveSettings | None = None,
                 source: str = "a gait schedule", family: GaitFamily = TRIPOD) -> None:
        if any(k < 1 for k in changes):
            raise ValueError("gait schedule: changes start at cycle 1 or later")
        self.first, self.changes, self.source = first, dict(changes), source
        self.ramp_cycles, self.transition_cycles = ramp_cycles, transition_cycles
        self.detection, self.family = detection, family
        self.privileged_channels = (frozenset() if detection is None
                                    else detection.privileged_channels)
        self.log: list[Decision] = []
        self._walk: tuple[GaitDriver, GroundDetector | None] | None = None
        if dt_s is not None:
            self.reset(ControlContext(dt_s, robot))

    def reset(self, context: ControlContext) -> None:
        driver = GaitDriver(context.dt_s, context.robot, ramp_cycles=self.ramp_cycles,
                            transition_cycles=self.transition_cycles, family=self.family)
        detector = (None if self.detection is None
                    else GroundDetector(self.detection, context.dt_s, context.robot,
                                        self.family))
        self._walk = (driver, detector)
        self.log = []

    @property
    def gait_per_cycle(self) -> list[GaitParams | None]:
        """The gait walked in each cycle so far."""
        return [d.gait for d in self.log]

    def decide(self, sensed: SensedSoFar, time_s: float) -> np.ndarray:
        if self._walk is None:
            raise ValueError("gait schedule: call reset(context) before decide()")
        driver, detector = self._walk
        landings: tuple[Landing, ...] = ()
        if detector is not None and sensed.latest is not None and driver.gait is not None:
            landings = detector.sense(sensed.latest, driver.gait.period_s)
        gait = self.changes.get(len(self.log), driver.gait or self.first)
        cycle = driver.cycle(gait)
        self.log.append(Decision(
            time_s, None if detector is None else detector.accepted,
            float("nan") if detector is None else detector.sinkage_m, driver.gait, landings))
        return cycle.joint_targets_rad

    def next_targets(self, so_far: SensedSoFar, time_s: float) -> np.ndarray | None:
        """The ``tgpso.sim`` controller face: ``decide``."""
        return self.decide(so_far, time_s)

    def describe(self) -> dict[str, Any]:
        detected = {} if self.detection is None else detection_record(self.detection)
        if self.family != TRIPOD:
            detected["gait_family"] = self.family.name
        if not self.changes:  # one gait: the table that has it for every class
            return {**detected, "gait_table": GaitTable.uniform(self.first,
                                                                self.source).as_dict()}
        return {**detected, "gait_schedule": {
            "source": self.source, "first": self.first.as_tuple(),
            "changes": {str(k): g.as_tuple() for k, g in sorted(self.changes.items())}}}
