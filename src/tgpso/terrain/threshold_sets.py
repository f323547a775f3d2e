"""The named threshold sets: one registry, each name saying what it classifies and on which
references it was calibrated.

Two different quantities are classified, and a set is calibrated on one of them:

- ``true-*`` sets classify the true mean stance sinkage (the one-gait task behind
  ``tgpso evaluate``, ``optimize``, ``landscape``, ...); ``tgpso calibrate`` measures them
  with the fixed gait;
- ``estimate-*`` sets classify the robot's own estimate (the adaptive controller of
  ``tgpso course``), measured with the built-in gait tables.

The second part of a name is the reference grounds: ``table1`` (the Table 1 spring-damper
rock, sand, clay), ``soil`` (rock, dry-sand, wet-loam), or ``paper-m`` / ``paper-mm`` (the
paper's 0.05 / 0.1, read as metres / millimetres: not calibrated).  The names used before
(``calibrated``, ``soil``, ``paper``, ``paper-mm`` for the true sinkage; ``table1`` and
``soil`` for the estimate) are deprecated aliases of the same sets, so ``soil`` means a
different set depending on what is classified: ``deprecated_alias`` needs to know which.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from types import MappingProxyType

from tgpso.terrain.classify import PAPER_THRESHOLDS, PAPER_THRESHOLDS_MM, Thresholds
from tgpso.terrain.estimate_thresholds import ESTIMATE_SOIL, ESTIMATE_TABLE1
from tgpso.terrain.thresholds import CALIBRATED_THRESHOLDS, SOIL_THRESHOLDS

__all__ = ["DEPRECATED_ALIASES", "THRESHOLD_SETS", "Classifies", "ThresholdSet",
           "deprecated_alias", "set_names", "threshold_set"]


class Classifies(str, Enum):
    """Which sinkage a threshold set separates the classes of."""

    TRUE_SINKAGE = "true"
    """The true mean stance sinkage below the undisturbed surface (the one-gait task)."""
    ESTIMATE = "estimate"
    """The robot's own estimate from encoders, IMU and foot forces (the course's controller)."""

    @property
    def description(self) -> str:
        """A few words for messages, e.g. "the true stance sinkage"."""
        return {"true": "the true stance sinkage",
                "estimate": "the robot's own sinkage estimate"}[self.value]


@dataclass(frozen=True)
class ThresholdSet:
    """One named set of thresholds: what it classifies, its references and its values."""

    name: str
    classifies: Classifies
    references: str
    """The reference grounds it was calibrated on, rock / sand / clay in order (or where the
    values come from when they are not calibrated)."""
    thresholds: Thresholds
    """The values (m) and their source, the text every classification records."""

    def __post_init__(self) -> None:
        if not self.name.startswith(f"{self.classifies.value}-"):
            raise ValueError(f"threshold set {self.name!r}: the name must start with "
                             f"{self.classifies.value}- (what it classifies)")


THRESHOLD_SETS: Mapping[str, ThresholdSet] = MappingProxyType({s.name: s for s in (
    ThresholdSet("true-table1", Classifies.TRUE_SINKAGE, "rock, sand, clay (Table 1)",
                 CALIBRATED_THRESHOLDS),
    ThresholdSet("true-soil", Classifies.TRUE_SINKAGE, "rock, dry-sand, wet-loam",
                 SOIL_THRESHOLDS),
    ThresholdSet("true-paper-m", Classifies.TRUE_SINKAGE,
                 "not calibrated: the paper's 0.05 / 0.1 read as metres", PAPER_THRESHOLDS),
    ThresholdSet("true-paper-mm", Classifies.TRUE_SINKAGE,
                 "not calibrated: the paper's 0.05 / 0.1 read as millimetres",
                 PAPER_THRESHOLDS_MM),
    ThresholdSet("estimate-table1", Classifies.ESTIMATE, "rock, sand, clay (Table 1)",
                 ESTIMATE_TABLE1),
    ThresholdSet("estimate-soil", Classifies.ESTIMATE, "rock, dry-sand, wet-loam",
                 ESTIMATE_SOIL),
)})
"""Every named set, by name."""

DEPRECATED_ALIASES: Mapping[Classifies, Mapping[str, str]] = MappingProxyType({
    Classifies.TRUE_SINKAGE: MappingProxyType({
        "calibrated": "true-table1", "soil": "true-soil", "paper": "true-paper-m",
        "paper-mm": "true-paper-mm"}),
    Classifies.ESTIMATE: MappingProxyType({"table1": "estimate-table1",
                                           "soil": "estimate-soil"}),
})
"""The names used before (``tgpso evaluate & co`` and ``tgpso course`` respectively) -> the
registry's; results files and commands that recorded them still mean the same values."""


def set_names(classifies: Classifies) -> tuple[str, ...]:
    """The registry's names of the sets that classify ``classifies``, in registry order."""
    return tuple(n for n, s in THRESHOLD_SETS.items() if s.classifies is classifies)


def deprecated_alias(name: str, classifies: Classifies) -> str | None:
    """The registry name that the old ``name`` stands for where ``classifies`` is classified,
    or None if ``name`` is not an old name there."""
    return DEPRECATED_ALIASES[classifies].get(name)


def threshold_set(name: str, classifies: Classifies, also: tuple[str, ...] = ()
                  ) -> ThresholdSet:
    """The set called ``name`` (a registry name or an old alias) for a use that classifies
    ``classifies``; ValueError (one line, naming the sets that fit, after ``also``: other
    words the caller accepts) if there is none or it classifies the other quantity."""
    fits = ", ".join((*also, *set_names(classifies)))
    found = THRESHOLD_SETS.get(deprecated_alias(name, classifies) or name)
    if found is None:  # an old name of the other kind still deserves the precise message
        other = next(k for k in Classifies if k is not classifies)
        found = THRESHOLD_SETS.get(deprecated_alias(name, other) or "")
        if found is None:
            raise ValueError(f"{name!r} is not one of {fits}")
    if found.classifies is not classifies:
        raise ValueError(f"{name} classifies {found.classifies.description}, here "
                         f"{classifies.description} is classified: use {fits}")
    return found
