"""A ``control.Controller`` stepped by the closed loop: decisions in, joint targets out, and
each walked interval paired with the decision the controller logged for it.

``Stepping(controller, context)`` resets the controller and is the ``tgpso.sim`` controller
the loop calls (``next_targets``): it hands ``decide`` the sensed record, walks a gait choice
one cycle through its own ``GaitDriver``, passes joint targets on, and checks that every
interval walked was logged (exactly one new ``Decision``).  A controller's own error is one
``ControllerError`` line naming it and the time; the original is its cause.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from tgpso.control.driver import GaitDriver
from tgpso.control.protocol import (
    ControlContext,
    Controller,
    Decision,
    controller_name,
    error_line,
)
from tgpso.gait.params import GaitParams
from tgpso.sim.closed_loop import privileged_channels
from tgpso.sim.sensed import SensedSoFar

__all__ = ["ControllerError", "Interval", "Stepping"]

T = TypeVar("T")


class ControllerError(ValueError):
    """A controller failed or broke the protocol during a walk."""


@dataclass(frozen=True)
class Interval:
    """One decision interval as walked: its samples and the decision logged for it."""

    start_step: int
    n_steps: int
    """Targets the controller gave (the walk may end inside the interval)."""
    decision: Decision
    gait: GaitParams | None
    """The gait walked: the choice (driven here) or what the decision says it walked."""


class Stepping:
    """The loop's face of ``controller`` (reset with ``context`` here)."""

    def __init__(self, controller: Controller, context: ControlContext) -> None:
        self.controller, self.context = controller, context
        self.name = controller_name(controller)
        self.privileged_channels = privileged_channels(controller)
        self.intervals: list[Interval] = []
        self._driver = GaitDriver(context.dt_s, context.robot)
        self._steps = 0
        self._call("reset()", 0.0, lambda: controller.reset(context))

    def _call(self, what: str, time_s: float, fn: Callable[[], T]) -> T:
        try:
            return fn()
        except ControllerError:
            raise
        except Exception as exc:  # a user's controller: its error, named, in one line
            raise ControllerError(f"controller {self.name}: {what} at t = {time_s:.3f} s "
                                  f"failed: {error_line(exc)}") from exc

    def next_targets(self, so_far: SensedSoFar, time_s: float) -> np.ndarray | None:
        logged = len(self.controller.log)
        action = self._call("decide()", time_s,
                            lambda: self.controller.decide(so_far, time_s))
        if action is None:
            return None
        log = self.controller.log
        if len(log) != logged + 1:
            raise ControllerError(f"controller {self.name}: decide() at t = {time_s:.3f} s "
                                  f"logged {len(log) - logged} decisions; log exactly one "
                                  "Decision per interval it walks")
        decision = log[-1]
        if not isinstance(decision, Decision):
            raise ControllerError(f"controller {self.name}: its log holds a "
                                  f"{type(decision).__name__}, not a Decision")
        if isinstance(action, GaitParams):
            targets = self._driver.cycle(action).joint_targets_rad
            gait: GaitParams | None = self._driver.gait
        else:
            targets = np.asarray(action, dtype=np.float64)
            gait = decision.gait
        self.intervals.append(Interval(self._steps, int(targets.shape[0]) if targets.ndim
                                       else 0, decision, gait))
        self._steps += targets.shape[0] if targets.ndim else 0
        return targets
