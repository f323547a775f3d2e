"""Particle swarm optimisation: the update rule (paper eq. 7-8) and standard PSO.

Swarms run in the unit cube.  PSO is invariant to per-axis affine maps (random factors are drawn
per dimension, the velocity clamp is a fraction of each axis' range), so this equals running it
in the caller's coordinates.

Bounds handling (PSO and TGPSO alike): absorbing walls.  A coordinate that leaves [0, 1] after
the move is put on the wall and that velocity component is set to zero, so every candidate is
feasible and no evaluation is spent outside the box.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from tgpso.optim import serialize as ser
from tgpso.optim.base import Optimizer, check_real
from tgpso.optim.space import Box, FloatArray, n_generations, uniform

CLERC_KENNEDY_W = 0.7298
"""Constriction coefficient chi (Clerc & Kennedy 2002, phi = 4.1), used as the inertia weight."""
CLERC_KENNEDY_C = 1.49618
"""chi * phi / 2 = 0.7298 * 2.05: the acceleration coefficients c1 = c2 (Eberhart & Shi 2000)."""


def pso_velocity(
    v: FloatArray,
    x: FloatArray,
    pbest: FloatArray,
    gbest: FloatArray,
    *,
    w: float,
    c1: float,
    c2: float,
    r1: FloatArray,
    r2: FloatArray,
) -> FloatArray:
    """Velocity update, paper eq. 7 (Kennedy & Eberhart 1995; inertia w of Shi & Eberhart 1998).

    ``v' = w v + c1 r1 (pbest - x) + c2 r2 (gbest - x)``, elementwise per particle and
    dimension, with ``r1, r2 ~ U(0, 1)`` drawn independently for each entry.
    """
    return w * v + c1 * r1 * (pbest - x) + c2 * r2 * (gbest - x)


def clamp_velocity(v: FloatArray, v_max: float) -> FloatArray:
    """``|v_j| <= v_max`` per component (v_max is a fraction of the box width)."""
    return np.clip(v, -v_max, v_max)


def pso_move(x: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Position update, paper eq. 8 ``x' = x + v``, with absorbing walls at 0 and 1.

    Returns the new positions (inside [0, 1]) and the velocities with the components that hit a
    wall set to zero.
    """
    moved = x + v
    outside = (moved < 0.0) | (moved > 1.0)
    return np.clip(moved, 0.0, 1.0), np.where(outside, 0.0, v)


class SwarmOptimizer(Optimizer):
    """Global-best swarm: synchronous update of every particle once per generation.

    Generation 0 evaluates the initial positions (velocities zero, Engelbrecht 2012); each later
    generation applies eq. 7-8 with coefficients from ``_coefficients(progress)``, where
    ``progress`` runs linearly from 0 (first update) to 1 (last update that fits the budget).
    """

    def __init__(
        self,
        bounds: ArrayLike | Box,
        *,
        population: int = 20,
        budget: int = 600,
        rng: np.random.Generator,
        v_max: float = 1.0,
    ) -> None:
        super().__init__(bounds, population=population, budget=budget, rng=rng)
        self.v_max = check_real(f"{self.name} optimizer: v_max", v_max, 1e-12, math.inf)
        self._generation = 0
        self._x: FloatArray | None = None
        self._v: FloatArray | None = None
        self._pbest_x: FloatArray | None = None
        self._pbest_f: FloatArray | None = None

    @property
    def n_updates(self) -> int:
        """Swarm updates that fit the budget (generations after the initial one)."""
        return n_generations(self.budget, self.population) - 1

    def progress(self, generation: int) -> float:
        """Schedule position of update ``generation`` (1-based): 0 at the first, 1 at the last."""
        return 0.0 if self.n_updates <= 1 else (generation - 1) / (self.n_updates - 1)

    @abstractmethod
    def _initial_positions(self) -> FloatArray:
        """Generation 0 in the unit cube, shape (population, dim)."""

    @abstractmethod
    def _coefficients(self, progress: float) -> tuple[float, float, float]:
        """``(w, c1, c2)`` for an update at ``progress`` in [0, 1]."""

    def _adjust(self, x: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Hook after each move (TGPSO re-seeds stagnant particles here)."""
        return x, v

    def _propose(self) -> FloatArray:
        if self._generation == 0:
            x = self._initial_positions()
            v = np.zeros_like(x)
            self._pbest_x, self._pbest_f = x.copy(), np.full(len(x), np.inf)
        else:
            assert self._x is not None and self._v is not None and self._best_u is not None
            assert self._pbest_x is not None
            w, c1, c2 = self._coefficients(self.progress(self._generation))
            r1 = self.rng.random(self._x.shape)
            r2 = self.rng.random(self._x.shape)
            v = pso_velocity(
                self._v, self._x, self._pbest_x, self._best_u, w=w, c1=c1, c2=c2, r1=r1, r2=r2
            )
            x, v = pso_move(self._x, clamp_velocity(v, self.v_max))
            x, v = self._adjust(x, v)
        self._x, self._v = x, v
        self._generation += 1
        return x

    def _observe(self, u: FloatArray, f: FloatArray) -> bool:
        assert self._pbest_x is not None and self._pbest_f is not None
        k = len(f)  # the last generation may be partial: only its first k particles were run
        better = f < self._pbest_f[:k]
        self._pbest_x[:k][better] = u[better]
        self._pbest_f[:k][better] = f[better]
        return True

    def _get_state(self) -> dict[str, Any]:
        return {
            "generation": self._generation,
            "x": ser.encode_optional(self._x),
            "v": ser.encode_optional(self._v),
            "pbest_x": ser.encode_optional(self._pbest_x),
            "pbest_f": ser.encode_optional(self._pbest_f),
        }

    def _set_state(self, state: dict[str, Any]) -> None:
        self._generation = int(state["generation"])
        self._x = ser.decode_optional(state["x"])
        self._v = ser.decode_optional(state["v"])
        self._pbest_x = ser.decode_optional(state["pbest_x"])
        self._pbest_f = ser.decode_optional(state["pbest_f"])


class PSO(SwarmOptimizer):
    """Standard global-best PSO: uniform random start, constant w and c1 = c2.

    Defaults are the Clerc-Kennedy constriction constants in inertia form, w = 0.7298 and
    c1 = c2 = 1.49618 (Clerc & Kennedy 2002, IEEE TEVC 6(1):58-73), with the velocity clamp at
    the full box width, v_max = 1.0, which Eberhart & Shi (2000, CEC) found best with
    constriction.  Positions start uniformly at random, velocities at zero.
    """

    name = "pso"

    def __init__(
        self,
        bounds: ArrayLike | Box,
        *,
        population: int = 20,
        budget: int = 600,
        rng: np.random.Generator,
        w: float = CLERC_KENNEDY_W,
        c: float = CLERC_KENNEDY_C,
        v_max: float = 1.0,
    ) -> None:
        super().__init__(bounds, population=population, budget=budget, rng=rng, v_max=v_max)
        self.w = check_real("pso optimizer: w", w, 0.0, 2.0)
        self.c = check_real("pso optimizer: c", c, 0.0, 10.0)

    def _initial_positions(self) -> FloatArray:
        return uniform(self.population, self.dim, self.rng)

    def _coefficients(self, progress: float) -> tuple[float, float, float]:
        return self.w, self.c, self.c
