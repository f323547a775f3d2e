"""The terrain-adaptive controller: feel the ground, classify it, switch weights and gait.

Once per gait cycle (``next_targets`` is called at each cycle boundary) it

1. reads the last cycle's sensor samples and estimates the sinkage at every tripod landing in
   them (``tgpso.control.sensing``: robot sensors only; or, labelled ``oracle``, the true
   sinkage of the same feet against the known ground plane);
2. classifies each estimate with sinkage thresholds and debounces the classes
   (``Debouncer``: a new class is accepted only after ``confirm_landings`` consecutive
   landings agree, so one noisy step does not flip it);
3. when the accepted class changes, takes the reward weights of that class
   (``tgpso.terrain.weights_for``) and asks the gait oscillator for the class's gait from the
   gait table; the oscillator starts it at the cycle boundary that begins now, with
   phase-continuous joint targets.

Until the first class is accepted the robot walks ``initial_gait`` (default: the table's
rock gait), and the detection is None.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from tgpso.control.gait_table import GaitTable
from tgpso.control.sensing import EstimatorSettings, SinkageEstimate, estimate_sinkage
from tgpso.gait.oscillator import GaitOscillator
from tgpso.gait.params import GaitParams
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry
from tgpso.signals import Signals
from tgpso.sim.closed_loop import SignalsSoFar
from tgpso.terrain.classify import TerrainClass, Thresholds, classify
from tgpso.terrain.weights import ObjectiveWeights, weights_for

__all__ = ["AdaptiveController", "AdaptiveSettings", "CycleDecision", "Debouncer", "Landing",
           "Sensing", "oracle_sinkage_m"]

Sensing = Literal["robot", "oracle"]


@dataclass(frozen=True)
class AdaptiveSettings:
    """How the controller senses, classifies and switches."""

    thresholds: Thresholds
    sensing: Sensing = "robot"
    """"robot": estimator on encoders, IMU and foot forces; "oracle": true sinkage below the
    known ground plane (simulator truth, for comparison only)."""
    confirm_landings: int = 3
    """Consecutive landings of one class needed to accept it (1 = no debouncing)."""
    estimator: EstimatorSettings = field(default_factory=EstimatorSettings)
    ramp_cycles: float = 1.0
    transition_cycles: float = 1.0

    def __post_init__(self) -> None:
        if self.sensing not in ("robot", "oracle"):
            raise ValueError(f"adaptive: sensing must be robot or oracle, got {self.sensing!r}")
        if self.confirm_landings < 1:
            raise ValueError("adaptive: confirm_landings must be >= 1")


class Debouncer:
    """Accepts a class once ``confirm`` consecutive observations agree on it."""

    def __init__(self, confirm: int) -> None:
        if confirm < 1:
            raise ValueError("debouncer: confirm must be >= 1")
        self.confirm = confirm
        self.stable: str | None = None
        self._candidate: str | None = None
        self._count = 0

    def update(self, label: str) -> str | None:
        """The accepted class after observing ``label``."""
        if label == self.stable:
            self._candidate, self._count = None, 0
            return self.stable
        if label == self._candidate:
            self._count += 1
        else:
            self._candidate, self._count = label, 1
        if self._count >= self.confirm:
            self.stable, self._candidate, self._count = label, None, 0
        return self.stable


@dataclass(frozen=True)
class Landing:
    """One tripod landing as the controller used it."""

    estimate: SinkageEstimate
    sinkage_m: float
    """The sensed value: the robot's estimate, or the oracle's truth."""
    classified_m: float
    """The value classified: the larger of this and the previous landing's sensed value."""
    observed_class: str
    accepted_class: str | None


@dataclass(frozen=True)
class CycleDecision:
    """What the controller walked in one gait cycle, decided at its start."""

    index: int
    start_step: int
    n_steps: int
    detected: str | None
    """The accepted class in force for this cycle (None before the first)."""
    gait: GaitParams
    """The gait the oscillator walks (or blends towards) in this cycle."""
    weights: ObjectiveWeights | None
    gait_params: np.ndarray = field(repr=False, compare=False)
    """(n, 3) (L, H, f) in force at every sample of the cycle (blended in a transition)."""


def oracle_sinkage_m(signals: Signals, estimate: SinkageEstimate, first_sample: int = 0) -> float:
    """True sinkage (m) of the estimate's supporting feet at its contact instants, against the
    known ground plane (simulator truth: ``foot_pos_m`` and ``ground_height_m``).

    ``signals`` holds samples from ``first_sample`` on of the whole record.
    """
    feet = list(estimate.support_feet)
    values = []
    for c in estimate.contact_samples:
        r = c - first_sample
        rows = [max(r - 1, 0), r]
        z = signals.foot_pos_m[rows][:, feet, 2].mean(axis=0)
        surface = signals.ground_height_m[rows][:, feet].mean(axis=0)
        values.append(float(np.mean(surface + signals.foot_radius_m - z)))
    return float(np.mean(values))


class AdaptiveController:
    """A ``tgpso.sim.Controller`` that walks the gait table's gait for the sensed class."""

    def __init__(self, table: GaitTable, settings: AdaptiveSettings, dt_s: float,
                 robot: RobotGeometry = DEFAULT_ROBOT,
                 initial_gait: GaitParams | None = None) -> None:
        self.table, self.settings, self.dt_s, self.robot = table, settings, dt_s, robot
        first = initial_gait or table.gait_for(TerrainClass.ROCK)
        self.oscillator = GaitOscillator(first, dt_s, robot, ramp_cycles=settings.ramp_cycles,
                                         transition_cycles=settings.transition_cycles)
        self.debouncer = Debouncer(settings.confirm_landings)
        self.detected: str | None = None
        self.weights: ObjectiveWeights | None = None
        self.cycles: list[CycleDecision] = []
        self.landings: list[Landing] = []
        self._previous: Signals | None = None
        self._steps = 0
        self._accepted_until = 0

    def next_targets(self, so_far: SignalsSoFar, time_s: float) -> np.ndarray | None:
        latest = so_far.latest
        if latest is not None:
            self._sense(latest)
        if self.detected is not None and self.table.gait_for(self.detected) != (
                self.oscillator.gait):
            self.oscillator.request(self.table.gait_for(self.detected))
        cycle = self.oscillator.next_cycle()
        n = cycle.joint_targets_rad.shape[0]
        self.cycles.append(CycleDecision(len(self.cycles), self._steps, n, self.detected,
                                         self.oscillator.gait, self.weights, cycle.gait_params))
        self._steps += n
        return cycle.joint_targets_rad

    def _sense(self, latest: Signals) -> None:
        """Landings of the record's newest samples (a tail of the previous part gives them
        their preceding swing)."""
        period_s = self.oscillator.gait.period_s
        margin = round((self.settings.estimator.group_window_cycles * period_s
                        + self.settings.estimator.stance.bridge_gap_s + 0.02) / self.dt_s)
        window = latest
        if self._previous is not None:
            tail = min(self._previous.n_steps, margin + round(period_s / self.dt_s))
            window = Signals.concat([self._previous.select(slice(-tail, None)), latest])
        first = round(window.time_s[0] / self.dt_s)
        until = max(self._accepted_until, first + window.n_steps - margin)
        estimates = estimate_sinkage(window.joint_pos_rad, window.body_quat,
                                     window.foot_force_n, self.dt_s, period_s, first,
                                     self._accepted_until, until, self.robot,
                                     self.settings.estimator, window.gravity_mps2)
        self._accepted_until = until
        self._previous = latest
        for e in estimates:
            value = (e.sinkage_m if self.settings.sensing == "robot"
                     else oracle_sinkage_m(window, e, first))
            # Each landing's estimate is a lower bound of the supporting tripod's sinkage (a
            # landing foot is at or below the surface): classify the larger of the last two,
            # one landing of each tripod.
            recent = [value] + [ln.sinkage_m for ln in self.landings[-1:]]
            classified = max(recent)
            observed = classify(classified, self.settings.thresholds)
            accepted = self.debouncer.update(observed)
            self.landings.append(Landing(e, value, classified, observed, accepted))
        if self.debouncer.stable is not None and self.debouncer.stable != self.detected:
            self.detected = self.debouncer.stable
            self.weights = weights_for(self.detected)
