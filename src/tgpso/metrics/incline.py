"""Metrics of walking on an incline: progress along the path, the potential-energy term of the
cost of transport, the body's pitch and roll, and whether the robot fell or got stuck.

The path is the ground level's course under the body (``Signals.body_ground_height_m``: the
inclined plane and its steps): its length over the window is the COM's forward displacement
and the level's rise together, sqrt(dx^2 + dlevel^2), signed by the forward displacement.  On
flat ground it is the forward distance.  These metrics are reported beside ``Metrics`` (in
``tgpso evaluate --json``); they enter no reward and no results record.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from tgpso.metrics.energy import MIN_DISTANCE_M
from tgpso.signals import Signals

__all__ = ["FALL_TILT_DEG", "STUCK_PROGRESS_M", "InclineMetrics", "Outcome",
           "body_pitch_roll_deg", "incline_metrics"]

FALL_TILT_DEG = 60.0
"""A body tilted further from level than this (degrees), or resting on the ground, fell."""
STUCK_PROGRESS_M = 0.01
"""Less progress than this along the path over the window's last two gait cycles (m): stuck."""
Outcome = Literal["walked", "fell", "stuck"]


@dataclass(frozen=True)
class InclineMetrics:
    """What the window shows of the walk over the surface (SI units; angles in degrees)."""

    path_distance_m: float
    """Signed length of the path walked (m): forward displacement with the level's rise."""
    path_speed_mps: float
    potential_energy_j: float
    """m g dz of the COM over the window (J): positive uphill."""
    cot_path: float
    """W / (m g s) over the path length s (inf below the minimum distance)."""
    cot_net: float
    """(W - potential energy) / (m g s): the cost of transport net of climbing."""
    pitch_mean_deg: float
    """Mean body pitch, nose up positive."""
    pitch_max_deg: float
    """Largest |pitch|."""
    roll_mean_deg: float
    """Mean body roll, left side up positive."""
    roll_max_deg: float
    """Largest |roll|."""
    fell: bool
    stuck: bool
    outcome: Outcome

    def to_dict(self) -> dict[str, float | bool | str]:
        return dataclasses.asdict(self)


def body_pitch_roll_deg(body_quat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(T,) pitch (the body x axis above level, nose up positive) and roll (the body y axis
    above level, left up positive) of unit quaternions (w, x, y, z), degrees."""
    w, x, y, z = body_quat.T
    r20 = np.clip(2.0 * (x * z - w * y), -1.0, 1.0)
    r21 = np.clip(2.0 * (y * z + w * x), -1.0, 1.0)
    return np.degrees(np.arcsin(r20)), np.degrees(np.arcsin(r21))


def _tilt_deg(body_quat: np.ndarray) -> np.ndarray:
    x, y = body_quat[:, 1], body_quat[:, 2]
    return np.degrees(np.arccos(np.clip(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0)))


def _path_m(com: np.ndarray, level: np.ndarray, a: int, b: int) -> float:
    dx = float(com[b, 0] - com[a, 0])
    return math.copysign(math.hypot(dx, float(level[b] - level[a])), dx)


def incline_metrics(window: Signals, work_j: float, mass_kg: float, period_s: float,
                    min_body_clearance_m: float,
                    min_distance_m: float = MIN_DISTANCE_M) -> InclineMetrics:
    """The incline metrics of the window's samples (``window``: the selected signals),
    its joint work ``work_j`` (J), the robot's mass, the gait period (s) and the window's
    lowest body clearance (m)."""
    com, level = window.com_pos_m, window.body_ground_height_m
    n = com.shape[0]
    duration = float(window.time_s[-1] - window.time_s[0]) if n > 1 else 0.0
    path = _path_m(com, level, 0, n - 1)
    weight = mass_kg * window.gravity_mps2
    potential = weight * float(com[-1, 2] - com[0, 2])
    enough = path >= min_distance_m
    pitch, roll = body_pitch_roll_deg(window.body_quat)
    fell = bool(np.max(_tilt_deg(window.body_quat)) > FALL_TILT_DEG
                or min_body_clearance_m <= 0.0)
    last = max(0, n - 1 - round(2 * period_s / window.dt_s))
    stuck = not fell and _path_m(com, level, last, n - 1) < STUCK_PROGRESS_M
    return InclineMetrics(
        path_distance_m=path,
        path_speed_mps=path / duration if duration > 0 else 0.0,
        potential_energy_j=potential,
        cot_path=work_j / (weight * path) if enough else math.inf,
        cot_net=(work_j - potential) / (weight * path) if enough else math.inf,
        pitch_mean_deg=float(np.mean(pitch)),
        pitch_max_deg=float(np.max(np.abs(pitch))),
        roll_mean_deg=float(np.mean(roll)),
        roll_max_deg=float(np.max(np.abs(roll))),
        fell=fell,
        stuck=stuck,
        outcome="fell" if fell else "stuck" if stuck else "walked",
    )
