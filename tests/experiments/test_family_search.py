"""The gait family as a decision: parsing the families, the boxes, the split of the budget,
the categorical decoding, the row columns and what a configuration records (no simulation)."""

from __future__ import annotations

import numpy as np
import pytest

from tgpso.experiments.config import RunConfig
from tgpso.experiments.family_search import (
    CATEGORICAL,
    PER_FAMILY_SPLIT,
    FamilySplit,
    categorical_bounds,
    check_known,
    decode_categorical,
    family_bounds,
    parse_families,
    split_budgets,
)
from tgpso.experiments.records import ROW_COLUMNS, RUN_COLUMNS, row_columns
from tgpso.gait.families import FAMILY_NAMES, RIPPLE, TETRAPOD, TRIPOD, WAVE
from tgpso.gait.params import BOUNDS
from tgpso.ground import resolve_terrain
from tgpso.optim import make_optimizer
from tgpso.tasks import record_columns

ROCK = resolve_terrain("rock")


def test_families_parse_from_a_name_a_list_or_all() -> None:
    assert parse_families("tripod") == ("tripod",)
    assert parse_families(" ripple, wave ") == ("ripple", "wave")
    assert parse_families("all") == FAMILY_NAMES
    for bad, words in (("trot", "unknown 'trot'"), ("wave,wave", "twice"), (",", "give")):
        with pytest.raises(ValueError, match=words):
            parse_families(bad)


def test_a_familys_box_is_its_declared_parameters() -> None:
    assert np.array_equal(family_bounds(TRIPOD), np.array(BOUNDS))  # the box of before
    ripple = family_bounds(RIPPLE)
    assert ripple.shape == (4, 2) and tuple(ripple[3]) == RIPPLE.duty_factor_bounds
    box = categorical_bounds((TRIPOD, RIPPLE, WAVE))
    assert box.shape == (5, 2) and tuple(box[-1]) == (0.0, 2.0)


def test_the_budget_splits_evenly_with_the_remainder_to_the_first_families() -> None:
    assert split_budgets(120, 4) == (30, 30, 30, 30)
    assert split_budgets(122, 4) == (31, 31, 30, 30)
    assert sum(split_budgets(601, 3)) == 601


def test_a_categorical_point_decodes_to_its_familys_own_parameters() -> None:
    families = (TRIPOD, RIPPLE, WAVE)
    assert decode_categorical(families, [0.1, 0.05, 1.0, 0.7, 1.0000000000000002]) == (
        "ripple", (0.1, 0.05, 1.0, 0.7))
    assert decode_categorical(families, [0.1, 0.05, 1.0, 0.7, 1.9999999999]) == (
        "wave", (0.1, 0.05, 1.0))  # the duty factor is not the wave's: an inert axis


def test_rows_follow_the_families_a_run_searches() -> None:
    assert row_columns((TRIPOD,)) == ROW_COLUMNS  # a tripod run's rows are those of before
    assert row_columns((RIPPLE,)) == RUN_COLUMNS + record_columns(RIPPLE)
    both = row_columns((TRIPOD, TETRAPOD, RIPPLE, WAVE))
    assert both == RUN_COLUMNS + record_columns(RIPPLE)  # the union is the ripple's here
    three = row_columns((TRIPOD, WAVE))
    assert three == RUN_COLUMNS + record_columns(WAVE) and "gait_duty_factor" not in three


def test_a_config_says_how_several_families_are_searched() -> None:
    tripod = RunConfig(terrain=ROCK, algorithm="tgpso", seed=0)
    assert "gait_families" not in tripod.to_dict() and tripod.family_search is None
    ripple = RunConfig(terrain=ROCK, algorithm="tgpso", seed=0, families=("ripple",))
    assert ripple.to_dict()["gait_families"] == ["ripple"] and ripple.family_search is None
    for algorithm, how in (("random", CATEGORICAL), ("tpe", CATEGORICAL),
                           ("tgpso", PER_FAMILY_SPLIT), ("gwo", PER_FAMILY_SPLIT)):
        config = RunConfig(terrain=ROCK, algorithm=algorithm, seed=0, budget=122,
                           families=FAMILY_NAMES)
        assert config.family_search == config.to_dict()["family_search"] == how
    split = RunConfig(terrain=ROCK, algorithm="pso", seed=0, budget=122, families=FAMILY_NAMES)
    assert split.to_dict()["family_budgets"] == [31, 31, 30, 30]


def test_a_config_refuses_what_cannot_run() -> None:
    with pytest.raises(ValueError, match="fixed gait is the paper's tripod"):
        RunConfig(terrain=ROCK, algorithm="fixed", seed=0, families=("wave",))
    with pytest.raises(ValueError, match="gives 15 evaluations each, below the population"):
        RunConfig(terrain=ROCK, algorithm="pso", seed=0, budget=60, families=FAMILY_NAMES)
    with pytest.raises(ValueError, match="unknown 'trot'"):
        RunConfig(terrain=ROCK, algorithm="pso", seed=0, families=("trot",))
    RunConfig(terrain=ROCK, algorithm="random", seed=0, budget=60, families=FAMILY_NAMES)


def test_an_unknown_recorded_family_is_one_line() -> None:
    assert check_known(("tripod", "wave"), "here") == ("tripod", "wave")
    with pytest.raises(ValueError, match=r"^here: gait family 'trot' is not one") as err:
        check_known(("tripod", "trot"), "here")
    assert "\n" not in str(err.value)


def test_a_split_runs_each_family_at_its_share_and_resumes() -> None:
    def make(seed: int) -> FamilySplit:
        children = np.random.SeedSequence(seed).spawn(2)
        return FamilySplit((TRIPOD, RIPPLE), (7, 6), lambda k, f, b: make_optimizer(
            "pso", family_bounds(f), population=3, budget=b,
            rng=np.random.default_rng(children[k])))

    def loss(x: np.ndarray) -> np.ndarray:
        return np.sum(x, axis=1)

    whole, seen = make(0), []
    while whole.stop() is None:
        family = whole.current_family
        x = whole.ask()
        assert x.shape[1] == len(family.parameter_names)
        seen.append((family.name, x))
        whole.tell(x, loss(x))
    assert [n for n, _ in seen].count("tripod") == 3 and [n for n, _ in seen][-1] == "ripple"
    assert sum(len(x) for _, x in seen) == 13 and "2 families" in str(whole.stop())
    assert whole.history_evaluation == sorted(whole.history_evaluation, reverse=True)
    part = make(0)
    for _, x in seen[:4]:
        part.ask()
        part.tell(x, loss(x))
    again = make(5)
    again.load_state_dict(part.state_dict())
    assert again.current_family.name == seen[4][0]
    assert np.array_equal(again.ask(), seen[4][1])
