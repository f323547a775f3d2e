"""Random search, the floor every optimizer must beat: each generation is an independent Latin
hypercube sample of ``population`` points over the whole box (paper eq. 9), no learning."""

from __future__ import annotations

from typing import Any

from tgpso.optim.base import Optimizer
from tgpso.optim.space import FloatArray, latin_hypercube


class RandomSearch(Optimizer):
    """Latin-hypercube random search in batches of ``population``."""

    name = "random"

    def _propose(self) -> FloatArray:
        return latin_hypercube(self.population, self.dim, self.rng)

    def _observe(self, u: FloatArray, f: FloatArray) -> bool:
        return True

    def _get_state(self) -> dict[str, Any]:
        return {}

    def _set_state(self, state: dict[str, Any]) -> None:
        return None
