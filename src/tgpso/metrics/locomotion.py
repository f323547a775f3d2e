"""How far and how straight the robot walked: speed, lateral drift, heading change.

All functions take the samples of the measurement window only.  Displacements are between
the first and the last sample of the window, and durations are the time between them.
"""

from __future__ import annotations

import numpy as np


def window_duration_s(time_s: np.ndarray) -> float:
    """Time between the first and the last sample (s); 0 for a single sample."""
    return float(time_s[-1] - time_s[0])


def forward_distance_m(com_pos_m: np.ndarray) -> float:
    """Signed displacement of the COM along world x (the walking direction) (m)."""
    return float(com_pos_m[-1, 0] - com_pos_m[0, 0])


def forward_speed_mps(com_pos_m: np.ndarray, time_s: np.ndarray) -> float:
    """Mean forward COM speed: x displacement / duration (m/s); 0 for a single sample."""
    duration_s = window_duration_s(time_s)
    if duration_s <= 0:
        return 0.0
    return forward_distance_m(com_pos_m) / duration_s


def lateral_drift_m(com_pos_m: np.ndarray) -> float:
    """Signed displacement of the COM along world y (left positive) (m)."""
    return float(com_pos_m[-1, 1] - com_pos_m[0, 1])


def yaw_rad(body_quat: np.ndarray) -> np.ndarray:
    """(T,) heading (rotation about world z) of unit quaternions (w, x, y, z) (rad)."""
    w, x, y, z = body_quat.T
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def yaw_change_rad(body_quat: np.ndarray) -> float:
    """Heading change over the window, unwrapped, left turn positive (rad)."""
    yaw = np.unwrap(yaw_rad(body_quat))
    return float(yaw[-1] - yaw[0])
