"""Terrain class from mean stance sinkage (paper section 2.2.4, SPEC section 4).

delta < sand_m -> rock; sand_m <= delta < clay_m -> sand; delta >= clay_m -> clay: a
``TerrainClass``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum


class TerrainClass(str, Enum):
    """The paper's three terrain classes, in order of increasing sinkage.

    A member is its string (``TerrainClass.ROCK == "rock"``, same hash, ``str()`` and
    f-strings give ``"rock"``, JSON writes ``"rock"``), so a class read from a file, a preset or
    a results record compares equal to it and every record keeps its plain strings."""

    ROCK = "rock"
    SAND = "sand"
    CLAY = "clay"

    def __str__(self) -> str:
        return self.value

    def __format__(self, format_spec: str) -> str:
        return self.value.__format__(format_spec)


TERRAIN_CLASSES: tuple[TerrainClass, ...] = tuple(TerrainClass)
"""The classes in order of increasing sinkage (the same as iterating ``TerrainClass``)."""


@dataclass(frozen=True)
class Thresholds:
    """Sinkage thresholds (m) between rock/sand and sand/clay, and where they came from."""

    sand_m: float
    """Sinkage (m) from which a terrain is sand."""
    clay_m: float
    """Sinkage (m) from which a terrain is clay."""
    source: str
    """Provenance recorded with every classification (e.g. "paper, read as metres")."""

    def __post_init__(self) -> None:
        for name in ("sand_m", "clay_m"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise ValueError(f"thresholds: {name} must be a positive number, got {value!r}")
        if not self.sand_m < self.clay_m:
            raise ValueError(f"thresholds: need sand_m < clay_m, got {self.sand_m:g} and "
                             f"{self.clay_m:g}")
        if not self.source:
            raise ValueError("thresholds: source must name where the values came from")


PAPER_THRESHOLDS = Thresholds(0.05, 0.1, "paper section 2.2.4: 0.05 / 0.1 read as metres")
"""Unreachable with the Table 1 stiffnesses (everything classifies as rock): SPEC section 4."""
PAPER_THRESHOLDS_MM = Thresholds(
    0.05e-3, 0.1e-3, "paper section 2.2.4: 0.05 / 0.1 read as millimetres"
)
"""Nearly separates the Table 1 terrains (SPEC section 4)."""


def classify(sinkage_m: float, thresholds: Thresholds) -> TerrainClass:
    """The class of a mean stance sinkage delta (m); negative counts as rock."""
    if not math.isfinite(sinkage_m):
        raise ValueError(f"classify: sinkage must be a finite number, got {sinkage_m!r}")
    if sinkage_m < thresholds.sand_m:
        return TerrainClass.ROCK
    if sinkage_m < thresholds.clay_m:
        return TerrainClass.SAND
    return TerrainClass.CLAY
