"""Walking the fixed gait on rigid slopes: the COM climbs as the slope says."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from tgpso.gait.params import GaitParams
from tgpso.ground import TERRAIN_PRESETS
from tgpso.ground.surface import Surface
from tgpso.tasks import Evaluator

GAIT = GaitParams(0.18, 0.07, 1.0)


@pytest.mark.parametrize("slope_deg", [10.0, -10.0])
def test_on_a_10_degree_slope_the_com_rises_by_distance_times_sin(slope_deg: float) -> None:
    hill = replace(TERRAIN_PRESETS["rock"], surface=Surface(slope_deg=slope_deg))
    with Evaluator(hill) as ev:
        result = ev.evaluate_one(GAIT)
    assert not result.failed and result.outcome == "walked"
    inc = result.incline
    assert inc is not None and inc.path_distance_m > 0.3
    rise_m = inc.potential_energy_j / (ev.robot.total_mass_kg * 9.81)
    expected_m = inc.path_distance_m * math.sin(math.radians(slope_deg))
    assert rise_m == pytest.approx(expected_m, rel=0.05)
    assert inc.pitch_mean_deg == pytest.approx(slope_deg, abs=1.5)


def test_a_rough_walk_is_the_same_bits_for_the_same_seed() -> None:
    rough = replace(TERRAIN_PRESETS["rock"], surface=Surface(roughness_rms_m=0.02, seed=5))
    results = []
    for _ in range(2):
        with Evaluator(rough) as ev:
            results.append(ev.evaluate_one(GAIT))
    a, b = results
    assert a.to_dict() == b.to_dict() and a.surface_dict() == b.surface_dict()
    with Evaluator(replace(rough, surface=Surface(roughness_rms_m=0.02, seed=6))) as ev:
        assert ev.evaluate_one(GAIT).to_dict() != a.to_dict()  # the seed matters
