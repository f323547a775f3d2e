"""The contract every registered optimizer passes (one parametrised suite, as in optuna)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import stats

from tgpso.optim import OPTIMIZERS, Optimizer, get_function, make_optimizer, minimize
from tgpso.optim.registry import OPTIONAL

NAMES = list(OPTIMIZERS)
BOUNDS = [[-5.0, 10.0], [0.0, 0.3], [0.5, 2.0]]  # asymmetric, origin inside / on / outside
MODULES = {"cma": "cma", "tpe": "optuna"}


def _need(name: str) -> None:
    if name in OPTIONAL:
        pytest.importorskip(MODULES[name])


def _loss(x: np.ndarray) -> np.ndarray:
    return np.sum(((x - np.array([1.0, 0.1, 1.7])) / np.array([15.0, 0.3, 1.5])) ** 2, axis=1)


def _make(name: str, seed: int, budget: int = 47, population: int = 10) -> Optimizer:
    return make_optimizer(name, BOUNDS, population=population, budget=budget,
                          rng=np.random.default_rng(seed))


def _run(opt: Optimizer) -> list[np.ndarray]:
    batches = []
    while opt.stop() is None:
        x = opt.ask()
        batches.append(x)
        opt.tell(x, _loss(x))
    return batches


@pytest.mark.parametrize("name", NAMES)
def test_inside_bounds_and_exact_budget(name: str) -> None:
    _need(name)
    opt = _make(name, 0)
    batches = _run(opt)
    x = np.concatenate(batches)
    lo, hi = np.array(BOUNDS).T
    assert np.all(x >= lo) and np.all(x <= hi)
    assert len(x) == opt.evaluations == 47
    assert all(1 <= len(b) <= 10 for b in batches)
    assert opt.stop() is not None and "budget" in opt.stop()
    with pytest.raises(RuntimeError):
        opt.ask()
    hist = opt.history_evaluation
    assert len(hist) == 47 and np.all(np.diff(hist) <= 0)
    assert hist[-1] == opt.best_value == opt.history_iteration[-1]
    assert opt.best_value == pytest.approx(float(_loss(opt.best_x[None, :])[0]))


@pytest.mark.parametrize("name", NAMES)
def test_same_seed_same_run(name: str) -> None:
    _need(name)
    a, b = _run(_make(name, 7)), _run(_make(name, 7))
    assert len(a) == len(b) and all(np.array_equal(p, q) for p, q in zip(a, b, strict=True))
    c = _run(_make(name, 8))
    assert not np.array_equal(np.concatenate(a), np.concatenate(c))


@pytest.mark.parametrize("pending", [False, True], ids=["after-tell", "after-ask"])
@pytest.mark.parametrize("name", NAMES)
def test_state_round_trip_resumes_bit_for_bit(name: str, pending: bool) -> None:
    _need(name)
    whole = _make(name, 3)
    reference = _run(whole)
    first = _make(name, 3)
    for _ in range(3 if name != "ngo-sequential" else 25):
        x = first.ask()
        first.tell(x, _loss(x))
    if pending:
        first.ask()
    text = json.dumps(first.state_dict(), allow_nan=False)  # a JSON checkpoint file
    resumed = _make(name, 999)  # a different generator: the state must overwrite it
    resumed.load_state_dict(json.loads(text))
    rest = _run(resumed)
    tail = reference[len(reference) - len(rest):]
    assert all(np.array_equal(p, q) for p, q in zip(tail, rest, strict=True))
    assert np.array_equal(resumed.history_evaluation, whole.history_evaluation)
    assert np.array_equal(resumed.history_iteration, whole.history_iteration)
    assert np.array_equal(resumed.best_x, whole.best_x)
    assert resumed.rng.bit_generator.state == whole.rng.bit_generator.state


@pytest.mark.parametrize("name", NAMES)
def test_ask_tell_misuse(name: str) -> None:
    _need(name)
    opt = _make(name, 0)
    with pytest.raises(RuntimeError):
        opt.tell(np.zeros((1, 3)), [0.0])
    x = opt.ask()
    assert np.array_equal(x, opt.ask())  # asking again returns the pending batch
    with pytest.raises(ValueError):
        opt.tell(x + 1e-9, _loss(x))
    with pytest.raises(ValueError):
        opt.tell(x, _loss(x)[:-1])
    f = _loss(x)
    f[0] = np.nan  # a failed evaluation ranks last
    opt.tell(x, f)
    assert np.isfinite(opt.best_value)
    other = make_optimizer("random" if name != "random" else "pso", BOUNDS, population=10,
                           budget=47, rng=np.random.default_rng(0))
    with pytest.raises(ValueError):
        opt.load_state_dict(other.state_dict())


@pytest.mark.parametrize("name", NAMES)
def test_rejects_bad_settings(name: str) -> None:
    with pytest.raises(ValueError, match="budget"):
        _make(name, 0, budget=5, population=10)
    with pytest.raises(ValueError, match="population"):
        _make(name, 0, budget=50, population=0)
    with pytest.raises(ValueError, match="bounds"):
        make_optimizer(name, [[1.0, 0.0]], rng=np.random.default_rng(0))


# (dim, population, budget) per optimizer, if one needs other settings to stay fast.
BEAT_RANDOM: dict[str, tuple[int, int, int]] = {}
SEEDS = range(8)


def _final(name: str, fname: str, seed: int, settings_of: str) -> float:
    dim, population, budget = BEAT_RANDOM.get(settings_of, (5, 20, 300))
    f = get_function(fname)
    opt = make_optimizer(name, f.bounds(dim), population=population, budget=budget,
                         rng=np.random.default_rng(seed))
    return minimize(opt, f).best_value


@pytest.mark.parametrize("fname", ["sphere", "rastrigin"])
@pytest.mark.parametrize("name", [n for n in NAMES if n != "random"])
def test_better_than_random_search(name: str, fname: str) -> None:
    _need(name)
    mine = [_final(name, fname, 100 + s, name) for s in SEEDS]
    floor = [_final("random", fname, 100 + s, name) for s in SEEDS]
    p = stats.mannwhitneyu(mine, floor, alternative="less").pvalue
    assert p < 0.01, (mine, floor)




@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_checkpoint_every_iteration_at_spec_budget(name: str) -> None:
    """As the experiments runner will: 20 x 30 = 600 evaluations, a JSON checkpoint after every
    tell, each iteration run by a fresh instance loaded from the file."""
    _need(name)
    f = get_function("rastrigin")

    def fresh(seed: int) -> Optimizer:
        return make_optimizer(name, f.bounds(3), population=20, budget=600,
                              rng=np.random.default_rng(seed))

    whole = fresh(11)
    minimize(whole, f)
    text = json.dumps(fresh(11).state_dict(), allow_nan=False)
    while True:
        opt = fresh(0)
        opt.load_state_dict(json.loads(text))
        if opt.stop() is not None:
            break
        x = opt.ask()
        opt.tell(x, f(x))
        text = json.dumps(opt.state_dict(), allow_nan=False)
    assert np.array_equal(opt.history_evaluation, whole.history_evaluation)
    assert np.array_equal(opt.best_x, whole.best_x)
