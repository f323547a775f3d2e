"""Each update rule on a small hand-computed 2-D case."""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_allclose, assert_array_equal

from tgpso.optim import (
    chase_radius,
    clamp_velocity,
    greedy_accept,
    gwo_step,
    latin_hypercube,
    ngo_attack,
    ngo_chase,
    pso_move,
    pso_velocity,
    stagnated,
    tgpso_coefficients,
    update_leaders,
    worst_particles,
)


def test_pso_velocity_eq7() -> None:
    v = pso_velocity(
        np.array([[0.1, -0.2]]),
        np.array([[0.5, 0.5]]),
        np.array([[0.7, 0.4]]),
        np.array([0.2, 0.9]),
        w=0.5, c1=2.0, c2=1.0,
        r1=np.array([[0.5, 0.25]]),
        r2=np.array([[1.0, 0.5]]),
    )
    # 0.5*0.1 + 2*0.5*0.2 + 1*1*(-0.3) = -0.05 ;  0.5*-0.2 + 2*0.25*-0.1 + 1*0.5*0.4 = 0.05
    assert_allclose(v, [[-0.05, 0.05]], atol=1e-15)


def test_velocity_clamp_and_absorbing_walls() -> None:
    assert_array_equal(clamp_velocity(np.array([0.5, -0.3, 0.1]), 0.2), [0.2, -0.2, 0.1])
    x, v = pso_move(np.array([[0.9, 0.1]]), np.array([[0.2, -0.05]]))
    assert_allclose(x, [[1.0, 0.05]])
    assert_allclose(v, [[0.0, -0.05]])
    x, v = pso_move(np.array([[0.1, 0.5]]), np.array([[-0.3, 0.0]]))
    assert_allclose(x, [[0.0, 0.5]])
    assert_allclose(v, [[0.0, 0.0]])


def test_tgpso_schedules_eq10_11() -> None:
    assert_allclose(tgpso_coefficients(0.0), (0.9, 2.5, 0.5))
    assert_allclose(tgpso_coefficients(1.0), (0.4, 0.5, 2.5))
    assert_allclose(tgpso_coefficients(0.5), (0.65, 1.5, 1.5))
    assert_allclose(tgpso_coefficients(0.25), (0.775, 2.0, 1.0))


def test_stagnation_test_eq12() -> None:
    assert stagnated([10.0, 9.0, 9.0, 9.0], n_stag=2, eps=1e-6)
    assert not stagnated([10.0, 9.0, 8.5], n_stag=2, eps=1e-6)
    assert not stagnated([9.0, 9.0], n_stag=2, eps=1e-6)  # not enough history yet
    assert stagnated([9.0, 8.99], n_stag=1, eps=0.1)
    assert not stagnated([np.inf, np.inf, np.inf], n_stag=2, eps=1e-6)


def test_worst_thirty_percent() -> None:
    pbest = np.array([1.0, 5.0, 3.0, np.inf, 2.0])
    assert_array_equal(worst_particles(pbest, 0.3), [1, 3])  # round(1.5) -> 2 particles
    assert len(worst_particles(np.zeros(20), 0.3)) == 6
    assert len(worst_particles(np.zeros(2), 0.3)) == 1


def test_gwo_step_eq3_3_to_3_7() -> None:
    x = np.array([[0.2, 0.4]])
    leaders = np.array([[0.5, 0.5], [0.6, 0.3], [0.4, 0.8]])
    r1 = np.full((3, 1, 2), 0.75)  # A = 2 a r1 - a = 0.5 with a = 1
    r2 = np.full((3, 1, 2), 0.5)  # C = 1 ...
    r2[0] = 1.0  # ... except C = 2 for alpha
    # alpha: D = |2*0.5 - x| = (0.8, 0.6) -> X1 = 0.5 - 0.5 D = (0.1, 0.2)
    # beta:  D = (0.4, 0.1) -> X2 = (0.4, 0.25);  delta: D = (0.2, 0.4) -> X3 = (0.3, 0.6)
    new = gwo_step(x, leaders, 1.0, r1, r2)
    assert_allclose(new, [[0.8 / 3, 1.05 / 3]])


def test_gwo_leaders_are_best_three_so_far() -> None:
    leaders = np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    lx, lf = update_leaders(leaders, np.array([1.0, 2.0, 3.0]),
                            np.array([[9.0, 9.0], [0.0, 0.0]]), np.array([2.5, 0.5]))
    assert_array_equal(lf, [0.5, 1.0, 2.0])
    assert_array_equal(lx, [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])  # old alpha demoted to beta
    lx, lf = update_leaders(np.zeros((0, 2)), np.zeros(0), np.array([[1.0, 0], [2.0, 0]]),
                            np.array([4.0, 3.0]))
    assert_array_equal(lf, [3.0, 4.0])


def test_ngo_phase1_attack_eq4() -> None:
    x, r = np.array([[0.5, 0.5]]), np.array([[0.5, 0.25]])
    prey = np.array([[0.8, 0.2]])
    better = ngo_attack(x, np.array([3.0]), prey, np.array([1.0]), r, np.array([2]))
    assert_allclose(better, [[0.4, 0.3]])  # x + r (P - 2 x)
    worse = ngo_attack(x, np.array([3.0]), prey, np.array([5.0]), r, np.array([2]))
    assert_allclose(worse, [[0.35, 0.575]])  # x + r (x - P)


def test_ngo_phase2_chase_eq6_7() -> None:
    assert chase_radius(1, 4) == 0.015
    assert chase_radius(4, 4) == 0.0
    new = ngo_chase(np.array([[0.5, -2.0]]), np.array([[1.0, 0.25]]), 0.02)
    assert_allclose(new, [[0.51, -1.98]])


def test_greedy_acceptance() -> None:
    x, f = greedy_accept(np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([1.0, 1.0]),
                         np.array([[0.5, 0.5], [2.0, 2.0]]), np.array([0.5, 1.0]))
    assert_array_equal(x, [[0.5, 0.5], [1.0, 1.0]])  # a tie keeps the old position
    assert_array_equal(f, [0.5, 1.0])


def test_latin_hypercube_eq9_one_point_per_stratum() -> None:
    rng = np.random.default_rng(3)
    u = latin_hypercube(7, 2, rng)
    assert u.shape == (7, 2)
    for j in range(2):
        assert sorted(np.floor(u[:, j] * 7).astype(int)) == list(range(7))
    assert not np.array_equal(u, latin_hypercube(7, 2, rng))  # the generator advanced
