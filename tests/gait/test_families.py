"""Gait families: the registry's declarations, the tripod's arrays bit for bit as before, the
foot trajectories of every family, and the oscillator's switch between families."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from tgpso.gait.families import (
    DUTY_PARAMETER,
    FAMILIES,
    RIPPLE,
    TRIPOD,
    WAVE,
    GaitFamily,
    gait_family,
)
from tgpso.gait.kinematics import body_to_leg_frames, legs_ik_xyz
from tgpso.gait.oscillator import GaitOscillator
from tgpso.gait.params import GaitParams
from tgpso.gait.trajectory import (
    SWING_PROFILES,
    foot_targets_body_m,
    foot_targets_body_m_batch,
    joint_targets_at_phase_rad,
    joint_targets_rad_batch,
    swing_mask,
)
from tgpso.robot import DEFAULT_ROBOT, TRIPOD_GROUPS

ROBOT = DEFAULT_ROBOT
MID = GaitParams(0.15, 0.08, 1.0)
DT_S = 1e-3
ADJACENT = [(i, (i + 1) % 6) for i in range(6)]
"""Neighbouring legs around the body (1-2, 2-3, 3-4, 4-5, 5-6, 6-1)."""


def _tripod_reference_offsets(length: np.ndarray, height: np.ndarray, cycles: np.ndarray,
                              ramp_cycles: float, divisor: float) -> tuple[np.ndarray, ...]:
    """The tripod offsets as they were computed before the families (the reference)."""
    phase = np.mod(cycles, 1.0)
    first = phase < 0.5
    p = 2.0 * phase - np.where(first, 0.0, 1.0)
    ang = 2.0 * np.pi * p
    x_swing = length * (-0.25 + 0.5 * (p - np.sin(ang) / divisor))
    x_stance = length * (0.25 - 0.5 * p)
    z_swing = (0.5 * height) * (1.0 - np.cos(ang))
    if ramp_cycles > 0:
        c = np.minimum(cycles / ramp_cycles, 1.0)
        env = 0.5 * (1.0 - np.cos(np.pi * c))
        x_swing, x_stance, z_swing = x_swing * env, x_stance * env, z_swing * env
    group = np.array([0, 1, 0, 1, 0, 1])
    x = np.stack([np.where(first, x_swing, x_stance), np.where(first, x_stance, x_swing)], -1)
    z = np.stack([np.where(first, z_swing, 0.0), np.where(first, 0.0, z_swing)], -1)
    return x[..., group], z[..., group]


GRID = [GaitParams(L, H, f) for L, H, f in
        itertools.product((0.0, 0.07, 0.15, 0.3), (0.0, 0.08, 0.2), (0.5, 1.0, 1.37, 2.0))]


@pytest.mark.parametrize("profile", SWING_PROFILES)
def test_the_tripod_gives_todays_arrays_bit_for_bit(profile: str) -> None:
    t = np.arange(0.0, 4.5, DT_S)
    theta = np.array([g.as_tuple() for g in GRID])
    divisor = 2.0 * np.pi if profile == "body-cycloid" else np.pi
    dx, dz = _tripod_reference_offsets(theta[:, 0, None], theta[:, 1, None],
                                       t[None, :] * theta[:, 2, None], 1.0, divisor)
    nominal = ROBOT.nominal_feet_body_m()
    feet = foot_targets_body_m_batch(GRID, t, swing_profile=profile)  # type: ignore[arg-type]
    assert np.array_equal(feet[..., 0], nominal[:, 0] + dx)
    assert np.array_equal(feet[..., 2], nominal[:, 2] + dz)
    az = ROBOT.mount_azimuths_rad()
    legs = body_to_leg_frames(nominal, ROBOT)
    q_ref = legs_ik_xyz(legs[:, 0] + np.cos(az) * dx, legs[:, 1] - np.sin(az) * dx,
                        legs[:, 2] + dz, ROBOT).reshape(len(GRID), t.size, 18)
    q = joint_targets_rad_batch(GRID, t, swing_profile=profile)  # type: ignore[arg-type]
    assert np.array_equal(q, q_ref)
    assert np.array_equal(q, joint_targets_rad_batch(GRID, t, swing_profile=profile,  # type: ignore[arg-type]
                                                     family=TRIPOD))
    phase = np.mod(t * 1.37, 1.0)
    mask = swing_mask(GaitParams(0.1, 0.05, 1.37), t)
    assert np.array_equal(mask, (phase < 0.5)[:, None] != (np.arange(6) % 2 == 1))


def test_the_registry_declares_the_standard_families() -> None:
    assert list(FAMILIES) == ["tripod", "tetrapod", "ripple", "wave"]
    duty = {name: f.duty_factor for name, f in FAMILIES.items()}
    assert duty == pytest.approx({"tripod": 1 / 2, "tetrapod": 2 / 3, "ripple": 3 / 4,
                                  "wave": 5 / 6})
    assert TRIPOD.support_groups == TRIPOD_GROUPS
    assert [len(g) for g in WAVE.support_groups] == [1] * 6
    # ripple: the legs of a side a third of a cycle apart (left 3 -> 2 -> 1, right 4 -> 5 -> 6)
    o = RIPPLE.phase_offsets
    for side in ((2, 1, 0), (3, 4, 5)):
        assert np.mod(np.diff([o[i] for i in side]), 1.0) == pytest.approx([1 / 3, 1 / 3])
    for f in FAMILIES.values():
        assert f.parameter_names[:3] == ("step_length_m", "step_height_m", "step_frequency_hz")
        assert (DUTY_PARAMETER in f.parameter_names) == (f.duty_factor_bounds is not None)
    with pytest.raises(ValueError, match="unknown 'pentapod'; expected one of tripod"):
        gait_family("pentapod")


@pytest.mark.parametrize("family", FAMILIES.values(), ids=list(FAMILIES))
def test_each_leg_swings_its_share_and_neighbours_never_swing_together(
        family: GaitFamily) -> None:
    phase = (np.arange(60000) + 0.5) / 60000
    swinging = family.swinging(phase)
    np.testing.assert_allclose(swinging.mean(axis=0), 1 - family.duty_factor, atol=1e-4)
    for i, j in ADJACENT:
        assert not np.any(swinging[:, i] & swinging[:, j]), (i, j)
    stance_counts = (~swinging).sum(axis=1)
    assert stance_counts.min() == {"tripod": 3, "tetrapod": 4, "ripple": 4, "wave": 5}[
        family.name]
    # every stance set holds the body centre with the tripod's margin or more
    scale = family.support_scale_m(ROBOT)
    assert scale == pytest.approx(ROBOT.tripod_inradius_m(), rel=1e-12)


@pytest.mark.parametrize("family", FAMILIES.values(), ids=list(FAMILIES))
def test_stance_feet_move_back_at_l_f_and_swing_feet_lift_h(family: GaitFamily) -> None:
    gait = GaitParams(0.2, 0.07, 1.25)
    t = np.arange(round(3 / gait.step_frequency_hz / DT_S)) * DT_S
    feet = foot_targets_body_m(gait, t, family=family)
    later = t >= 1.0 / gait.step_frequency_hz  # after the ramp
    swinging = swing_mask(gait, t, family)
    vx = np.diff(feet[:, :, 0], axis=0) / DT_S
    inside = later[:-1, None] & ~swinging[1:] & ~swinging[:-1]  # both ends of the step in stance
    np.testing.assert_allclose(vx[inside], -gait.ideal_speed_mps, rtol=1e-6)
    lift = feet[:, :, 2] - ROBOT.nominal_feet_body_m()[:, 2]
    assert lift[later].max() == pytest.approx(gait.step_height_m, rel=1e-4)
    assert np.all(lift[~swinging] == 0.0)
    dx = feet[:, :, 0] - ROBOT.nominal_feet_body_m()[:, 0]
    stroke = family.duty_factor * gait.step_length_m
    assert dx[later].max() == pytest.approx(stroke / 2, rel=1e-3)
    assert dx[later].min() == pytest.approx(-stroke / 2, rel=1e-3)
    # continuous: no step moves a foot by more than its peak speed allows
    assert np.abs(np.diff(feet, axis=0)).max() < 12 * gait.ideal_speed_mps * DT_S


def test_ripple_takes_its_duty_factor_as_a_parameter() -> None:
    gait, family = RIPPLE.from_values([0.15, 0.08, 1.0, 0.7])
    assert gait == MID and family.duty_factor == 0.7
    assert family.named_parameters(gait) == {"step_length_m": 0.15, "step_height_m": 0.08,
                                             "step_frequency_hz": 1.0, DUTY_PARAMETER: 0.7}
    assert swing_mask(gait, np.arange(0, 1, 1e-4), family).mean() == pytest.approx(0.3, abs=1e-3)
    with pytest.raises(ValueError, match="outside the allowed range"):
        RIPPLE.from_values([0.15, 0.08, 1.0, 0.5])
    with pytest.raises(ValueError, match="has 3 parameters"):
        WAVE.from_values([0.15, 0.08, 1.0, 0.8])
    with pytest.raises(ValueError, match="fixed"):
        WAVE.with_duty_factor(0.8)
    assert TRIPOD.named_parameters(gait) == dict(zip(TRIPOD.parameter_names, gait.as_tuple(),
                                                     strict=True))


def _switch(first: GaitFamily, second: GaitFamily) -> tuple[np.ndarray, int]:
    osc = GaitOscillator(MID, DT_S, family=first)
    before = [osc.next_cycle().joint_targets_rad for _ in range(3)]
    osc.request(MID, second)
    after = [osc.next_cycle().joint_targets_rad for _ in range(3)]
    assert osc.family == second
    return np.concatenate(before + after), sum(len(b) for b in before)


@pytest.mark.parametrize(("first", "second"),
                         [(a, b) for a in FAMILIES for b in FAMILIES if a != b])
def test_a_family_switch_has_no_jump_in_the_joint_targets(first: str, second: str) -> None:
    targets, k = _switch(FAMILIES[first], FAMILIES[second])
    step = np.abs(np.diff(targets, axis=0))
    normal = step[1000:k - 1].max()  # the old family's largest change in one step
    assert step[k - 1].max() <= 1.05 * normal  # across the switch
    # during and after the blend: no step larger than either family's own largest step
    new_alone = np.abs(np.diff(_switch(FAMILIES[second], FAMILIES[second])[0], axis=0))
    assert step[k:].max() <= 1.5 * max(normal, new_alone[1000:].max())
    # after the blend the targets are the new family's own (same phase, same gait)
    t = np.arange(targets.shape[0]) * DT_S
    own = joint_targets_at_phase_rad(np.full(t.size, MID.step_length_m),
                                     np.full(t.size, MID.step_height_m), t, t,
                                     family=FAMILIES[second])
    np.testing.assert_allclose(targets[k + 1000:], own[k + 1000:], atol=1e-12)


def test_a_request_during_a_family_blend_waits_for_its_end() -> None:
    osc = GaitOscillator(MID, DT_S, transition_cycles=2.0)
    osc.next_cycle()
    osc.request(MID, WAVE)
    osc.next_cycle()  # the blend to wave begins, lasting two cycles
    osc.request(GaitParams(0.1, 0.05, 1.0), TRIPOD)
    osc.next_cycle()  # still blending: the request waits
    assert osc.family == WAVE and osc.gait == MID
    osc.next_cycle()
    assert osc.family == TRIPOD and osc.gait == GaitParams(0.1, 0.05, 1.0)


def test_the_gait_parameters_are_the_fields_of_gait_params() -> None:
    import dataclasses

    from tgpso.gait.families import GAIT_PARAMETERS
    from tgpso.gait.params import BOUNDS

    assert tuple(p.name for p in GAIT_PARAMETERS) == tuple(
        f.name for f in dataclasses.fields(GaitParams))
    assert tuple(p.bounds for p in GAIT_PARAMETERS) == BOUNDS
