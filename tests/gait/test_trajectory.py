"""Tripod trajectories: SPEC section 2 properties, ramp-in, joint targets, reachability, speed."""

from __future__ import annotations

import itertools
import time

import numpy as np
import pytest

from tgpso.gait.kinematics import UnreachableFootError, body_feet_ik
from tgpso.gait.params import BOUNDS, FIXED_GAIT, GaitParams
from tgpso.gait.trajectory import (
    SWING_PROFILES,
    foot_targets_body_m,
    foot_targets_body_m_batch,
    joint_targets_rad,
    joint_targets_rad_batch,
    nominal_joint_angles_rad,
    ramp_envelope,
    swing_mask,
)
from tgpso.robot import DEFAULT_ROBOT, TRIPOD_GROUPS, RobotGeometry

ROBOT = DEFAULT_ROBOT
NOMINAL = ROBOT.nominal_feet_body_m()
GAIT = GaitParams(0.24, 0.09, 1.25)
A, B = list(TRIPOD_GROUPS[0]), list(TRIPOD_GROUPS[1])


def _times(gait: GaitParams, cycles: float, dt_s: float = 1e-3) -> np.ndarray:
    return np.arange(round(cycles * gait.period_s / dt_s)) * dt_s


def test_shapes_and_standing_start() -> None:
    t = _times(GAIT, 3)
    feet = foot_targets_body_m(GAIT, t)
    assert feet.shape == (len(t), 6, 3)
    np.testing.assert_allclose(feet[0], NOMINAL, atol=1e-15)
    q = joint_targets_rad(GAIT, t)
    assert q.shape == (len(t), 18)
    np.testing.assert_allclose(q[0], nominal_joint_angles_rad(), atol=1e-12)
    assert nominal_joint_angles_rad().shape == (18,)


def test_joint_targets_are_leg_major_ik_of_the_feet() -> None:
    t = _times(GAIT, 2.5, 7e-3)
    q = joint_targets_rad(GAIT, t)
    ref = body_feet_ik(foot_targets_body_m(GAIT, t))
    for leg in range(6):
        np.testing.assert_allclose(q[:, 3 * leg : 3 * leg + 3], ref[:, leg], atol=1e-12)


@pytest.mark.parametrize("profile", SWING_PROFILES)
def test_stance_moves_backward_at_l_f_on_the_ground(profile: str) -> None:
    t = 2 / GAIT.step_frequency_hz + np.linspace(0.51, 0.99, 50) / GAIT.step_frequency_hz
    feet = foot_targets_body_m(GAIT, t, swing_profile=profile)  # after the ramp, A in stance
    assert not swing_mask(GAIT, t)[:, A].any()
    speed = np.diff(feet[:, A, 0], axis=0) / np.diff(t)[:, None]
    np.testing.assert_allclose(speed, -GAIT.ideal_speed_mps, rtol=1e-9)
    np.testing.assert_allclose(feet[:, A, 1:], np.broadcast_to(NOMINAL[A, 1:], (50, 3, 2)))
    # Stance stroke runs from +L/4 to -L/4.
    ends = foot_targets_body_m(GAIT, np.array([2.5, 3.0 - 1e-12]) / GAIT.step_frequency_hz)
    np.testing.assert_allclose(ends[:, A, 0] - NOMINAL[A, 0], [[0.06] * 3, [-0.06] * 3], atol=1e-9)


@pytest.mark.parametrize("profile", SWING_PROFILES)
def test_swing_peak_and_vertical_profile(profile: str) -> None:
    f = GAIT.step_frequency_hz
    s = np.linspace(0, 1, 41)
    t = (2 + 0.5 * s) / f  # third cycle: tripod A swings with progress s
    lift = foot_targets_body_m(GAIT, t, swing_profile=profile)[:, A, 2] - NOMINAL[A, 2]
    expected = GAIT.step_height_m * (1 - np.cos(2 * np.pi * s)) / 2
    np.testing.assert_allclose(lift, np.broadcast_to(expected[:, None], lift.shape), atol=1e-12)
    assert lift.max() == pytest.approx(GAIT.step_height_m, abs=1e-12)
    assert lift[20] == pytest.approx(GAIT.step_height_m, abs=1e-12)  # at s = 1/2


@pytest.mark.parametrize("profile", SWING_PROFILES)
def test_zero_vertical_velocity_at_lift_off_and_touch_down(profile: str) -> None:
    f, h = GAIT.step_frequency_hz, 1e-6
    for t0 in (2.0 / f, 2.5 / f, 3.0 / f):  # lift-off of A, touch-down of A / lift-off of B ...
        feet = foot_targets_body_m(GAIT, np.array([t0 - h, t0, t0 + h]), swing_profile=profile)
        vz = np.diff(feet[..., 2], axis=0) / h
        assert np.abs(vz).max() < 1e-4


def test_swing_moves_forward_monotonically_from_minus_to_plus_quarter_stride() -> None:
    f = GAIT.step_frequency_hz
    t = (2 + 0.5 * np.linspace(0, 1, 201)) / f
    x = foot_targets_body_m(GAIT, t)[:, A, 0] - NOMINAL[A, 0]
    assert np.all(np.diff(x, axis=0) >= -1e-15)
    np.testing.assert_allclose(x[[0, -1]], [[-0.06] * 3, [0.06] * 3], atol=1e-12)


def test_ground_cycloid_is_continuous_in_velocity_with_stance() -> None:
    f, h = GAIT.step_frequency_hz, 1e-6
    for t0 in (2.0 / f, 2.5 / f):
        feet = foot_targets_body_m(
            GAIT, np.array([t0 - h, t0, t0 + h]), swing_profile="ground-cycloid"
        )
        vx = np.diff(feet[..., 0], axis=0) / h
        np.testing.assert_allclose(vx, -GAIT.ideal_speed_mps, atol=1e-4)


@pytest.mark.parametrize("profile", SWING_PROFILES)
def test_continuity_including_the_ramp(profile: str) -> None:
    gait, dt = GaitParams(0.3, 0.2, 2.0), 1e-4
    t = _times(gait, 4, dt)
    feet = foot_targets_body_m(gait, t, ramp_cycles=1.5, swing_profile=profile)
    step = np.abs(np.diff(feet, axis=0)).max()
    # Peak speeds: lift 2 pi H f = 2.5 m/s, swing 3 L f = 1.8 m/s (+ ramp terms); no jumps.
    assert step < 4.0 * dt
    # The lift is C1 everywhere (kinks would give second differences of about dv dt).
    assert np.abs(np.diff(feet[..., 2], n=2, axis=0)).max() < 1e-6
    v0 = (feet[1] - feet[0]) / dt
    assert np.abs(v0).max() < 1e-3  # starts from rest


def test_ramp_envelope_scales_stride_and_lift() -> None:
    f = GAIT.step_frequency_hz
    env = ramp_envelope(np.array([0.0, 0.5 / f, 1.0 / f, 5.0 / f]), f, ramp_cycles=1)
    np.testing.assert_allclose(env, [0.0, 0.5, 1.0, 1.0], atol=1e-15)
    np.testing.assert_array_equal(ramp_envelope(np.array([0.0, 1.0]), f, 0), [1.0, 1.0])
    # First swing of tripod A (cycle 0, peak at s = 1/2) lifts by H * env(0.25 / f).
    feet = foot_targets_body_m(GAIT, np.array([0.25 / f]), ramp_cycles=1)
    env_q = 0.5 * (1 - np.cos(np.pi * 0.25))
    np.testing.assert_allclose(feet[0, A, 2] - NOMINAL[A, 2], GAIT.step_height_m * env_q)
    np.testing.assert_allclose(feet[0, B, 2], NOMINAL[B, 2])  # B stands during the first half


def test_tripods_alternate_and_duty_factor_is_half() -> None:
    t = _times(GAIT, 4, 1e-3)
    mask = swing_mask(GAIT, t)
    assert mask.shape == (len(t), 6)
    assert np.all(mask.sum(axis=1) == 3)
    np.testing.assert_array_equal(mask[:, A], np.broadcast_to(mask[:, [A[0]]], (len(t), 3)))
    np.testing.assert_array_equal(mask[:, A], ~mask[:, B])
    phase = (t * GAIT.step_frequency_hz) % 1
    np.testing.assert_array_equal(mask[:, A[0]], phase < 0.5)  # {1,3,5} swing first
    np.testing.assert_allclose(1 - mask.mean(axis=0), 0.5)
    feet = foot_targets_body_m(GAIT, t)
    np.testing.assert_array_equal(
        feet[..., 2][~mask], np.broadcast_to(NOMINAL[:, 2], mask.shape)[~mask]
    )
    assert np.all(feet[..., 2][mask] >= np.broadcast_to(NOMINAL[:, 2], mask.shape)[mask])


def test_body_advance_per_cycle_is_the_stride() -> None:
    # Stance feet are fixed on the ground, so the body advances by what they travel backward.
    f = GAIT.step_frequency_hz
    t = np.array([2.0, 2.5 - 1e-12, 2.5, 3.0 - 1e-12]) / f
    feet = foot_targets_body_m(GAIT, t)
    advance = (feet[0, B, 0] - feet[1, B, 0]) + (feet[2, A, 0] - feet[3, A, 0])
    np.testing.assert_allclose(advance, GAIT.step_length_m, atol=1e-9)


def test_batch_equals_single_gaits() -> None:
    gaits = [FIXED_GAIT, GAIT, GaitParams(0.0, 0.0, 0.5), GaitParams(0.3, 0.2, 2.0)]
    t = _times(FIXED_GAIT, 2.2, 3e-3)
    qb = joint_targets_rad_batch(gaits, t)
    fb = foot_targets_body_m_batch(gaits, t)
    assert qb.shape == (4, len(t), 18) and fb.shape == (4, len(t), 6, 3)
    for i, g in enumerate(gaits):
        np.testing.assert_array_equal(qb[i], joint_targets_rad(g, t))
        np.testing.assert_array_equal(fb[i], foot_targets_body_m(g, t))


@pytest.mark.parametrize("profile", SWING_PROFILES)
def test_every_search_box_corner_is_reachable(profile: str) -> None:
    corners = [GaitParams(*c) for c in itertools.product(*BOUNDS)]
    t = np.arange(0, 4.0, 1e-3)  # two cycles at 0.5 Hz, eight at 2 Hz, ramp included
    q = joint_targets_rad_batch(corners, t, swing_profile=profile)
    assert np.all(np.isfinite(q))


def test_dense_box_is_reachable_with_margins() -> None:
    # Positions depend on (L, H) and the phase only; f just sets the timing.
    gaits = [GaitParams(L, H, 1.0) for L in np.linspace(0, 0.3, 7) for H in np.linspace(0, 0.2, 6)]
    t = np.arange(0, 2.5, 2e-3)
    for profile in SWING_PROFILES:
        q = joint_targets_rad_batch(gaits, t, swing_profile=profile).reshape(-1, 6, 3)
        lo, hi = np.deg2rad(np.asarray(ROBOT.joint_range_deg)).T
        assert np.all(q - lo > np.deg2rad(4)) and np.all(hi - q > np.deg2rad(4))


def test_unreachable_gait_error_names_leg_time_and_parameters() -> None:
    stiff_knee = RobotGeometry(joint_range_deg=((-60.0, 60.0), (-60.0, 40.0), (-70.0, 70.0)))
    gait = GaitParams(0.3, 0.2, 2.0)
    with pytest.raises(UnreachableFootError) as info:
        joint_targets_rad(gait, _times(gait, 3), stiff_knee)
    msg = str(info.value)
    err = info.value
    assert err.leg_number is not None and err.time_s is not None
    assert swing_mask(gait, np.array([err.time_s]))[0, err.leg_number - 1]  # a lifted foot
    for part in ("leg ", "t = ", "femur angle", "L=0.3 m, H=0.2 m, f=2 Hz"):
        assert part in msg, (part, msg)
    gaits = [GaitParams(0.1, 0.0, 1.0), gait]
    with pytest.raises(UnreachableFootError) as info:
        joint_targets_rad_batch(gaits, _times(gait, 3), stiff_knee)
    assert info.value.gait == gait and info.value.sample_index[0] == 1
    k = info.value.sample_index[1]
    assert info.value.time_s == pytest.approx(k * 1e-3)


def test_bad_inputs_raise_value_errors() -> None:
    t = np.arange(10) * 1e-3
    with pytest.raises(ValueError, match="non-negative"):
        foot_targets_body_m(GAIT, t - 1.0)
    with pytest.raises(ValueError, match="1-D"):
        foot_targets_body_m(GAIT, t.reshape(2, 5))
    with pytest.raises(ValueError, match="ramp_cycles"):
        joint_targets_rad(GAIT, t, ramp_cycles=-1)
    with pytest.raises(ValueError, match="swing_profile"):
        joint_targets_rad(GAIT, t, swing_profile="sine")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="at least one gait"):
        joint_targets_rad_batch([], t)


def test_twenty_gaits_of_seven_seconds_are_fast() -> None:
    rng = np.random.default_rng(0)
    lo, hi = np.asarray(BOUNDS).T
    gaits = [GaitParams(*map(float, g)) for g in rng.uniform(lo, hi, (20, 3))]
    t = np.arange(7000) * 1e-3
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        joint_targets_rad_batch(gaits, t)
        best = min(best, time.perf_counter() - t0)
    assert best < 0.25  # measured about 0.04 s; generous against a loaded machine
