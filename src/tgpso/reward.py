"""Objectives -> reward -> fitness, returned with every named term (SPEC section 5).

speed      = clip((v - v_min) / (v_max - v_min), 0, 1)
stability  = w1 exp(-sigma_z / sigma_max) + w2 D (1 - min(eps/mu, cap))
efficiency = clip(1 - (COT - COT_min) / (COT_max - COT_min), 0, 1)
reward F   = lambda . (speed, stability, efficiency) - penalty, in [0, 1]
fitness    = exp(-alpha F)  (what the optimizers minimise)

A metric that is NaN scores 0 in its term (an infinite COT scores 0 as well), so a broken
measurement can never look good.  A failed evaluation has reward 0 and fitness 1.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

from tgpso.metrics.constraints import (
    COM_FLUCTUATION,
    DEFAULT_LIMITS,
    JOINT_TORQUE,
    SINKAGE,
    ConstraintLimits,
)
from tgpso.metrics.summary import Metrics
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry
from tgpso.terrain.weights import ObjectiveWeights

_SUM_TOL = 1e-9


@dataclass(frozen=True)
class RewardConstants:
    """Normalisation constants of the objectives; ``version`` is recorded with every result.

    Read off a survey of the search box (``tgpso calibrate --survey 200 --seed 1 --json``:
    200 Latin-hypercube gaits on each of rock, sand and clay, stored in
    docs/calibration-survey.json) so that each term spans the walking gaits (v > 0.1 m/s):
    sigma_max ~ p95 of their sigma_z, COT_min ~ p1 and COT_max ~ p90 of their COT, pooled
    over the terrains by the median and rounded.  The paper gives none of these; SPEC
    section 5 asks for exactly this procedure.
    Version "2" (physics version 2, COT from the applied servo torque): sigma_max 5.82 mm ->
    0.006 m, COT_min 0.296 -> 0.3, COT_max p90 1.65-1.68 -> 1.7.  Version "1" had COT_max 2.7
    (p90 2.70-2.74 of the COT counted from the actuator sensor, which overstated it).
    """

    version: str = "2"
    v_min_mps: float = 0.0
    v_max_mps: float = 0.5
    sigma_max_m: float = 0.006
    w_sigma: float = 0.5
    """w1: weight of the COM-height term inside stability."""
    w_margin: float = 0.5
    """w2: weight of the support-margin term inside stability."""
    cv_cap: float = 0.5
    """Cap on eps/mu in the force-balance factor."""
    cot_min: float = 0.3
    cot_max: float = 1.7
    alpha: float = 2.5
    """Convergence constant of fitness = exp(-alpha F)."""

    def __post_init__(self) -> None:
        if not self.version:
            raise ValueError("reward constants: version must be a non-empty string")
        checks = {
            "v_max_mps > v_min_mps": self.v_max_mps > self.v_min_mps,
            "sigma_max_m > 0": self.sigma_max_m > 0,
            "w_sigma, w_margin >= 0": self.w_sigma >= 0 and self.w_margin >= 0,
            "w_sigma + w_margin == 1": abs(self.w_sigma + self.w_margin - 1.0) <= _SUM_TOL,
            "0 < cv_cap <= 1": 0 < self.cv_cap <= 1,
            "cot_max > cot_min >= 0": self.cot_max > self.cot_min >= 0,
            "alpha > 0": self.alpha > 0,
        }
        failed = [rule for rule, ok in checks.items() if not ok]
        if failed:
            raise ValueError(f"reward constants: need {'; '.join(failed)}")


DEFAULT_CONSTANTS = RewardConstants()


RAMP_WIDTH = 0.1
"""The "ramp" policy's relative excess over a limit (0.1: 10 % past it) at which a violation
costs the whole penalty_per_violation.  A constant, not a field of ``ViolationPolicy``: the
policy is recorded with every result, and a new field would make every results file written
before it differ from today's settings (resumes and reference checks compare the records)."""


@dataclass(frozen=True)
class ViolationPolicy:
    """How constraint violations lower the reward (a configuration choice, SPEC section 5).

    "subtract": reward = max(0, raw - penalty_per_violation x number of violations);
    "zero": any violation sets the reward to 0; "ignore": violations are only recorded;
    "ramp" (opt-in): each violated constraint costs penalty_per_violation x
    min(1, excess / RAMP_WIDTH), its relative excess over its limit (``constraint_excess``)
    over ``RAMP_WIDTH``, so the penalty starts at 0 at the limit instead of jumping there.
    The default 0.5 per violation puts a violating gait below nearly every valid walking gait
    while keeping a gradient towards fewer violations.  Its step at the limit turns a peak that
    the time step moves across the limit (the largest joint torque, itself a transient) into
    a 0.5 change of reward (docs/timestep-convergence.md: constraint flips); "ramp" bounds
    that change by penalty_per_violation x (change of the excess) / RAMP_WIDTH.
    """

    mode: Literal["subtract", "zero", "ignore", "ramp"] = "subtract"
    penalty_per_violation: float = 0.5

    def __post_init__(self) -> None:
        if self.mode not in ("subtract", "zero", "ignore", "ramp"):
            raise ValueError(f"violation policy: mode must be subtract, zero, ignore or ramp, "
                             f"got {self.mode!r}")
        if not self.penalty_per_violation >= 0:
            raise ValueError("violation policy: penalty_per_violation must be >= 0")

    def penalty(self, raw_reward: float, n_violations: int,
                excess: Sequence[float] | None = None) -> float:
        """The amount taken off ``raw_reward``; never more than the reward itself.

        ``excess``: under "ramp", the relative excess of each violated constraint over its
        limit (``constraint_excess``; required there, ignored by the other modes)."""
        if n_violations == 0 or self.mode == "ignore":
            return 0.0
        if self.mode == "zero":
            return raw_reward
        if self.mode == "ramp":
            if excess is None or len(excess) != n_violations:
                raise ValueError("violation policy: ramp needs the excess of every violation")
            share = sum(1.0 if math.isnan(e) else min(max(e / RAMP_WIDTH, 0.0), 1.0)
                        for e in excess)
            return min(raw_reward, self.penalty_per_violation * share)
        return min(raw_reward, self.penalty_per_violation * n_violations)


DEFAULT_POLICY = ViolationPolicy()


def constraint_excess(metrics: Metrics, limits: ConstraintLimits = DEFAULT_LIMITS,
                      robot: RobotGeometry = DEFAULT_ROBOT) -> dict[str, float]:
    """Relative excess (value - limit) / limit of each penalised constraint's measure over
    its limit (negative inside it; NaN for a NaN metric): what the "ramp" policy scales its
    penalty by.  The body-contact constraint is not here: touching the ground fails the
    evaluation instead of being penalised."""
    fluctuation_m = (metrics.com_z_range_m if limits.com_fluctuation_measure == "range"
                     else metrics.com_z_std_m)
    pairs = {
        COM_FLUCTUATION: (fluctuation_m, limits.com_fluctuation_m),
        JOINT_TORQUE: (metrics.max_joint_torque_nm, limits.torque_limit_nm(robot)),
        SINKAGE: (metrics.max_sinkage_m, limits.max_sinkage_m),
    }
    return {name: (value - limit) / limit for name, (value, limit) in pairs.items()}


@dataclass(frozen=True)
class RewardResult:
    """The reward of one evaluation with all its named terms."""

    speed_score: float
    stability_score: float
    stability_sigma_term: float
    """exp(-sigma_z / sigma_max)."""
    stability_balance_factor: float
    """1 - min(eps/mu, cap)."""
    stability_margin_term: float
    """D x balance factor."""
    efficiency_score: float
    weights: ObjectiveWeights | None
    """The lambdas used; None for a failed evaluation that never got a terrain class."""
    raw_reward: float
    """Weighted sum of the three scores, before the violation penalty."""
    penalty: float
    reward: float
    """F = raw_reward - penalty, in [0, 1]."""
    fitness: float
    """exp(-alpha F), in [exp(-alpha), 1]; minimised by the optimizers."""
    violations: tuple[str, ...]
    failed: bool
    failure_reason: str | None
    constants_version: str

    def to_dict(self) -> dict[str, object]:
        """Flat JSON-ready dict; weights as lambda_speed/lambda_stability/lambda_efficiency."""
        record = dataclasses.asdict(self)
        weights = record.pop("weights")
        for name in ("speed", "stability", "efficiency"):
            record[f"lambda_{name}"] = None if weights is None else weights[name]
        record["violations"] = list(self.violations)
        return record


def _clip01(value: float) -> float:
    """Clip to [0, 1]; NaN gives 0."""
    return 0.0 if math.isnan(value) else min(max(value, 0.0), 1.0)


def speed_score(speed_mps: float, constants: RewardConstants = DEFAULT_CONSTANTS) -> float:
    """clip((v - v_min) / (v_max - v_min), 0, 1) for forward speed v (m/s)."""
    span = constants.v_max_mps - constants.v_min_mps
    return _clip01((speed_mps - constants.v_min_mps) / span)


def stability_terms(com_z_std_m: float, support_margin: float, force_balance_cv: float,
                    constants: RewardConstants = DEFAULT_CONSTANTS) -> tuple[float, float, float]:
    """(sigma_term, balance_factor, score) of the stability objective.

    sigma_z in metres, D normalised in [0, 1], eps/mu dimensionless (NaN counts as the cap).
    """
    sigma_term = 0.0 if math.isnan(com_z_std_m) else math.exp(-com_z_std_m / constants.sigma_max_m)
    cv = constants.cv_cap if math.isnan(force_balance_cv) else force_balance_cv
    balance = 1.0 - min(max(cv, 0.0), constants.cv_cap)
    score = constants.w_sigma * sigma_term + constants.w_margin * _clip01(support_margin) * balance
    return sigma_term, balance, score


def efficiency_score(cot: float, constants: RewardConstants = DEFAULT_CONSTANTS) -> float:
    """clip(1 - (COT - COT_min) / (COT_max - COT_min), 0, 1); infinite COT gives 0."""
    if math.isinf(cot):
        return 0.0
    return _clip01(1.0 - (cot - constants.cot_min) / (constants.cot_max - constants.cot_min))


def fitness_from_reward(reward: float, alpha: float = DEFAULT_CONSTANTS.alpha) -> float:
    """exp(-alpha F): 1 for F = 0, decreasing in F."""
    return math.exp(-alpha * reward)


def compute_reward(metrics: Metrics, weights: ObjectiveWeights, violations: tuple[str, ...] = (),
                   constants: RewardConstants = DEFAULT_CONSTANTS,
                   policy: ViolationPolicy = DEFAULT_POLICY,
                   excess: Mapping[str, float] | None = None) -> RewardResult:
    """Reward and fitness of measured metrics under terrain weights and recorded violations.

    ``excess``: constraint name -> relative excess over its limit (``constraint_excess``),
    which the "ramp" policy needs (a violation missing from it costs the whole penalty);
    the other policies ignore it."""
    speed = speed_score(metrics.speed_mps, constants)
    sigma_term, balance, stability = stability_terms(
        metrics.com_z_std_m, metrics.support_margin, metrics.force_balance_cv, constants)
    efficiency = efficiency_score(metrics.cot, constants)
    raw = _clip01(weights.speed * speed + weights.stability * stability
                  + weights.efficiency * efficiency)
    if policy.mode == "ramp" and excess is None:
        raise ValueError("reward: the ramp violation policy needs the constraints' excess "
                         "(constraint_excess)")
    over = None if excess is None else [excess.get(v, math.nan) for v in violations]
    penalty = policy.penalty(raw, len(violations), over)
    reward = max(raw - penalty, 0.0)
    return RewardResult(
        speed_score=speed,
        stability_score=stability,
        stability_sigma_term=sigma_term,
        stability_balance_factor=balance,
        stability_margin_term=_clip01(metrics.support_margin) * balance,
        efficiency_score=efficiency,
        weights=weights,
        raw_reward=raw,
        penalty=penalty,
        reward=reward,
        fitness=fitness_from_reward(reward, constants.alpha),
        violations=tuple(violations),
        failed=False,
        failure_reason=None,
        constants_version=constants.version,
    )


def failed_reward(reason: str, weights: ObjectiveWeights | None = None,
                  violations: tuple[str, ...] = (),
                  constants: RewardConstants = DEFAULT_CONSTANTS) -> RewardResult:
    """The result of an evaluation that failed (NaN, instability, ...): reward 0, fitness 1."""
    if not reason:
        raise ValueError("reward: a failed evaluation needs a reason")
    return RewardResult(
        speed_score=0.0, stability_score=0.0, stability_sigma_term=0.0,
        stability_balance_factor=0.0, stability_margin_term=0.0, efficiency_score=0.0,
        weights=weights, raw_reward=0.0, penalty=0.0, reward=0.0, fitness=1.0,
        violations=tuple(violations), failed=True, failure_reason=reason,
        constants_version=constants.version,
    )
