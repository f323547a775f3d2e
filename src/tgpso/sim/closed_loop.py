"""Closed-loop rollouts: a controller chooses the next targets from the signals so far.

At each decision interval the controller gets what the robot has sensed so far
(``SensedSoFar``: the sensed traces only, ``tgpso.sim.sensed``; privileged ones only if it
names them in its ``privileged_channels``) and returns the joint targets for the next
interval, (n, 18) radians, or None to stop.  The whole record (``SignalsSoFar``, truth
included) stays with the loop and its ``stop`` rule, the judge's (e.g. a finish line).  The
interval is rolled out from the state the previous one ended in, so physics (and any ground
state) runs on without a seam; only the solver's warm start begins afresh at each interval
(differences of the order of the solver tolerance).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np

from tgpso.model.scene import Scene
from tgpso.signals import Signals
from tgpso.sim.recording import Trace
from tgpso.sim.rollout import RolloutOutput
from tgpso.sim.sensed import SensedSoFar, granted_channels

__all__ = ["Controller", "SensedSoFar", "SignalsSoFar", "Steppable", "privileged_channels",
           "run_closed_loop"]


class SignalsSoFar:
    """The record up to now, truth included (the judge's): the last interval, and the whole
    (concatenated on demand)."""

    def __init__(self) -> None:
        self._parts: list[Signals] = []
        self._whole: Signals | None = None

    def append(self, part: Signals) -> None:
        self._parts.append(part)
        self._whole = None

    @property
    def n_intervals(self) -> int:
        return len(self._parts)

    @property
    def latest(self) -> Signals | None:
        """The signals of the last interval (None before the first)."""
        return self._parts[-1] if self._parts else None

    def whole(self) -> Signals | None:
        """Every sample so far as one record (None before the first interval)."""
        if not self._parts:
            return None
        if self._whole is None:
            self._whole = Signals.concat(self._parts)
        return self._whole


class Controller(Protocol):
    """Anything that returns the next interval's joint targets from what it sensed so far.

    It may name privileged traces it is to be given on purpose in a ``privileged_channels``
    attribute (a collection of ``Signals`` field names; none if it has no such attribute)."""

    def next_targets(self, so_far: SensedSoFar, time_s: float) -> np.ndarray | None:
        """(n, 18) joint targets (rad) from ``time_s`` on, or None to stop."""
        ...


def privileged_channels(controller: object) -> frozenset[str]:
    """The privileged traces ``controller`` declares it reads (its ``privileged_channels``)."""
    names = getattr(controller, "privileged_channels", ())
    if isinstance(names, str):
        raise ValueError(f"{type(controller).__name__}.privileged_channels must be a "
                         f"collection of trace names, got the string {names!r}")
    return frozenset(names)


class Steppable(Protocol):
    """What the loop needs of a simulator (``tgpso.sim.simulator.Simulator``)."""

    @property
    def dt_s(self) -> float: ...

    @property
    def initial_state(self) -> np.ndarray: ...

    @property
    def settle_failure(self) -> str | None: ...

    @property
    def scene(self) -> Scene: ...

    def open_loop(self, controls: np.ndarray,
                  initial_state: np.ndarray | None = None) -> RolloutOutput: ...

    def trace(self, out: RolloutOutput, b: int, failure: str | None = None,
              start_step: int = 0) -> Trace: ...


def run_closed_loop(sim: Steppable, controller: Controller, max_steps: int, *,
                    stop: Callable[[Signals], bool] | None = None) -> Trace:
    """Roll ``controller`` out on ``sim`` from its standing state for at most ``max_steps``;
    ``stop`` (the judge's rule) sees each interval's whole signals, truth included, and ends
    the walk before the controller is asked again when it returns True."""
    if max_steps < 1:
        raise ValueError("closed loop: max_steps must be >= 1")
    so_far = SignalsSoFar()
    sensed = SensedSoFar(granted_channels(privileged_channels(controller)))
    state = sim.initial_state
    qpos: list[np.ndarray] = []
    ground: list[np.ndarray] = []
    failure = sim.settle_failure
    steps = 0
    while failure is None and steps < max_steps:
        if stop is not None and so_far.latest is not None and stop(so_far.latest):
            break
        targets = controller.next_targets(sensed, steps * sim.dt_s)
        if targets is None:
            break
        targets = np.asarray(targets, dtype=np.float64)[: max_steps - steps]
        if targets.ndim != 2 or targets.shape[0] == 0:
            raise ValueError(f"closed loop: controller returned targets of shape "
                             f"{targets.shape}, expected (n >= 1, {sim.scene.model.nu})")
        out = sim.open_loop(targets[None], state)
        trace = sim.trace(out, 0, start_step=steps)
        assert trace.signals is not None
        part = trace.signals.copy()
        so_far.append(part)
        sensed.append(part)
        if trace.qpos is not None:
            qpos.append(trace.qpos)
        if trace.ground_state is not None:
            ground.append(trace.ground_state)
        failure, state = trace.failure, trace.final_state
        steps += targets.shape[0]
    whole = so_far.whole()
    return Trace(whole, failure if whole is not None else (failure or "no signals"), state,
                 np.concatenate(qpos) if qpos else None,
                 np.concatenate(ground) if ground else None)

