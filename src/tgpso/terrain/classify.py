"""Terrain class from mean stance sinkage (paper section 2.2.4, SPEC section 4).

delta < sand_m -> rock; sand_m <= delta < clay_m -> sand; delta >= clay_m -> clay.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

TERRAIN_CLASSES = ("rock", "sand", "clay")
"""In order of increasing sinkage."""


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


def classify(sinkage_m: float, thresholds: Thresholds) -> str:
    """"rock", "sand" or "clay" for a mean stance sinkage delta (m); negative counts as rock."""
    if not math.isfinite(sinkage_m):
        raise ValueError(f"classify: sinkage must be a finite number, got {sinkage_m!r}")
    if sinkage_m < thresholds.sand_m:
        return "rock"
    if sinkage_m < thresholds.clay_m:
        return "sand"
    return "clay"
