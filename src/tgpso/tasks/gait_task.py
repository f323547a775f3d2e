"""The task "evaluate one gait on one terrain": from recorded signals to a scored Evaluation.

The measurement window (``tgpso.tasks.protocol``), the metrics, the constraints, the terrain
class detected from sinkage, the reward weights it selects and the reward live here, above
the simulator: ``score`` is a pure function of the signals and the settings.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from tgpso.gait.families import TRIPOD, GaitFamily
from tgpso.gait.params import GaitParams
from tgpso.ground.base import GroundModel
from tgpso.metrics.constraints import (
    BODY_CONTACT,
    DEFAULT_LIMITS,
    ConstraintLimits,
    violated_constraints,
)
from tgpso.metrics.incline import InclineMetrics, incline_metrics
from tgpso.metrics.summary import DEFAULT_SETTINGS, Metrics, MetricsSettings, compute_metrics
from tgpso.metrics.window import window_slice
from tgpso.model.scene import PhysicsSettings
from tgpso.reward import (
    DEFAULT_CONSTANTS,
    DEFAULT_POLICY,
    RewardConstants,
    RewardResult,
    ViolationPolicy,
    compute_reward,
    constraint_excess,
    failed_reward,
)
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry
from tgpso.signals import Signals
from tgpso.tasks.protocol import Protocol
from tgpso.tasks.records import evaluation_record
from tgpso.tasks.settings_record import dataclass_from_record
from tgpso.terrain.classify import Thresholds, classify
from tgpso.terrain.thresholds import CALIBRATED_THRESHOLDS
from tgpso.terrain.weights import weights_for

__all__ = ["Evaluation", "EvaluatorSettings", "score"]


@dataclass(frozen=True)
class EvaluatorSettings:
    """Everything an evaluation depends on besides the gait and the terrain."""

    protocol: Protocol = field(default_factory=Protocol)
    physics: PhysicsSettings = field(default_factory=PhysicsSettings)
    metrics: MetricsSettings = DEFAULT_SETTINGS
    limits: ConstraintLimits = DEFAULT_LIMITS
    reward: RewardConstants = DEFAULT_CONSTANTS
    policy: ViolationPolicy = DEFAULT_POLICY
    thresholds: Thresholds = CALIBRATED_THRESHOLDS
    weights_from: Literal["detected", "true"] = "detected"
    """Reward weights of the terrain class detected from sinkage (the paper's method) or of the
    class the simulated terrain stands for (its ``terrain_class``)."""
    swing_profile: Literal["body-cycloid", "ground-cycloid"] = "body-cycloid"

    def __post_init__(self) -> None:
        if self.weights_from not in ("detected", "true"):
            raise ValueError("evaluator: weights_from must be 'detected' or 'true'")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, record: object, where: str = "evaluator") -> EvaluatorSettings:
        """The settings a ``to_dict`` record (e.g. a results file's ``evaluator``) describes;
        ValueError naming the key for one it cannot rebuild."""
        return dataclass_from_record(cls, record, where)


@dataclass(frozen=True)
class Evaluation:
    """One gait on one terrain: measured metrics, terrain class, reward with its terms."""

    gait: GaitParams
    terrain: str
    detected_terrain: str | None
    metrics: Metrics | None
    reward: RewardResult
    window_s: tuple[float, float]
    qpos: np.ndarray | None = field(default=None, repr=False, compare=False)
    """(T, nq) generalised positions every step, when the evaluator was asked to record them."""
    incline: InclineMetrics | None = field(default=None, repr=False, compare=False)
    """Progress along the path, the potential-energy term, pitch and roll, fell / stuck
    (``tgpso.metrics.incline``): reported beside the record, not in it (None: not measured)."""
    family: GaitFamily = TRIPOD
    """The gait family walked (at its duty factor); with ``gait``, the named parameter vector
    ``family.named_parameters(gait)``."""

    @property
    def outcome(self) -> str:
        """"failed" (the simulation), else the walk's: "walked", "fell" or "stuck"."""
        if self.incline is None:
            return "failed"
        return self.incline.outcome

    def surface_dict(self) -> dict[str, Any]:
        """The incline metrics and the outcome (what ``tgpso evaluate --json`` adds to the
        record; None values when nothing was measured)."""
        keys = [f.name for f in dataclasses.fields(InclineMetrics) if f.name != "outcome"]
        values = self.incline.to_dict() if self.incline is not None else dict.fromkeys(keys)
        return {**{k: values[k] for k in keys}, "outcome": self.outcome}

    @property
    def failed(self) -> bool:
        return self.reward.failed

    @property
    def slip_ratio(self) -> float:
        """1 - v / (L f): the share of the ideal speed lost (0 on firm ground, 1 when the robot
        walks in place); NaN when the gait has no ideal speed or nothing was measured."""
        ideal = self.gait.ideal_speed_mps
        if self.metrics is None or ideal <= 0:
            return math.nan
        return 1.0 - self.metrics.speed_mps / ideal

    def to_dict(self) -> dict[str, Any]:
        """Flat record: gait, terrain, headline keys, every metric and every reward term
        (``tgpso.tasks.records.EVALUATION_COLUMNS``)."""
        return evaluation_record(self)


def score(gait: GaitParams, ground: GroundModel, signals: Signals | None, reason: str | None,
          settings: EvaluatorSettings, robot: RobotGeometry = DEFAULT_ROBOT, *,
          family: GaitFamily = TRIPOD) -> Evaluation:
    """Score one rollout of ``gait`` walked in ``family`` on ``ground`` (``reason``: why it
    failed, or None)."""
    s = settings
    window = s.protocol.window_s(gait)
    if reason or signals is None:
        reason = reason or "no signals"
        return Evaluation(gait, ground.name, None, None,
                          failed_reward(reason, None, (), s.reward), window, family=family)
    metrics = compute_metrics(signals, window, robot, s.metrics,
                              support_scale_m=family.support_scale_m(robot))
    violations = violated_constraints(metrics, s.limits, robot)
    detected = classify(metrics.sinkage_m, s.thresholds)
    weights = weights_for(detected if s.weights_from == "detected" else _true_class(ground))
    if BODY_CONTACT in violations:
        clearance = metrics.min_body_clearance_m
        reward = failed_reward(
            f"body_on_ground: body clearance {clearance:.4f} m", weights, violations, s.reward
        )
    else:
        excess = (constraint_excess(metrics, s.limits, robot) if s.policy.mode == "ramp"
                  else None)
        reward = compute_reward(metrics, weights, violations, s.reward, s.policy, excess=excess)
    incline = incline_metrics(signals.select(window_slice(signals.time_s, window)),
                              metrics.energy_j, robot.total_mass_kg, gait.period_s,
                              metrics.min_body_clearance_m, s.metrics.min_distance_m)
    return Evaluation(gait, ground.name, detected, metrics, reward, window, incline=incline,
                      family=family)


def _true_class(ground: GroundModel) -> str:
    if ground.terrain_class is None:
        raise ValueError(f"evaluator: terrain {ground.name!r} has no class (give it `class = "
                         "\"rock\"|\"sand\"|\"clay\"` in its file) or use weights_from='detected'")
    return ground.terrain_class
