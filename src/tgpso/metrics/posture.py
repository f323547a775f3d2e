"""Body height: COM height fluctuation and the body box's clearance above the ground."""

from __future__ import annotations

import numpy as np

from tgpso.robot import RobotGeometry


def com_z_std_m(com_pos_m: np.ndarray, ground_level_m: np.ndarray | float = 0.0) -> float:
    """Standard deviation (population, ddof=0) of the COM height over the window (m), above
    ``ground_level_m`` (T,) (the level under the body: 0 on flat ground, a slope's rise
    otherwise)."""
    return float(np.std(com_pos_m[:, 2] - ground_level_m))


def com_z_range_m(com_pos_m: np.ndarray, ground_level_m: np.ndarray | float = 0.0) -> float:
    """Peak-to-peak COM height above ``ground_level_m`` over the window (m)."""
    return float(np.ptp(com_pos_m[:, 2] - ground_level_m))


def body_lowest_z_m(body_pos_m: np.ndarray, body_quat: np.ndarray,
                    robot: RobotGeometry) -> np.ndarray:
    """(T,) height of the lowest corner of the body box, world frame (m).

    The box is centred at ``body_pos_m`` with the body's length (x), width (y) and height (z);
    a corner's height is p_z + R[2, :] . c, whose minimum over the eight corners is
    p_z - sum_i |R[2, i]| h_i with h the half-extents.
    """
    w, x, y, z = body_quat.T
    r20 = 2.0 * (x * z - w * y)
    r21 = 2.0 * (y * z + w * x)
    r22 = 1.0 - 2.0 * (x * x + y * y)
    reach_m = (np.abs(r20) * (robot.body_length_m / 2) + np.abs(r21) * (robot.body_width_m / 2)
               + np.abs(r22) * (robot.body_height_m / 2))
    return body_pos_m[:, 2] - reach_m


def min_body_clearance_m(body_pos_m: np.ndarray, body_quat: np.ndarray,
                         robot: RobotGeometry, ground_height_m: np.ndarray | float = 0.0
                         ) -> float:
    """Lowest height of the body box above the undisturbed ground over the window (m): above
    ``ground_height_m`` (T,), the surface under the body's centre (z = 0 on flat ground).

    Zero or negative means the body touched (or sank into) the ground.
    """
    return float(np.min(body_lowest_z_m(body_pos_m, body_quat, robot) - ground_height_m))
