"""An example controller of your own: walk long fast steps on firm ground, slow high ones
where the feet sink.

    tgpso course --course rock:2,dry-sand:2 \
        --strategy examples/controllers/slow_on_soft.py:SlowOnSoft

It implements ``tgpso.control.Controller``: ``reset`` before a walk, ``decide`` once per gait
cycle from what the robot sensed (``sensed``: encoders, IMU, foot forces; a simulator truth
such as ``ground_height_m`` raises ``PrivilegedTraceError``), and a ``log`` with one
``Decision`` per cycle (what it detected, the gait it chose) that the course scores.  It
returns a gait choice; the course walks one cycle of it, phase-continuously.
"""

from __future__ import annotations

import math

from tgpso.control import ControlContext, Decision, Landing, estimate_sinkage
from tgpso.gait.params import GaitParams
from tgpso.sim.sensed import SensedSignals, SensedSoFar

FIRM_GAIT = GaitParams(0.26, 0.012, 1.97)
"""Long, low, fast steps (about the built-in rock optimum)."""
SOFT_GAIT = GaitParams(0.2, 0.1, 1.2)
"""Shorter, slower steps that lift 10 cm, clear of a sunken foot."""


class SlowOnSoft:
    """Firm gait until a landing's sinkage estimate exceeds ``soft_m``; soft gait after."""

    def __init__(self, soft_m: float = 0.005) -> None:
        self.soft_m = soft_m
        self.log: list[Decision] = []

    def reset(self, context: ControlContext) -> None:
        self.dt_s = context.dt_s
        self.robot = context.robot
        self.log = []
        self.gait = FIRM_GAIT
        self.sinkage_m = math.nan
        self._previous: SensedSignals | None = None
        self._until = 0

    def decide(self, sensed: SensedSoFar, time_s: float) -> GaitParams:
        latest = sensed.latest
        landings = self._sense(latest) if latest is not None else ()
        soft = self.sinkage_m > self.soft_m  # NaN (nothing sensed yet) is firm
        self.gait = SOFT_GAIT if soft else FIRM_GAIT
        self.log.append(Decision(time_s, "sand" if soft else "rock", self.sinkage_m,
                                 self.gait, landings))
        return self.gait

    def _sense(self, latest: SensedSignals) -> tuple[Landing, ...]:
        """The sinkage of the landings in the newest cycle (the cycle before gives the first
        of them its swing; the last few samples wait for the next cycle)."""
        period_s = self.gait.period_s
        window = latest
        if self._previous is not None:
            tail = min(self._previous.n_steps, round(period_s / self.dt_s))
            window = SensedSignals.concat([self._previous.select(slice(-tail, None)), latest])
        self._previous = latest
        first = round(window.time_s[0] / self.dt_s)
        until = first + window.n_steps - round(0.3 * period_s / self.dt_s)
        found = estimate_sinkage(window.joint_pos_rad, window.body_quat, window.foot_force_n,
                                 self.dt_s, period_s, first, self._until, until, self.robot,
                                 gravity_mps2=window.gravity_mps2)
        self._until = max(self._until, until)
        if found:
            self.sinkage_m = max(e.sinkage_m for e in found)
        label = "sand" if self.sinkage_m > self.soft_m else "rock"
        # logged with the feet and samples it read, the course scores the estimate's error
        return tuple(Landing(e, e.sinkage_m, e.sinkage_m, label, label) for e in found)
