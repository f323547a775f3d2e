"""Evaluation protocol 2: each gait walks its ramp-in plus whole measured cycles, no more."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tgpso.gait.params import GaitParams
from tgpso.ground import resolve_terrain
from tgpso.tasks import Evaluator, EvaluatorSettings
from tgpso.tasks.gait_task import score
from tgpso.tasks.protocol import PROTOCOL_VERSION, Protocol

SLOW, MID, FAST = GaitParams(0.2, 0.05, 0.5), GaitParams(0.2, 0.05, 1.3), GaitParams(0.2, 0.05, 2.0)


def test_each_gait_walks_ramp_in_plus_whole_cycles_lasting_the_minimum() -> None:
    p = Protocol()
    assert p.version == PROTOCOL_VERSION == 2
    assert p.walk_s_for(FAST) == pytest.approx(0.5 + 3.0 + 0.05)  # 6 measured cycles of 0.5 s
    assert p.walk_s_for(SLOW) == pytest.approx(2.0 + 4.0 + 0.05)  # the two-cycle minimum wins
    assert p.window_cycles(MID) == 4  # ceil(3 s x 1.3 Hz)
    start, stop = p.window_s(MID)
    assert start == pytest.approx(1 / 1.3) and stop == pytest.approx(5 / 1.3)
    assert p.n_steps(MID, 1e-3) == 3897  # the window's samples (t < 3.8462 s) and 50 ms


def test_protocol_1_walks_every_gait_the_same_time() -> None:
    p = Protocol(walk_s=6.0)
    assert p.version == 1
    assert p.n_steps(FAST, 1e-3) == p.n_steps(SLOW, 1e-3) == 6000
    assert p.window_cycles(FAST) == 11 and p.window_cycles(SLOW) == 2
    with pytest.raises(ValueError, match="too short"):
        Protocol(walk_s=3.0)


def test_the_version_is_recorded_with_the_settings() -> None:
    recorded = dataclasses.asdict(EvaluatorSettings())["protocol"]
    assert recorded["version"] == 2 and recorded["walk_s"] is None
    assert dataclasses.asdict(Protocol(walk_s=6.0))["version"] == 1


def test_a_gait_scores_the_same_walked_longer_so_nothing_depends_on_padding() -> None:
    """The targets depend on time only, so a longer walk's first steps are the protocol walk:
    the same window of a 7 s rollout gives the same bits as the gait's own shorter rollout."""
    rock = resolve_terrain("rock")
    with Evaluator(rock) as ev:
        own = ev.evaluate([FAST, MID])
        ctrl, errors = ev.controls([FAST, MID], n_steps=7000)
        out = ev.sim.open_loop(ctrl)
        longer = [score(g, rock, ev.sim.trace(out, b, errors[b]).signals, None, ev.settings)
                  for b, g in enumerate([FAST, MID])]
    for a, b in zip(own, longer, strict=True):
        assert a.to_dict() == b.to_dict()


def test_threads_take_gaits_of_different_lengths_and_return_them_in_order() -> None:
    gaits = [SLOW, FAST, MID, GaitParams(0.3, 0.02, 1.9), GaitParams(0.1, 0.1, 0.7)]
    sand = resolve_terrain("sand")
    with Evaluator(sand, nthread=1) as one, Evaluator(sand, nthread=2) as two:
        a = [e.to_dict() for e in one.evaluate(gaits)]
        b = [e.to_dict() for e in two.evaluate(gaits)]
        assert [one.n_steps(g) for g in gaits] == [6050, 3550, 3897, 3735, 5765]
    assert a == b
    assert [r["step_frequency_hz"] for r in a] == [g.step_frequency_hz for g in gaits]
    assert np.isfinite([r["reward"] for r in a]).all()
