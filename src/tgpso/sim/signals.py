"""Recorded sensor signals of one rollout: what the robot's own sensors report, every step.

This is the contract between the simulator (which fills it) and the metrics (pure functions
of it).  All arrays share the leading time axis of length T (one sample per physics step);
sample k is the sensor reading *after* step k, at time ``time_s[k]``.  World frame: z up,
flat ground at z = 0 (the ground's surface before any sinkage), x is the walking direction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Signals:
    """Sensor traces of one rollout (SPEC section 4), SI units throughout."""

    dt_s: float
    """Physics step (s); the sampling interval of every trace."""
    time_s: np.ndarray
    """(T,) time since the start of the rollout (s)."""
    com_pos_m: np.ndarray
    """(T, 3) whole-robot centre of mass, world frame (m)."""
    body_pos_m: np.ndarray
    """(T, 3) body frame origin (centre of the body box), world frame (m)."""
    body_quat: np.ndarray
    """(T, 4) body orientation, unit quaternion (w, x, y, z), from the IMU's AHRS."""
    body_gyro_radps: np.ndarray
    """(T, 3) IMU angular velocity, body frame (rad/s)."""
    body_acc_mps2: np.ndarray
    """(T, 3) IMU specific force (accelerometer), body frame (m/s^2)."""
    foot_pos_m: np.ndarray
    """(T, 6, 3) foot-centre positions, world frame (m); subtract the foot radius for the sole."""
    foot_force_n: np.ndarray
    """(T, 6) normal contact force on each foot (N), >= 0 (foot force sensors)."""
    joint_pos_rad: np.ndarray
    """(T, 18) joint angles, leg-major (leg 1 coxa, femur, tibia, leg 2 ...) (rad)."""
    joint_vel_radps: np.ndarray
    """(T, 18) joint angular velocities (rad/s)."""
    joint_torque_nm: np.ndarray
    """(T, 18) joint actuator torques (N m)."""
    foot_radius_m: float
    """Radius of the spherical feet (m): sole height = foot centre z - radius."""

    def __post_init__(self) -> None:
        n = self.time_s.shape[0]
        shapes = {
            "com_pos_m": (n, 3),
            "body_pos_m": (n, 3),
            "body_quat": (n, 4),
            "body_gyro_radps": (n, 3),
            "body_acc_mps2": (n, 3),
            "foot_pos_m": (n, 6, 3),
            "foot_force_n": (n, 6),
            "joint_pos_rad": (n, 18),
            "joint_vel_radps": (n, 18),
            "joint_torque_nm": (n, 18),
        }
        for name, shape in shapes.items():
            got = getattr(self, name).shape
            if got != shape:
                raise ValueError(f"signals: {name} has shape {got}, expected {shape}")
        if self.dt_s <= 0:
            raise ValueError("signals: dt_s must be positive")

    @property
    def n_steps(self) -> int:
        return int(self.time_s.shape[0])

    def window(self, start_s: float, stop_s: float) -> Signals:
        """The samples with start_s <= t < stop_s, as a new Signals (views, no copies)."""
        idx = np.flatnonzero((self.time_s >= start_s - 1e-9) & (self.time_s < stop_s - 1e-9))
        if idx.size == 0:
            raise ValueError(f"signals: empty window [{start_s}, {stop_s}) s")
        sl = slice(int(idx[0]), int(idx[-1]) + 1)
        return Signals(
            dt_s=self.dt_s,
            time_s=self.time_s[sl],
            com_pos_m=self.com_pos_m[sl],
            body_pos_m=self.body_pos_m[sl],
            body_quat=self.body_quat[sl],
            body_gyro_radps=self.body_gyro_radps[sl],
            body_acc_mps2=self.body_acc_mps2[sl],
            foot_pos_m=self.foot_pos_m[sl],
            foot_force_n=self.foot_force_n[sl],
            joint_pos_rad=self.joint_pos_rad[sl],
            joint_vel_radps=self.joint_vel_radps[sl],
            joint_torque_nm=self.joint_torque_nm[sl],
            foot_radius_m=self.foot_radius_m,
        )
