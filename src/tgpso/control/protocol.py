"""The controller protocol: what any controller a course can walk and score implements.

A controller is reset before a walk with a ``ControlContext`` (physics step, robot, seed),
then asked to ``decide`` once per decision interval from what the robot has sensed so far
(``tgpso.sim.sensed.SensedSoFar``: sensed traces only).  A decision is

- a gait choice (``GaitParams``): the task walks one gait cycle of it through a
  phase-continuous oscillator (``tgpso.control.driver.GaitDriver``);
- joint targets, (n, 18) radians, for the next n steps; or
- None: stop walking.

Each decision that walks is logged: the controller appends one ``Decision`` to its ``log``
(what it detected, what it chose), and the course task (``tgpso.tasks.course``) scores any
controller from that log and the trace.  A controller that must see simulator truth (the
oracle of a comparison) names the traces in ``privileged_channels``; by default it has none.
An optional ``describe()`` gives the JSON-ready settings the course record keeps.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from tgpso.control.sensing import SinkageEstimate
from tgpso.gait.params import GaitParams
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry
from tgpso.sim.sensed import SensedSoFar
from tgpso.terrain.classify import TerrainClass

__all__ = ["Action", "ControlContext", "Controller", "Decision", "Landing",
           "controller_name", "description", "error_line",
           "missing_members"]

Action = GaitParams | np.ndarray | None
"""What ``decide`` returns: a gait for the next cycle, joint targets, or None (stop)."""

_CLASSES = frozenset(TerrainClass)


@dataclass(frozen=True)
class ControlContext:
    """What a walk tells a controller before it starts."""

    dt_s: float
    """Physics step (s): the sampling interval of every trace, the targets' step."""
    robot: RobotGeometry = DEFAULT_ROBOT
    seed: int = 0
    """Seed for anything random in the controller (``rng()``); the built-in ones use none."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.dt_s) and self.dt_s > 0):
            raise ValueError(f"control context: dt_s must be positive, got {self.dt_s}")

    def rng(self) -> np.random.Generator:
        """A fresh generator seeded with ``seed``."""
        return np.random.default_rng(self.seed)


@dataclass(frozen=True)
class Landing:
    """One tripod landing as the controller sensed and used it."""

    estimate: SinkageEstimate
    """The robot's estimate, with the feet and samples it read (the judge compares the true
    sinkage of those feet at those instants)."""
    sinkage_m: float
    """The value the controller took: its estimate, or, given privileged access, the truth."""
    classified_m: float
    """The value classified (the adaptive controller: the larger of this and the previous
    landing's value)."""
    observed_class: str
    accepted_class: str | None


@dataclass(frozen=True)
class Decision:
    """One decision: when it was taken, what the controller detected, what it chose."""

    time_s: float
    """Start of the interval the decision walks (s)."""
    detected: str | None
    """The ground class it believes it is on (rock, sand or clay; None: no belief yet)."""
    sinkage_m: float
    """Its sinkage estimate in force (m; NaN: none yet)."""
    gait: GaitParams | None
    """The gait it walks in the interval (None: joint targets of no tripod gait)."""
    landings: tuple[Landing, ...] = ()
    """The landings it sensed since its previous decision."""

    def __post_init__(self) -> None:
        if self.detected is not None and self.detected not in _CLASSES:
            raise ValueError(f"decision: detected must be rock, sand, clay or None, got "
                             f"{self.detected!r}")


@runtime_checkable
class Controller(Protocol):
    """A controller a course can walk and score (see the module docstring)."""

    def reset(self, context: ControlContext) -> None:
        """Forget any earlier walk; the next ``decide`` is the first of a new one."""
        ...

    def decide(self, sensed: SensedSoFar, time_s: float) -> Action:
        """The next interval from ``time_s`` (s) on, from what was sensed so far."""
        ...

    @property
    def log(self) -> Sequence[Decision]:
        """One ``Decision`` per interval walked since ``reset``, in order."""
        ...


_MEMBERS = ("reset", "decide", "log")


def missing_members(obj: object) -> list[str]:
    """The protocol members ``obj`` lacks (``reset()``, ``decide()``, ``log``)."""
    out = [f"{m}()" for m in _MEMBERS[:2] if not callable(getattr(obj, m, None))]
    return out + (["log"] if not hasattr(obj, "log") else [])


def controller_name(controller: object) -> str:
    """``module:QualName`` of a controller's class."""
    cls = type(controller)
    return f"{cls.__module__}:{cls.__qualname__}"


def error_line(exc: BaseException) -> str:
    """``Type: first line of the message`` of an exception."""
    text = str(exc).strip()
    return f"{type(exc).__name__}: {text.splitlines()[0]}" if text else type(exc).__name__


def description(controller: object) -> Mapping[str, Any]:
    """The controller's ``describe()`` (its JSON-ready settings), or its class name."""
    describe = getattr(controller, "describe", None)
    if describe is None:
        return {"controller": controller_name(controller)}
    try:
        found = describe()
    except Exception as exc:
        raise ValueError(f"controller {controller_name(controller)}: describe() failed: "
                         f"{error_line(exc)}") from exc
    if not isinstance(found, Mapping):
        raise ValueError(f"{controller_name(controller)}.describe() must return a mapping, "
                         f"got {type(found).__name__}")
    return dict(found)
