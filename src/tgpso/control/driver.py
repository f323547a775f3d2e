"""Gait choices -> joint targets: one gait cycle at a time through a phase oscillator.

``GaitDriver.cycle(gait)`` walks the next gait cycle of ``gait``: the first choice starts the
oscillator (``tgpso.gait.oscillator.GaitOscillator``, ramping in from standing), a different
one is requested at the cycle boundary that begins now (a phase-continuous transition), the
same one goes on unchanged.  The built-in controllers drive their gaits with it, and the
course task drives the gait choices of any controller with it, so a gait walked is the same
joint targets whoever chose it.
"""

from __future__ import annotations

from tgpso.gait.families import TRIPOD, GaitFamily
from tgpso.gait.oscillator import CycleTargets, GaitOscillator
from tgpso.gait.params import GaitParams
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry

__all__ = ["GaitDriver"]


class GaitDriver:
    """One gait cycle of joint targets per call, for the gait chosen (in ``family``)."""

    def __init__(self, dt_s: float, robot: RobotGeometry = DEFAULT_ROBOT, *,
                 ramp_cycles: float = 1.0, transition_cycles: float = 1.0,
                 family: GaitFamily = TRIPOD) -> None:
        if not (ramp_cycles > 0 and transition_cycles > 0):
            raise ValueError("gait driver: ramp_cycles and transition_cycles must be > 0")
        self.dt_s, self.robot, self.family = dt_s, robot, family
        self.ramp_cycles, self.transition_cycles = ramp_cycles, transition_cycles
        self._oscillator: GaitOscillator | None = None

    @property
    def gait(self) -> GaitParams | None:
        """The gait of the last cycle walked (None before the first)."""
        return None if self._oscillator is None else self._oscillator.gait

    def cycle(self, gait: GaitParams) -> CycleTargets:
        """The next gait cycle, walking (or blending into) ``gait``."""
        if self._oscillator is None:
            self._oscillator = GaitOscillator(gait, self.dt_s, self.robot,
                                              ramp_cycles=self.ramp_cycles,
                                              transition_cycles=self.transition_cycles,
                                              family=self.family)
        elif gait != self._oscillator.gait:
            self._oscillator.request(gait)
        return self._oscillator.next_cycle()
