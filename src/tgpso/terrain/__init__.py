"""Terrain: mean stance sinkage -> terrain class -> reward weights; threshold calibration and
the registry of named threshold sets (``threshold_sets``)."""

from tgpso.terrain.classify import (
    PAPER_THRESHOLDS,
    PAPER_THRESHOLDS_MM,
    TERRAIN_CLASSES,
    TerrainClass,
    Thresholds,
    classify,
)
from tgpso.terrain.threshold_sets import (
    THRESHOLD_SETS,
    Classifies,
    ThresholdSet,
    threshold_set,
)
from tgpso.terrain.thresholds import (
    CALIBRATED_THRESHOLDS,
    MEASURED_REFERENCE_SINKAGE_M,
    read_thresholds,
    thresholds_from_reference,
    write_thresholds,
)
from tgpso.terrain.weights import TERRAIN_WEIGHTS, ObjectiveWeights, weights_for

__all__ = [
    "CALIBRATED_THRESHOLDS",
    "MEASURED_REFERENCE_SINKAGE_M",
    "PAPER_THRESHOLDS",
    "PAPER_THRESHOLDS_MM",
    "TERRAIN_CLASSES",
    "TERRAIN_WEIGHTS",
    "THRESHOLD_SETS",
    "Classifies",
    "ObjectiveWeights",
    "TerrainClass",
    "ThresholdSet",
    "Thresholds",
    "classify",
    "read_thresholds",
    "threshold_set",
    "thresholds_from_reference",
    "weights_for",
    "write_thresholds",
]
