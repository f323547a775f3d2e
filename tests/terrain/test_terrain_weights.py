"""Reward weights by terrain class."""

from __future__ import annotations

import pytest

from tgpso.terrain import TERRAIN_CLASSES, TERRAIN_WEIGHTS, ObjectiveWeights, weights_for


def test_spec_weights() -> None:
    assert weights_for("rock").as_tuple() == (0.2, 0.5, 0.3)
    assert weights_for("sand").as_tuple() == (0.5, 0.2, 0.3)
    assert weights_for("clay").as_tuple() == (0.3, 0.2, 0.5)
    assert tuple(TERRAIN_WEIGHTS) == TERRAIN_CLASSES


def test_unknown_class_names_the_allowed_ones() -> None:
    with pytest.raises(ValueError, match="rock, sand, clay"):
        weights_for("mud")


def test_table_is_read_only() -> None:
    with pytest.raises(TypeError):
        TERRAIN_WEIGHTS["mud"] = ObjectiveWeights(1.0, 0.0, 0.0)  # type: ignore[index]


@pytest.mark.parametrize("values", [(0.5, 0.5, 0.5), (1.2, -0.2, 0.0), (float("nan"), 0.5, 0.5)])
def test_weights_validated(values: tuple[float, float, float]) -> None:
    with pytest.raises(ValueError, match="weights"):
        ObjectiveWeights(*values)
