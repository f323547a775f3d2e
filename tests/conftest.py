"""Shared fixtures: an evaluator (building a scene and settling it takes a moment, so tests
share it) and a builder of synthetic Signals for the metrics tests."""

from __future__ import annotations

from collections.abc import Callable, Iterator

from tgpso.render.gl import GLUnavailableError, select_backend

# MuJoCo fixes its GL backend when first imported (the next imports do that): choose a
# headless one now so that the render tests can open a context; without one they skip.
try:
    GL_BACKEND: str | None = select_backend()
    GL_PROBLEM = ""
except GLUnavailableError as _exc:
    GL_BACKEND, GL_PROBLEM = None, str(_exc)

import numpy as np
import pytest

from tgpso.ground import resolve_terrain
from tgpso.robot import DEFAULT_ROBOT, N_LEGS
from tgpso.signals import Signals
from tgpso.tasks import Evaluator


@pytest.fixture(scope="session")
def rock_evaluator() -> Iterator[Evaluator]:
    with Evaluator(resolve_terrain("rock"), nthread=2) as ev:
        yield ev


def build_signals(n_steps: int = 1000, dt_s: float = 1e-3, **overrides: np.ndarray) -> Signals:
    """Signals of ``n_steps`` samples; every trace not in ``overrides`` is a still, level robot
    at its standing height with all six feet on the ground, evenly loaded, joints at rest."""
    robot = DEFAULT_ROBOT
    body = np.array([0.0, 0.0, robot.stand_height_m])
    feet = robot.nominal_feet_body_m() + body
    traces: dict[str, np.ndarray] = {
        "time_s": np.arange(n_steps) * dt_s,
        "com_pos_m": np.tile(body, (n_steps, 1)),
        "body_pos_m": np.tile(body, (n_steps, 1)),
        "body_quat": np.tile([1.0, 0.0, 0.0, 0.0], (n_steps, 1)),
        "body_gyro_radps": np.zeros((n_steps, 3)),
        "body_acc_mps2": np.tile([0.0, 0.0, 9.81], (n_steps, 1)),
        "foot_pos_m": np.tile(feet, (n_steps, 1, 1)),
        "foot_force_n": np.full((n_steps, N_LEGS), robot.weight_n / N_LEGS),
        "joint_pos_rad": np.zeros((n_steps, 18)),
        "joint_vel_radps": np.zeros((n_steps, 18)),
        "joint_torque_nm": np.zeros((n_steps, 18)),
        "joint_power_w": np.zeros((n_steps, 18)),
        "ground_height_m": np.zeros((n_steps, N_LEGS)),
        "body_ground_height_m": np.zeros(n_steps),
    }
    unknown = set(overrides) - set(traces)
    if unknown:
        raise KeyError(f"unknown traces {sorted(unknown)}")
    traces.update(overrides)
    return Signals(dt_s=dt_s, foot_radius_m=robot.leg.foot_radius_m, **traces)


@pytest.fixture
def make_signals() -> Callable[..., Signals]:
    return build_signals
