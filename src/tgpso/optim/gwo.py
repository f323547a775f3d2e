"""Grey Wolf Optimizer, as published: Mirjalili, Mirjalili & Lewis (2014), Advances in
Engineering Software 69:46-61, eq. 3.3-3.7, and the authors' reference MATLAB code.

- Non-greedy: every wolf moves every iteration; only the leaders remember.
- Leaders alpha, beta, delta are the three best positions found so far (paper: "we save the
  first three best solutions obtained so far"), not the three best of the current pack.  The
  authors' MATLAB code overwrites alpha without demoting the old alpha to beta; we keep the true
  top three, which is what the text describes.
- ``a`` decreases linearly from 2 towards 0 as in the reference code: the move after
  evaluating generation ``l`` (0-based) uses ``a = 2 - 2 l / G`` with ``G`` the number of
  generations the budget allows.
- Uniform random start; positions leaving the box are clipped onto it (reference code).
- The update is not translation invariant (``C * X_p`` scales about the origin), so it is
  applied in the caller's coordinates (up to per-axis scaling, which it is invariant to), i.e.
  to ``u - origin``; pass ``frame="unit"`` to run it in the unit cube instead.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from tgpso.optim import serialize as ser
from tgpso.optim.base import Optimizer, frame_origin
from tgpso.optim.space import Box, FloatArray, n_generations, uniform


def gwo_step(
    x: FloatArray, leaders: FloatArray, a: float, r1: FloatArray, r2: FloatArray
) -> FloatArray:
    """One GWO move, eq. 3.3-3.7.

    For each leader ``p`` in (alpha, beta, delta) and each wolf and dimension:
    ``A = 2 a r1 - a``, ``C = 2 r2``, ``D = |C X_p - X|``, ``X_p' = X_p - A D``; the new position
    is ``(X_alpha' + X_beta' + X_delta') / 3``.

    Args:
        x: wolves, shape (n, d).
        leaders: alpha, beta, delta, shape (3, d).
        a: the linearly decreasing coefficient.
        r1, r2: U(0, 1) draws, shape (3, n, d), one pair per leader, wolf and dimension.
    """
    p = leaders[:, None, :]
    big_a = 2.0 * a * r1 - a
    big_c = 2.0 * r2
    dist = np.abs(big_c * p - x[None, :, :])
    return np.mean(p - big_a * dist, axis=0)


def update_leaders(
    leaders: FloatArray, leader_f: FloatArray, x: FloatArray, f: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """The best three of (current leaders + new evaluations); older entries win ties."""
    pool_x = np.concatenate([leaders, x])
    pool_f = np.concatenate([leader_f, f])
    order = np.argsort(pool_f, kind="stable")[:3]
    return pool_x[order].copy(), pool_f[order].copy()


class GWO(Optimizer):
    """Grey Wolf Optimizer (Mirjalili et al. 2014); see the module docstring."""

    name = "gwo"
    min_population = 3

    def __init__(
        self,
        bounds: ArrayLike | Box,
        *,
        population: int = 20,
        budget: int = 600,
        rng: np.random.Generator,
        frame: str = "problem",
    ) -> None:
        super().__init__(bounds, population=population, budget=budget, rng=rng)
        self._origin = frame_origin(self.name, frame, self.box)
        self.frame = frame
        self._generation = 0
        self._x: FloatArray | None = None
        self._leaders = np.zeros((0, self.dim))
        self._leader_f = np.zeros(0)

    def coefficient_a(self, generation: int) -> float:
        """``a`` for the move producing ``generation`` (>= 1), as in the reference code."""
        return 2.0 - 2.0 * (generation - 1) / n_generations(self.budget, self.population)

    def _propose(self) -> FloatArray:
        if self._generation == 0:
            x = uniform(self.population, self.dim, self.rng)
        else:
            assert self._x is not None
            shape = (3, *self._x.shape)
            r1 = self.rng.random(shape)
            r2 = self.rng.random(shape)
            o = self._origin
            a = self.coefficient_a(self._generation)
            x = np.clip(gwo_step(self._x - o, self._leaders - o, a, r1, r2) + o, 0.0, 1.0)
        self._x = x
        self._generation += 1
        return x

    def _observe(self, u: FloatArray, f: FloatArray) -> bool:
        self._leaders, self._leader_f = update_leaders(self._leaders, self._leader_f, u, f)
        return True

    def _get_state(self) -> dict[str, Any]:
        return {
            "generation": self._generation,
            "x": ser.encode_optional(self._x),
            "leaders": ser.encode_floats(self._leaders),
            "leader_f": ser.encode_floats(self._leader_f),
        }

    def _set_state(self, state: dict[str, Any]) -> None:
        self._generation = int(state["generation"])
        self._x = ser.decode_optional(state["x"])
        self._leaders = ser.decode_floats(state["leaders"]).reshape(-1, self.dim)
        self._leader_f = ser.decode_floats(state["leader_f"]).reshape(-1)
