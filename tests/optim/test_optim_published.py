"""GWO and NGO equal straightforward transcriptions of the published loops, run in the caller's
coordinates (their moves are not translation invariant, so the frame matters)."""

from __future__ import annotations

import math

import numpy as np
from numpy.testing import assert_allclose

from tgpso.optim import GWO, NGO, SequentialNGO

LB, UB = np.array([-5.0, 0.5]), np.array([10.0, 2.0])


def _fobj(x: np.ndarray) -> float:
    return float((x[0] - 1.0) ** 2 + 10.0 * (x[1] - 1.2) ** 2)


def _reference_gwo(n: int, budget: int, rng: np.random.Generator) -> list[np.ndarray]:
    """Mirjalili's GWO.m, leaders kept as the true best three so far."""
    g = math.ceil(budget / n)
    x = LB + rng.random((n, 2)) * (UB - LB)
    best: list[tuple[float, np.ndarray]] = []
    evaluated = []
    for l in range(g):  # noqa: E741 (the reference code's name)
        x = np.clip(x, LB, UB)
        evaluated.append(x.copy())
        best = sorted(best + [(_fobj(xi), xi.copy()) for xi in x], key=lambda t: t[0])[:3]
        a = 2.0 - l * 2.0 / g
        r1, r2 = rng.random((3, n, 2)), rng.random((3, n, 2))
        moves = []
        for p, (_, leader) in enumerate(best):
            big_a, big_c = 2 * a * r1[p] - a, 2 * r2[p]
            moves.append(leader - big_a * np.abs(big_c * leader - x))
        x = sum(moves) / 3.0
    return evaluated


def _reference_ngo(n: int, iterations: int, rng: np.random.Generator) -> list[np.ndarray]:
    """Dehghani's NGO.m, one goshawk at a time (prey k != i, as in the paper's eq. 3)."""
    x = LB + rng.random((n, 2)) * (UB - LB)
    f = np.array([_fobj(xi) for xi in x])
    evaluated = [xi.copy() for xi in x]

    def greedy(i: int, candidate: np.ndarray) -> None:
        candidate = np.clip(candidate, LB, UB)
        evaluated.append(candidate)
        fc = _fobj(candidate)
        if fc < f[i]:
            x[i], f[i] = candidate, fc

    for t in range(1, iterations + 1):
        for i in range(n):
            k = int(rng.integers(0, n - 1, size=1)[0])
            k += k >= i
            big_i = int(rng.integers(1, 3, size=1)[0])
            r = rng.random((1, 2))[0]
            if f[k] < f[i]:
                greedy(i, x[i] + r * (x[k] - big_i * x[i]))  # eq. 4, prey better
            else:
                greedy(i, x[i] + r * (x[i] - x[k]))
            radius = 0.02 * (1 - t / iterations)  # eq. 6
            greedy(i, x[i] + (-radius + 2 * radius * rng.random((1, 2))[0]) * x[i])  # eq. 7
    return evaluated


def _asked(opt: GWO | SequentialNGO) -> list[np.ndarray]:
    out = []
    while opt.stop() is None:
        x = opt.ask()
        out.extend(x)
        opt.tell(x, [_fobj(xi) for xi in x])
    return out


def test_gwo_matches_published_loop_in_problem_coordinates() -> None:
    ours = _asked(GWO(np.c_[LB, UB], population=6, budget=60, rng=np.random.default_rng(5)))
    ref = np.concatenate(_reference_gwo(6, 60, np.random.default_rng(5)))
    assert_allclose(np.array(ours), ref, rtol=1e-9, atol=1e-12)


def test_sequential_ngo_matches_published_loop_in_problem_coordinates() -> None:
    opt = SequentialNGO(np.c_[LB, UB], population=5, budget=45, rng=np.random.default_rng(9))
    assert opt.n_iterations == 4
    ref = _reference_ngo(5, 4, np.random.default_rng(9))
    assert_allclose(np.array(_asked(opt)), np.array(ref), rtol=1e-9, atol=1e-12)


def test_batch_ngo_spends_two_evaluations_per_goshawk_per_iteration() -> None:
    opt = NGO(np.c_[LB, UB], population=20, budget=600, rng=np.random.default_rng(0))
    sizes = []
    while opt.stop() is None:
        x = opt.ask()
        sizes.append(len(x))
        opt.tell(x, [_fobj(xi) for xi in x])
    assert sizes == [20] * 30 and opt.n_iterations == 15
    assert opt.iterations == 1 + 15  # the start, 14 full iterations and a final half one
