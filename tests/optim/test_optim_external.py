"""CMA-ES and TPE adapters: restarts, global-state hygiene, replay checkpoints."""

from __future__ import annotations

import json
from collections.abc import Callable

import numpy as np
import pytest

from tgpso.optim import Optimizer, make_optimizer

BOUNDS = [[0.0, 1.0]] * 3


def _drive(opt: Optimizer, loss: Callable[[np.ndarray], np.ndarray],
           stop_after: int | None = None) -> list[np.ndarray]:
    asked = []
    while opt.stop() is None and (stop_after is None or len(asked) < stop_after):
        x = opt.ask()
        asked.append(x)
        opt.tell(x, loss(x))
    return asked


def test_cma_restarts_until_the_budget_is_spent() -> None:
    pytest.importorskip("cma")
    flat = lambda x: np.zeros(len(x))  # noqa: E731  (pycma stops on a flat landscape)
    opt = make_optimizer("cma", BOUNDS, population=10, budget=300, rng=np.random.default_rng(0))
    whole = _drive(opt, flat)
    assert opt.evaluations == 300 and len(opt.restarts) >= 1
    part = make_optimizer("cma", BOUNDS, population=10, budget=300, rng=np.random.default_rng(0))
    _drive(part, flat, stop_after=len(whole) - 3)
    again = make_optimizer("cma", BOUNDS, population=10, budget=300, rng=np.random.default_rng(1))
    again.load_state_dict(json.loads(json.dumps(part.state_dict())))
    assert again.restarts == part.restarts
    rest = _drive(again, flat)
    assert all(np.array_equal(a, b) for a, b in zip(whole[-3:], rest, strict=True))


@pytest.mark.parametrize(("name", "module"), [("cma", "cma"), ("tpe", "optuna")])
def test_leaves_numpy_global_random_state_alone(name: str, module: str) -> None:
    pytest.importorskip(module)
    np.random.seed(123)  # noqa: NPY002  (the legacy global state is what is checked)
    before = np.random.get_state()[1].copy()  # noqa: NPY002
    opt = make_optimizer(name, BOUNDS, population=5, budget=30, rng=np.random.default_rng(0))
    _drive(opt, lambda x: np.sum(x**2, axis=1))
    assert np.array_equal(before, np.random.get_state()[1])  # noqa: NPY002


def test_tpe_one_at_a_time() -> None:
    pytest.importorskip("optuna")
    opt = make_optimizer("tpe", BOUNDS, population=1, budget=15, rng=np.random.default_rng(0))
    asked = _drive(opt, lambda x: np.sum((x - 0.3) ** 2, axis=1))
    assert len(asked) == 15 and all(len(a) == 1 for a in asked)


def test_replay_detects_a_tampered_checkpoint() -> None:
    pytest.importorskip("cma")
    opt = make_optimizer("cma", BOUNDS, population=5, budget=30, rng=np.random.default_rng(0))
    _drive(opt, lambda x: np.sum(x**2, axis=1), stop_after=3)
    state = opt.state_dict()
    state["algorithm_state"]["told"][0][0] = 123.0  # a different history proposes differently
    fresh = make_optimizer("cma", BOUNDS, population=5, budget=30, rng=np.random.default_rng(0))
    with pytest.raises(RuntimeError, match="replaying"):
        fresh.load_state_dict(state)
