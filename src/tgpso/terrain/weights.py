"""Reward weights (lambda_speed, lambda_stability, lambda_efficiency) by terrain class.

Values from the paper's section 2.2.4 (SPEC section 5): the primary objective weighs 0.5.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from tgpso.terrain.classify import TerrainClass

_SUM_TOL = 1e-9


@dataclass(frozen=True)
class ObjectiveWeights:
    """Weights of the speed, stability and efficiency objectives; non-negative, sum 1."""

    speed: float
    stability: float
    efficiency: float

    def __post_init__(self) -> None:
        values = self.as_tuple()
        if not all(math.isfinite(v) and v >= 0 for v in values):
            raise ValueError(f"weights: must be finite and non-negative, got {values}")
        if abs(sum(values) - 1.0) > _SUM_TOL:
            raise ValueError(f"weights: must sum to 1, got {values} (sum {sum(values):g})")

    def as_tuple(self) -> tuple[float, float, float]:
        """(speed, stability, efficiency)."""
        return (self.speed, self.stability, self.efficiency)


TERRAIN_WEIGHTS: Mapping[str, ObjectiveWeights] = MappingProxyType({
    TerrainClass.ROCK: ObjectiveWeights(speed=0.2, stability=0.5, efficiency=0.3),
    TerrainClass.SAND: ObjectiveWeights(speed=0.5, stability=0.2, efficiency=0.3),
    TerrainClass.CLAY: ObjectiveWeights(speed=0.3, stability=0.2, efficiency=0.5),
})
"""Read-only mapping terrain class -> weights."""


def weights_for(terrain_class: str) -> ObjectiveWeights:
    """The weights of a terrain class (a ``TerrainClass`` or its string)."""
    try:
        return TERRAIN_WEIGHTS[terrain_class]
    except KeyError:
        allowed = ", ".join(TERRAIN_WEIGHTS)
        raise ValueError(f"weights: unknown terrain class {terrain_class!r} "
                         f"(allowed: {allowed})") from None
