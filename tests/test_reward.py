"""Objectives, reward, penalty and fitness with their named terms."""

from __future__ import annotations

import math

import pytest

from tgpso.metrics import Metrics
from tgpso.reward import (
    RAMP_WIDTH,
    RewardConstants,
    ViolationPolicy,
    compute_reward,
    constraint_excess,
    efficiency_score,
    failed_reward,
    fitness_from_reward,
    speed_score,
    stability_terms,
)
from tgpso.terrain import ObjectiveWeights, weights_for

# Hand-computed cases use these round constants, not the frozen (measured) defaults.
HAND = RewardConstants(version="hand", sigma_max_m=0.005, cot_min=0.2, cot_max=1.5)


def metrics(**change: float) -> Metrics:
    values: dict[str, float] = dict(
        duration_s=4.0, n_samples=4001, speed_mps=0.25, distance_m=1.0, lateral_drift_m=0.0,
        yaw_change_rad=0.0, com_z_std_m=0.0, com_z_range_m=0.0, support_margin=0.6,
        force_balance_cv=0.2, energy_j=100.0, cot=0.85, sinkage_m=1e-5, max_sinkage_m=2e-5,
        max_joint_torque_nm=100.0, min_body_clearance_m=0.3, duty_factor=0.5, stance_onsets=24,
    )
    values.update(change)
    return Metrics(**values)  # type: ignore[arg-type]


@pytest.mark.parametrize(("v", "expected"), [(-0.1, 0.0), (0.0, 0.0), (0.2, 0.4), (0.5, 1.0),
                                             (0.7, 1.0), (float("nan"), 0.0)])
def test_speed_score(v: float, expected: float) -> None:
    assert speed_score(v) == pytest.approx(expected)


def test_stability_terms() -> None:
    sigma_term, balance, score = stability_terms(0.005, 0.8, 0.3, HAND)
    assert sigma_term == pytest.approx(math.exp(-1.0))
    assert balance == pytest.approx(0.7)
    assert score == pytest.approx(0.5 * math.exp(-1.0) + 0.5 * 0.8 * 0.7)
    assert stability_terms(0.0, 1.0, 0.0)[2] == pytest.approx(1.0)
    assert stability_terms(0.0, 1.0, 2.0)[1] == pytest.approx(0.5)  # eps/mu capped at 0.5
    assert stability_terms(0.0, 1.0, float("inf"))[1] == pytest.approx(0.5)
    assert stability_terms(float("nan"), float("nan"), float("nan")) == (0.0, 0.5, 0.0)


@pytest.mark.parametrize(("cot", "expected"), [(0.1, 1.0), (0.2, 1.0), (0.85, 0.5), (1.5, 0.0),
                                               (9.0, 0.0), (float("inf"), 0.0),
                                               (float("nan"), 0.0)])
def test_efficiency_score(cot: float, expected: float) -> None:
    assert efficiency_score(cot, HAND) == pytest.approx(expected)


@pytest.mark.parametrize(("reward", "fitness"), [(0.66, 0.192), (0.71, 0.169), (0.0, 1.0),
                                                 (1.0, 0.082)])
def test_fitness_matches_the_paper(reward: float, fitness: float) -> None:
    assert fitness_from_reward(reward) == pytest.approx(fitness, abs=5e-4)


def test_reward_is_the_weighted_sum_with_named_terms() -> None:
    result = compute_reward(metrics(), weights_for("rock"), constants=HAND)
    stability = 0.5 * 1.0 + 0.5 * 0.6 * 0.8
    assert result.speed_score == pytest.approx(0.5)
    assert result.stability_score == pytest.approx(stability)
    assert result.stability_sigma_term == 1.0
    assert result.stability_balance_factor == pytest.approx(0.8)
    assert result.stability_margin_term == pytest.approx(0.48)
    assert result.efficiency_score == pytest.approx(0.5)
    expected = 0.2 * 0.5 + 0.5 * stability + 0.3 * 0.5
    assert result.raw_reward == pytest.approx(expected) and result.penalty == 0.0
    assert result.reward == result.raw_reward
    assert result.fitness == pytest.approx(math.exp(-2.5 * expected))
    assert not result.failed and result.violations == ()
    assert result.constants_version == HAND.version
    record = result.to_dict()
    assert record["lambda_stability"] == 0.5 and record["violations"] == []


def test_weights_change_the_reward() -> None:
    m = metrics(speed_mps=0.5, cot=1.5)
    sand, clay = (compute_reward(m, weights_for(name)).reward for name in ("sand", "clay"))
    assert sand > clay


def test_penalty_policies() -> None:
    m, w = metrics(), weights_for("rock")
    raw = compute_reward(m, w).raw_reward
    one = compute_reward(m, w, ("sinkage",), policy=ViolationPolicy("subtract", 0.25))
    assert one.penalty == pytest.approx(0.25) and one.reward == pytest.approx(raw - 0.25)
    assert one.violations == ("sinkage",)
    floored = compute_reward(m, w, ("sinkage", "joint_torque"))  # default 0.5 each
    assert floored.reward == 0.0 and floored.penalty == pytest.approx(raw)
    assert floored.fitness == 1.0
    zero = compute_reward(m, w, ("body_contact",), policy=ViolationPolicy("zero"))
    assert zero.reward == 0.0
    ignore = compute_reward(m, w, ("body_contact",), policy=ViolationPolicy("ignore"))
    assert ignore.reward == pytest.approx(raw) and ignore.violations == ("body_contact",)


def test_constraint_excess_is_relative_to_each_limit() -> None:
    from tgpso.metrics.constraints import ConstraintLimits, violated_constraints

    limits = ConstraintLimits(max_torque_nm=400.0)
    m = metrics(max_joint_torque_nm=440.0, com_z_range_m=0.025, max_sinkage_m=0.5)
    excess = constraint_excess(m, limits)
    assert excess == pytest.approx({"joint_torque": 0.1, "com_fluctuation": -0.5,
                                    "sinkage": 0.0})
    # a constraint is violated exactly where its excess is >= 0 (torque: > 0)
    assert violated_constraints(m, limits) == ("joint_torque", "sinkage")
    std = constraint_excess(metrics(com_z_std_m=0.06),
                            ConstraintLimits(com_fluctuation_measure="std"))
    assert std["com_fluctuation"] == pytest.approx(0.2)


def test_ramp_penalty_starts_at_zero_at_the_limit() -> None:
    from tgpso.metrics.constraints import ConstraintLimits, violated_constraints

    limits, w = ConstraintLimits(max_torque_nm=400.0), weights_for("rock")
    ramp = ViolationPolicy("ramp", 0.5)
    assert RAMP_WIDTH == 0.1  # the cases below are worked out for it

    def reward(torque_nm: float, policy: ViolationPolicy) -> float:
        m = metrics(max_joint_torque_nm=torque_nm)
        return compute_reward(m, w, violated_constraints(m, limits), policy=policy,
                              excess=constraint_excess(m, limits)).reward

    raw = reward(399.0, ramp)
    assert reward(400.0, ramp) == raw  # at the limit: not violated, no penalty
    # just past the limit the step policy takes 0.5 off, the ramp a share of it
    assert reward(401.0, ViolationPolicy()) == pytest.approx(raw - 0.5)
    assert reward(401.0, ramp) == pytest.approx(raw - 0.5 * 0.0025 / 0.1)
    assert reward(420.0, ramp) == pytest.approx(raw - 0.25)
    assert reward(480.0, ramp) == pytest.approx(raw - 0.5)  # capped past the width
    # two violations add; a violation without an excess (body contact) costs it whole
    m = metrics(max_joint_torque_nm=420.0, max_sinkage_m=0.55)
    two = compute_reward(m, w, ("joint_torque", "sinkage"), policy=ramp,
                         excess=constraint_excess(m, limits))
    assert two.penalty == pytest.approx(min(two.raw_reward, 0.25 + 0.5))
    body = compute_reward(m, w, ("body_contact",), policy=ramp,
                          excess=constraint_excess(m, limits))
    assert body.penalty == pytest.approx(min(body.raw_reward, 0.5))
    with pytest.raises(ValueError, match="excess"):
        compute_reward(m, w, ("joint_torque",), policy=ramp)
    # the other policies do not read the excess
    step = compute_reward(m, w, ("joint_torque",), excess=constraint_excess(m, limits))
    assert step.penalty == compute_reward(m, w, ("joint_torque",)).penalty


def test_failed_evaluation() -> None:
    result = failed_reward("NaN in the state at t = 1.234 s")
    assert result.failed and result.reward == 0.0 and result.fitness == 1.0
    assert result.failure_reason is not None and result.failure_reason.startswith("NaN")
    assert result.to_dict()["lambda_speed"] is None
    with pytest.raises(ValueError, match="reason"):
        failed_reward("")


def test_reward_stays_in_unit_interval() -> None:
    best = compute_reward(metrics(speed_mps=1.0, support_margin=1.0, force_balance_cv=0.0,
                                  cot=0.0), ObjectiveWeights(1 / 3, 1 / 3, 1 / 3))
    assert best.reward == pytest.approx(1.0) and best.reward <= 1.0
    assert best.fitness == pytest.approx(math.exp(-2.5))


@pytest.mark.parametrize(
    "change",
    [dict(version=""), dict(v_max_mps=0.0), dict(sigma_max_m=0.0), dict(w_sigma=0.7),
     dict(cot_min=3.0), dict(alpha=0.0), dict(cv_cap=0.0)],
)
def test_constants_validated(change: dict[str, object]) -> None:
    with pytest.raises(ValueError, match="reward constants"):
        RewardConstants(**change)  # type: ignore[arg-type]


def test_policy_validated() -> None:
    with pytest.raises(ValueError, match="mode"):
        ViolationPolicy("double")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="penalty"):
        ViolationPolicy("subtract", -0.1)
    with pytest.raises(ValueError, match="penalty"):
        ViolationPolicy("ramp", -0.1)


def test_the_default_policy_record_is_unchanged() -> None:
    # results files record the policy: a new field would make every earlier record differ
    import dataclasses

    assert dataclasses.asdict(ViolationPolicy()) == {"mode": "subtract",
                                                     "penalty_per_violation": 0.5}
