"""The landscape's polish on a synthetic reward (no simulation): starts, simplex, exact budget."""

from __future__ import annotations

import numpy as np

from tgpso.gait.params import BOUNDS
from tgpso.landscape.maxima import local_maxima
from tgpso.landscape.polish import choose_starts, initial_simplex, polish_from

AXES = tuple(np.linspace(lo, hi, n) for (lo, hi), n in zip(BOUNDS, (4, 3, 4), strict=True))
PEAK = np.array([0.21, 0.13, 1.3])


def reward(gait: tuple[float, float, float]) -> float:
    scale = np.array([0.3, 0.2, 1.5])
    return float(1.0 - np.sum(((np.asarray(gait) - PEAK) / scale) ** 2))


def grid_rewards() -> np.ndarray:
    mesh = np.meshgrid(*AXES, indexing="ij")
    return np.vectorize(lambda a, b, c: reward((a, b, c)))(*mesh)


def test_starts_prefer_distinct_maxima_then_the_best_points() -> None:
    rewards = np.zeros((3, 1, 3))
    rewards[0, 0, 0], rewards[2, 0, 2], rewards[2, 0, 1] = 0.5, 0.9, 0.8
    failed = np.zeros_like(rewards, dtype=bool)
    maxima = local_maxima(rewards, failed)
    assert choose_starts(rewards, failed, maxima, 2) == [(2, 0, 2), (0, 0, 0)]
    assert choose_starts(rewards, failed, maxima, 3) == [(2, 0, 2), (0, 0, 0), (2, 0, 1)]
    failed[2, 0, 1] = True
    assert (2, 0, 1) not in choose_starts(rewards, failed, maxima, 9)


def test_the_initial_simplex_steps_to_the_better_grid_neighbour() -> None:
    rewards = grid_rewards()
    simplex = initial_simplex((3, 0, 1), AXES, rewards)
    assert simplex.shape == (4, 3)
    assert simplex[1][0] == AXES[0][2]  # the upper edge: inward
    assert simplex[2][1] == AXES[1][1]  # the lower edge: upward
    better = 2 if rewards[3, 0, 2] > rewards[3, 0, 0] else 0
    assert simplex[3][2] == AXES[2][better]


def test_the_polish_climbs_and_spends_exactly_its_budget() -> None:
    rewards = grid_rewards()
    start = tuple(int(i) for i in np.unravel_index(int(np.argmax(rewards)), rewards.shape))
    mesh = np.meshgrid(*AXES, indexing="ij")
    known = {(float(a), float(b), float(c)): float(r) for a, b, c, r in
             zip(*(m.ravel() for m in mesh), rewards.ravel(), strict=True)}
    simulated: list[tuple[float, float, float]] = []

    def simulate(gait: tuple[float, float, float], number: int) -> float:
        assert number == 0 and gait not in simulated
        assert all(lo <= v <= hi for v, (lo, hi) in zip(gait, BOUNDS, strict=True))
        simulated.append(gait)
        return reward(gait)

    result = polish_from(0, start, AXES, rewards, known, 12, simulate)
    assert result.evaluations == len(simulated) == 12
    assert result.stop == "budget of 12 evaluations spent"
    assert result.best_reward > result.start_reward == rewards[start]
    assert result.best_reward == max(reward(g) for g in simulated)
    again = polish_from(0, start, AXES, rewards, known, 12, simulate)  # all known now...
    assert again.best_reward >= result.best_reward  # ...so its first 12 steps were free
    assert len(simulated) == 12 + again.evaluations
