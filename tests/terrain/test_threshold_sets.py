"""The threshold registry: names that say what they classify, old names kept per use."""

from __future__ import annotations

import pytest

from tgpso.terrain import CALIBRATED_THRESHOLDS, PAPER_THRESHOLDS, PAPER_THRESHOLDS_MM
from tgpso.terrain.estimate_thresholds import ESTIMATE_SOIL, ESTIMATE_TABLE1
from tgpso.terrain.threshold_sets import (
    DEPRECATED_ALIASES,
    THRESHOLD_SETS,
    Classifies,
    ThresholdSet,
    deprecated_alias,
    set_names,
    threshold_set,
)
from tgpso.terrain.thresholds import SOIL_THRESHOLDS

TRUE, ESTIMATE = Classifies.TRUE_SINKAGE, Classifies.ESTIMATE


def test_every_name_starts_with_what_it_classifies() -> None:
    for name, s in THRESHOLD_SETS.items():
        assert s.name == name and name.split("-")[0] == s.classifies.value
        assert s.references and s.thresholds.source
    with pytest.raises(ValueError, match="must start with estimate-"):
        ThresholdSet("soil", ESTIMATE, "rock, dry-sand, wet-loam", ESTIMATE_SOIL)


def test_the_old_names_give_the_same_values_as_before() -> None:
    """Where users typed them: ``soil`` is the true-sinkage set in evaluate & co and the
    robot-estimate set in the course."""
    before = {TRUE: {"calibrated": CALIBRATED_THRESHOLDS, "soil": SOIL_THRESHOLDS,
                     "paper": PAPER_THRESHOLDS, "paper-mm": PAPER_THRESHOLDS_MM},
              ESTIMATE: {"table1": ESTIMATE_TABLE1, "soil": ESTIMATE_SOIL}}
    assert {k: set(v) for k, v in DEPRECATED_ALIASES.items()} == {
        k: set(v) for k, v in before.items()}
    for kind, old in before.items():
        for name, values in old.items():
            new = deprecated_alias(name, kind)
            assert new is not None and new != name
            assert threshold_set(name, kind).thresholds is values
            assert threshold_set(new, kind).thresholds is values
    assert threshold_set("soil", TRUE) != threshold_set("soil", ESTIMATE)
    assert deprecated_alias("true-soil", TRUE) is None


def test_each_kind_lists_its_own_sets() -> None:
    assert set_names(TRUE) == ("true-table1", "true-soil", "true-paper-m", "true-paper-mm")
    assert set_names(ESTIMATE) == ("estimate-table1", "estimate-soil")
    assert Classifies("true") is TRUE and TRUE == "true"


@pytest.mark.parametrize(("name", "kind", "message"), [
    ("estimate-soil", TRUE, "estimate-soil classifies the robot's own sinkage estimate"),
    ("true-table1", ESTIMATE, "true-table1 classifies the true stance sinkage"),
    ("calibrated", ESTIMATE, "calibrated classifies the true stance sinkage"),
    ("table1", TRUE, "table1 classifies the robot's own sinkage estimate"),
    ("mud", TRUE, "'mud' is not one of auto, true-table1, true-soil"),
])
def test_a_set_of_the_other_kind_is_refused_naming_the_right_ones(
        name: str, kind: Classifies, message: str) -> None:
    with pytest.raises(ValueError, match=message) as err:
        threshold_set(name, kind, also=("auto",))
    assert "\n" not in str(err.value) and f"auto, {set_names(kind)[0]}" in str(err.value)
