"""Generated ground builds, settles and walks without a MuJoCo warning; feet barely penetrate."""

from __future__ import annotations

from dataclasses import replace

import pytest

from tgpso.gait.params import GaitParams
from tgpso.ground import TERRAIN_PRESETS
from tgpso.ground.generator import FAMILIES, family_surface
from tgpso.sim.diagnostics import foot_penetration_m, walk_warnings
from tgpso.tasks import Evaluator

GAIT = GaitParams(0.18, 0.07, 1.0)


def _walk(family: str, seed: int) -> tuple[dict[str, int], float, str]:
    ground = replace(TERRAIN_PRESETS["rock"], name=f"{family}-{seed}",
                     surface=family_surface(family, 0.5, seed))
    with Evaluator(ground) as ev:
        control, _ = ev.control(GAIT)
        raised = walk_warnings(ev.sim.scene, control, ev.settings.protocol.settle_s)
        depth = foot_penetration_m(ev.sim.scene, ev.sim.initial_state)
        outcome = ev.evaluate_one(GAIT).outcome
    return raised, depth, outcome


@pytest.mark.parametrize("family", FAMILIES)
def test_one_seed_of_each_family_walks_cleanly(family: str) -> None:
    raised, depth, outcome = _walk(family, 1)
    assert raised == {}
    assert 0.0 < depth < 0.005  # standing load on a height field: microns on rock
    assert outcome in ("walked", "stuck", "fell")  # an outcome, never an exception


@pytest.mark.slow
@pytest.mark.parametrize("family", FAMILIES)
def test_a_hundred_seeds_of_each_family_walk_without_a_warning(family: str) -> None:
    for seed in range(100):
        raised, depth, _ = _walk(family, seed)
        assert raised == {}, (family, seed, raised)
        assert depth < 0.005, (family, seed, depth)
