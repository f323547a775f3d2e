"""Incline metrics: path length, the potential-energy term, pitch and roll, fell and stuck."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from tgpso.metrics.incline import body_pitch_roll_deg, incline_metrics
from tgpso.robot import DEFAULT_ROBOT
from tgpso.signals import Signals

Make = Callable[..., Signals]

MASS = DEFAULT_ROBOT.total_mass_kg


def _climb(build_signals: Make, slope_deg: float, speed_mps: float = 0.2,
           n: int = 3000) -> Signals:
    t = np.arange(n) * 1e-3
    tan = math.tan(math.radians(slope_deg))
    com = np.column_stack([speed_mps * t, np.zeros(n), 0.3 + speed_mps * t * tan])
    half = math.radians(slope_deg) / 2  # nose up: a rotation of -slope about y
    quat = np.tile([math.cos(half), 0.0, -math.sin(half), 0.0], (n, 1))
    return build_signals(n, com_pos_m=com, body_quat=quat,
                         body_ground_height_m=speed_mps * t * tan)


def test_on_a_slope_the_path_is_the_hypotenuse_and_climbing_is_its_own_term(
        make_signals: Make) -> None:
    s = _climb(make_signals, 10.0)
    m = incline_metrics(s, 300.0, MASS, 1.0, 0.3)
    dx = float(s.com_pos_m[-1, 0] - s.com_pos_m[0, 0])
    assert m.path_distance_m == pytest.approx(dx / math.cos(math.radians(10.0)))
    rise = m.potential_energy_j / (MASS * 9.81)
    assert rise == pytest.approx(m.path_distance_m * math.sin(math.radians(10.0)))
    assert m.cot_net < m.cot_path and m.cot_net == pytest.approx(
        (300.0 - m.potential_energy_j) / (MASS * 9.81 * m.path_distance_m))
    assert m.pitch_mean_deg == pytest.approx(10.0) and abs(m.roll_mean_deg) < 1e-9
    assert m.outcome == "walked"


def test_on_flat_ground_the_path_is_the_forward_distance(make_signals: Make) -> None:
    s = _climb(make_signals, 0.0)
    m = incline_metrics(s, 300.0, MASS, 1.0, 0.3)
    assert m.path_distance_m == float(s.com_pos_m[-1, 0] - s.com_pos_m[0, 0])
    assert m.potential_energy_j == 0.0 and m.cot_net == m.cot_path


def test_a_robot_that_stops_is_stuck_and_one_on_its_side_fell(make_signals: Make) -> None:
    still = make_signals(3000)
    assert incline_metrics(still, 10.0, MASS, 1.0, 0.3).outcome == "stuck"
    assert math.isinf(incline_metrics(still, 10.0, MASS, 1.0, 0.3).cot_net)
    quat = np.tile([math.cos(math.radians(40)), math.sin(math.radians(40)), 0, 0], (3000, 1))
    rolled = make_signals(3000, body_quat=quat)
    m = incline_metrics(rolled, 10.0, MASS, 1.0, 0.3)
    assert m.outcome == "fell" and m.roll_max_deg == pytest.approx(80.0)
    assert incline_metrics(still, 10.0, MASS, 1.0, 0.0).outcome == "fell"  # body on ground


def test_pitch_and_roll_signs() -> None:
    a = math.radians(15) / 2
    pitch, roll = body_pitch_roll_deg(np.array([[math.cos(a), math.sin(a), 0.0, 0.0],
                                                [math.cos(a), 0.0, -math.sin(a), 0.0]]))
    np.testing.assert_allclose(roll, [15.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(pitch, [0.0, 15.0], atol=1e-9)
