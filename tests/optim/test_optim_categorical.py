"""A categorical last axis, searched natively by random search and TPE: the levels asked are
whole levels, random search draws them evenly, TPE learns which level is good, both resume
bit for bit, and the other optimizers say they do not take one."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tgpso.optim import OPTIMIZERS, make_optimizer

BOUNDS = [[0.0, 1.0], [0.0, 1.0], [0.0, 3.0]]  # two floats, then 4 levels 0..3


def _level(x: np.ndarray) -> np.ndarray:
    return np.round(x[:, -1]).astype(int)


def test_only_random_search_and_tpe_take_a_categorical() -> None:
    assert {n for n, c in OPTIMIZERS.items() if c.takes_categorical} == {"random", "tpe"}


def test_random_search_draws_every_level_evenly_each_generation() -> None:
    opt = make_optimizer("random", BOUNDS, population=8, budget=24,
                         rng=np.random.default_rng(0), categories=4)
    while opt.stop() is None:
        x = opt.ask()
        levels = _level(x)
        assert np.allclose(x[:, -1], levels, atol=1e-12)  # whole levels, nothing between
        assert sorted(np.bincount(levels, minlength=4).tolist()) == [2, 2, 2, 2]
        opt.tell(x, np.zeros(len(x)))


def test_a_categorical_needs_two_levels_beside_a_float() -> None:
    rng = np.random.default_rng(0)
    for bad in (1, -1):
        with pytest.raises(ValueError, match="categor"):
            make_optimizer("random", BOUNDS, population=4, budget=8, rng=rng, categories=bad)
    with pytest.raises(ValueError, match="categorical axis"):
        make_optimizer("random", [[0.0, 1.0]], population=4, budget=8, rng=rng, categories=2)
    with pytest.raises(TypeError):  # the others do not take one at all
        make_optimizer("pso", BOUNDS, population=4, budget=8, rng=rng, categories=4)


def test_tpe_learns_the_good_level_and_resumes_bit_for_bit() -> None:
    pytest.importorskip("optuna")

    def loss(x: np.ndarray) -> np.ndarray:  # level 2 is best by far
        return np.where(_level(x) == 2, 0.0, 1.0) + np.sum(x[:, :2] ** 2, axis=1)

    def make(seed: int) -> object:
        return make_optimizer("tpe", BOUNDS, population=5, budget=60,
                              rng=np.random.default_rng(seed), categories=4)

    whole, asked = make(0), []
    while whole.stop() is None:  # type: ignore[attr-defined]
        x = whole.ask()  # type: ignore[attr-defined]
        assert np.allclose(x[:, -1], _level(x), atol=1e-12)
        asked.append(x)
        whole.tell(x, loss(x))  # type: ignore[attr-defined]
    late = np.concatenate(asked[-4:])
    assert np.mean(_level(late) == 2) > 0.5  # uniform would give 0.25
    part = make(0)
    for x in asked[:5]:
        assert np.array_equal(part.ask(), x)  # type: ignore[attr-defined]
        part.tell(x, loss(x))  # type: ignore[attr-defined]
    again = make(7)
    again.load_state_dict(json.loads(json.dumps(part.state_dict())))  # type: ignore[attr-defined]
    assert np.array_equal(again.ask(), asked[5])  # type: ignore[attr-defined]
