"""The evaluator end to end: physics checks, failure handling, determinism, records."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tgpso.gait.params import FIXED_GAIT, GaitParams
from tgpso.ground import resolve_terrain
from tgpso.tasks import Evaluator

REQUIRED_KEYS = (
    "terrain", "detected_terrain", "step_length_m", "step_height_m", "step_frequency_hz",
    "speed_mps", "com_z_std_m", "cot", "sinkage_m", "speed_score", "stability_score",
    "efficiency_score", "reward", "fitness", "failed", "violations",
)


def test_fixed_gait_on_rock_walks_within_ten_percent_of_l_times_f(
    rock_evaluator: Evaluator,
) -> None:
    result = rock_evaluator.evaluate_one(FIXED_GAIT)
    assert not result.failed
    assert result.metrics is not None
    ideal = FIXED_GAIT.ideal_speed_mps
    assert abs(result.metrics.speed_mps - ideal) < 0.1 * ideal
    assert abs(result.metrics.lateral_drift_m) < 0.05
    assert result.detected_terrain == "rock"


def test_speed_follows_stride_times_frequency_across_the_box(rock_evaluator: Evaluator) -> None:
    gaits = [GaitParams(0.1, 0.05, 0.5), GaitParams(0.25, 0.05, 1.5), GaitParams(0.3, 0.04, 2.0)]
    for r in rock_evaluator.evaluate(gaits):
        assert r.metrics is not None
        assert r.metrics.speed_mps == pytest.approx(r.gait.ideal_speed_mps, rel=0.1)


def test_standing_in_place_makes_no_progress_and_has_no_finite_cot(
    rock_evaluator: Evaluator,
) -> None:
    r = rock_evaluator.evaluate_one(GaitParams(0.0, 0.05, 1.0))
    assert r.metrics is not None
    assert abs(r.metrics.speed_mps) < 0.005
    assert math.isinf(r.metrics.cot) and r.reward.efficiency_score == 0.0


def test_record_has_the_documented_keys_and_consistent_fitness(rock_evaluator: Evaluator) -> None:
    record = rock_evaluator.evaluate_one(FIXED_GAIT).to_dict()
    for key in REQUIRED_KEYS:
        assert key in record
    assert record["fitness"] == pytest.approx(math.exp(-2.5 * record["reward"]))
    assert 0.0 <= record["reward"] <= 1.0


def test_same_gait_gives_the_same_bits_alone_and_in_a_batch(rock_evaluator: Evaluator) -> None:
    alone = rock_evaluator.evaluate_one(FIXED_GAIT).to_dict()
    batch = rock_evaluator.evaluate([GaitParams(0.3, 0.1, 2.0), FIXED_GAIT])[1].to_dict()
    assert alone == batch


def test_an_unstable_simulation_is_a_failed_evaluation_not_a_crash() -> None:
    with Evaluator(resolve_terrain("rock-exact")) as ev:  # needs dt <= 0.15 ms; run at 1 ms
        results = ev.evaluate([FIXED_GAIT, GaitParams(0.3, 0.05, 2.0)])
    for r in results:
        assert r.failed and r.reward.fitness == 1.0 and r.reward.reward == 0.0
        assert r.reward.failure_reason and r.reward.failure_reason.startswith("diverged")


def test_softer_ground_sinks_more_under_the_same_gait() -> None:
    sinkage = {}
    for name in ("rock", "sand", "clay"):
        with Evaluator(resolve_terrain(name)) as ev:
            r = ev.evaluate_one(FIXED_GAIT)
        assert r.metrics is not None
        sinkage[name] = r.metrics.sinkage_m
    assert 0 < sinkage["rock"] < sinkage["sand"] < sinkage["clay"]
    # static tripod load over kp gives the order of magnitude of each
    load_n = 121.2 * 9.81 / 3
    for name in ("sand", "clay"):
        kp = resolve_terrain(name).stiffness_n_per_m
        assert 0.3 * load_n / kp < sinkage[name] < 3 * load_n / kp
    assert np.isfinite(list(sinkage.values())).all()


def test_frozen_calibration_matches_a_fresh_measurement() -> None:
    """The default thresholds' references are reproduced by simulation (1 %)."""
    from tgpso.experiments.calibration import reference_sinkage_m
    from tgpso.terrain.thresholds import MEASURED_REFERENCE_SINKAGE_M

    fresh = reference_sinkage_m()
    for name, frozen in MEASURED_REFERENCE_SINKAGE_M.items():
        assert fresh[name] == pytest.approx(frozen, rel=0.01)


def test_the_ramp_policy_reaches_the_evaluator_and_charges_part_of_the_penalty() -> None:
    from tgpso.metrics.constraints import ConstraintLimits
    from tgpso.reward import ViolationPolicy
    from tgpso.tasks import EvaluatorSettings

    with Evaluator(resolve_terrain("rock")) as plain:
        peak = plain.evaluate_one(FIXED_GAIT).metrics
    assert peak is not None
    # a torque limit 5 % below the gait's peak: violated by a relative excess of 0.05/0.95,
    # half the ramp width, so the ramp charges about half of the 0.5 the step charges
    limits = ConstraintLimits(max_torque_nm=0.95 * peak.max_joint_torque_nm)
    results = {}
    for mode in ("subtract", "ramp", "ignore"):
        settings = EvaluatorSettings(limits=limits, policy=ViolationPolicy(mode))
        with Evaluator(resolve_terrain("rock"), settings) as ev:
            results[mode] = ev.evaluate_one(FIXED_GAIT).reward
    assert "joint_torque" in results["ramp"].violations
    raw = results["ignore"].reward
    assert results["subtract"].reward == pytest.approx(raw - 0.5)
    excess = 0.05 / 0.95
    assert results["ramp"].reward == pytest.approx(raw - 0.5 * excess / 0.1, abs=1e-9)
