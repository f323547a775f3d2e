"""Random search, the floor every optimizer must beat: each generation is an independent Latin
hypercube sample of ``population`` points over the whole box (paper eq. 9), no learning.

With ``categories=n`` the last axis is categorical: the Latin hypercube's strata of that axis
are mapped to its ``n`` levels, so each generation draws the levels evenly (uniform at random
when the population is not a multiple of ``n``)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from tgpso.optim.base import Optimizer, category_levels, check_categories
from tgpso.optim.space import Box, FloatArray, latin_hypercube


class RandomSearch(Optimizer):
    """Latin-hypercube random search in batches of ``population``."""

    name = "random"
    takes_categorical = True

    def __init__(self, bounds: ArrayLike | Box, *, population: int = 20, budget: int = 600,
                 rng: np.random.Generator, categories: int = 0) -> None:
        super().__init__(bounds, population=population, budget=budget, rng=rng)
        self.categories = check_categories(f"{self.name} optimizer", categories, self.dim)

    def _propose(self) -> FloatArray:
        u = latin_hypercube(self.population, self.dim, self.rng)
        if self.categories:
            u[:, -1] = category_levels(u[:, -1], self.categories)
        return u

    def _observe(self, u: FloatArray, f: FloatArray) -> bool:
        return True

    def _get_state(self) -> dict[str, Any]:
        return {}

    def _set_state(self, state: dict[str, Any]) -> None:
        return None
