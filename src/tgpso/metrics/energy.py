"""Mechanical work of the joints and the cost of transport (SPEC section 5)."""

from __future__ import annotations

import numpy as np

from tgpso.robot import GRAVITY_MPS2

MIN_DISTANCE_M = 1e-3
"""Below this forward distance (m) the cost of transport is infinite."""


def joint_work_j(joint_vel_radps: np.ndarray, joint_torque_nm: np.ndarray, dt_s: float) -> float:
    """W = integral of sum over joints |omega tau| dt (J), rectangle rule.

    Each sample is the reading after one physics step, so it stands for one step of dt_s;
    negative (braking) power counts as spent, since the servos do not recover energy.
    """
    power_w = joint_vel_radps * joint_torque_nm
    np.abs(power_w, out=power_w)  # in place: one (T, 18) temporary instead of two
    return float(power_w.sum() * dt_s)


def cost_of_transport(work_j: float, mass_kg: float, distance_m: float,
                      min_distance_m: float = MIN_DISTANCE_M) -> float:
    """COT = W / (m g s), dimensionless; +inf if s < min_distance_m (also when walking back)."""
    if not distance_m >= min_distance_m:
        return float("inf")
    return work_j / (mass_kg * GRAVITY_MPS2 * distance_m)
