"""Leg IK/FK: formula, round trips on all legs, frames, knee-up branch, unreachable errors."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from tgpso.gait.kinematics import (
    UnreachableFootError,
    body_feet_fk,
    body_feet_ik,
    body_to_leg_frames,
    leg_fk,
    leg_frames_to_body,
    leg_ik,
    legs_fk,
    legs_ik,
    legs_ik_xyz,
)
from tgpso.gait.params import FIXED_GAIT
from tgpso.robot import DEFAULT_ROBOT, N_LEGS

ROBOT = DEFAULT_ROBOT
LEG = ROBOT.leg


def _random_joint_angles(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Angles within the joint limits whose foot stays outside the coxa axis (r > 5 cm)."""
    lo, hi = np.deg2rad(np.asarray(ROBOT.joint_range_deg)).T
    q = rng.uniform(lo, hi, (*shape, 3))
    r = LEG.coxa_m + LEG.femur_m * np.cos(q[..., 1]) + LEG.tibia_m * np.sin(q[..., 1] + q[..., 2])
    keep = r > 0.05
    return q[keep] if len(shape) == 1 else q[np.all(keep, axis=-1)]


def test_fk_of_zero_pose_is_the_l_pose() -> None:
    foot = leg_fk(np.zeros(3))
    np.testing.assert_allclose(foot, [LEG.coxa_m + LEG.femur_m, 0.0, -LEG.tibia_m], atol=1e-15)


def test_fk_matches_the_documented_formula() -> None:
    q1, q2, q3 = 0.3, 0.4, -0.2
    r = LEG.coxa_m + LEG.femur_m * math.cos(q2) + LEG.tibia_m * math.sin(q2 + q3)
    z = LEG.femur_m * math.sin(q2) - LEG.tibia_m * math.cos(q2 + q3)
    np.testing.assert_allclose(leg_fk([q1, q2, q3]), [r * math.cos(q1), r * math.sin(q1), z])


def test_single_leg_round_trip_on_random_angles() -> None:
    q = _random_joint_angles(np.random.default_rng(1), (5000,))
    assert len(q) > 3000
    np.testing.assert_allclose(leg_ik(leg_fk(q)), q, atol=1e-9)


def test_all_legs_round_trip_through_the_body_frame() -> None:
    q = _random_joint_angles(np.random.default_rng(2), (400, N_LEGS))
    assert q.shape[1:] == (N_LEGS, 3) and len(q) > 100
    feet = body_feet_fk(q)
    np.testing.assert_allclose(body_feet_ik(feet), q, atol=1e-9)
    np.testing.assert_allclose(body_feet_fk(body_feet_ik(feet)), feet, atol=1e-12)


def test_arbitrary_leading_axes() -> None:
    q = _random_joint_angles(np.random.default_rng(3), (400, N_LEGS))[:60].reshape(3, 4, 5, 6, 3)
    feet = legs_fk(q)
    assert feet.shape == (3, 4, 5, 6, 3)
    np.testing.assert_allclose(legs_ik(feet), q, atol=1e-9)
    x, y, z = np.moveaxis(feet, -1, 0)
    np.testing.assert_allclose(legs_ik_xyz(x, y, z), q, atol=1e-9)


def test_leg_frames_round_trip_and_mounts() -> None:
    feet = np.random.default_rng(4).normal(size=(7, N_LEGS, 3))
    np.testing.assert_allclose(leg_frames_to_body(body_to_leg_frames(feet)), feet, atol=1e-14)
    # The leg-frame origin is the mount; leg-frame x points radially outward.
    np.testing.assert_allclose(leg_frames_to_body(np.zeros((N_LEGS, 3))), ROBOT.mount_positions_m())
    ex = leg_frames_to_body(np.tile([1.0, 0.0, 0.0], (N_LEGS, 1))) - ROBOT.mount_positions_m()
    az = ROBOT.mount_azimuths_rad()
    np.testing.assert_allclose(ex[:, :2], np.stack([np.cos(az), np.sin(az)], 1), atol=1e-15)


def test_nominal_pose_fk_equals_robot_nominal_feet() -> None:
    nominal = ROBOT.nominal_feet_body_m()
    q = body_feet_ik(nominal)
    np.testing.assert_allclose(body_feet_fk(q), nominal, atol=1e-12)
    np.testing.assert_allclose(q, np.broadcast_to(q[0], q.shape), atol=1e-12)  # same for all legs
    np.testing.assert_allclose(leg_fk(q[0]), ROBOT.nominal_foot_leg_frame_m(), atol=1e-12)


def test_ik_returns_the_knee_up_branch() -> None:
    q = _random_joint_angles(np.random.default_rng(5), (2000,))
    feet = leg_fk(q)
    q_ik = leg_ik(feet)
    rho = np.hypot(feet[:, 0], feet[:, 1]) - LEG.coxa_m
    knee = np.stack([LEG.femur_m * np.cos(q_ik[:, 1]), LEG.femur_m * np.sin(q_ik[:, 1])], 1)
    # Knee to the left of the ray femur joint -> foot (positive cross product) = above it.
    cross = rho * knee[:, 1] - feet[:, 2] * knee[:, 0]
    assert np.all(cross > 0)


def test_too_far_target_raises_naming_leg_time_and_gait() -> None:
    feet = np.tile(ROBOT.nominal_foot_leg_frame_m(), (5, N_LEGS, 1))
    feet[3, 2] = [1.2, 0.0, -0.4]  # leg 3 at sample 3, beyond femur + tibia
    times = np.arange(5) * 0.01
    with pytest.raises(UnreachableFootError) as info:
        legs_ik(feet, times_s=times, gait=FIXED_GAIT)
    err = info.value
    assert isinstance(err, ValueError)
    assert (err.leg_number, err.sample_index) == (3, (3,))
    assert err.time_s == pytest.approx(0.03)
    msg = str(err)
    for part in ("leg 3", "t = 0.0300 s", "1.2000", "annulus", "L=0.18 m", "H=0.07 m", "f=1 Hz"):
        assert part in msg, (part, msg)
    clone = pickle.loads(pickle.dumps(err))  # survives process pools
    assert str(clone) == msg and clone.gait == FIXED_GAIT


def test_joint_limit_names_the_joint() -> None:
    # In reach, but the coxa would have to yaw 70 degrees (limit 60).
    r = ROBOT.foot_reach_m
    target = [r * math.cos(math.radians(70)), r * math.sin(math.radians(70)), -0.42]
    with pytest.raises(UnreachableFootError, match=r"coxa angle 70\.00 deg outside"):
        leg_ik(target, leg_number=2)
    with pytest.raises(UnreachableFootError, match="leg 2"):
        leg_ik(target, leg_number=2)


def test_gait_sequence_picks_the_gait_of_the_failing_sample() -> None:
    feet = np.tile(ROBOT.nominal_foot_leg_frame_m(), (2, 3, N_LEGS, 1))
    feet[1, 2, 5] = [0.0, 0.0, 0.0]  # leg 6: the coxa joint itself, inside the annulus
    gaits = [FIXED_GAIT, FIXED_GAIT.__class__(0.3, 0.2, 2.0)]
    with pytest.raises(UnreachableFootError) as info:
        legs_ik(feet, gait=gaits)
    assert info.value.leg_number == 6 and info.value.sample_index == (1, 2)
    assert info.value.gait == gaits[1]
    assert "L=0.3 m, H=0.2 m, f=2 Hz" in str(info.value)


def test_nan_target_raises() -> None:
    with pytest.raises(UnreachableFootError, match="not finite"):
        leg_ik([np.nan, 0.0, -0.4])


def test_bad_shapes_raise() -> None:
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        leg_fk(np.zeros(4))
    with pytest.raises(ValueError, match=r"\(\.\.\., 6, 3\)"):
        legs_ik(np.zeros((5, 3)))
