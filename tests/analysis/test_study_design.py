"""The study the report analyses: baselines as published, every method at the same budget."""

from __future__ import annotations

from tgpso.analysis.paper import PAPER_TABLE3, display_name
from tgpso.analysis.statistics.stats import family_of
from tgpso.experiments.config import algorithm_names
from tgpso.experiments.reproduce import FULL, PAPER_ALGORITHMS, QUICK, STUDY_ALGORITHMS


def test_the_paper_comparison_uses_the_published_ngo_loop() -> None:
    assert "ngo-sequential" in PAPER_ALGORITHMS and "ngo" not in STUDY_ALGORITHMS
    assert {a for _, a in PAPER_TABLE3} == set(PAPER_ALGORITHMS)  # paper cells = published
    assert display_name("ngo-sequential") == "NGO"
    assert "variant" in display_name("ngo")  # the batch loop only ever appears labelled


def test_study_has_every_method_and_the_ablation() -> None:
    assert set(STUDY_ALGORITHMS) == {"fixed", "pso", "gwo", "ngo-sequential", "tgpso", "cma",
                                     "tpe", "random", "tgpso-noreseed"}
    assert set(STUDY_ALGORITHMS) <= set(algorithm_names())
    assert FULL.algorithms == QUICK.algorithms == STUDY_ALGORITHMS
    assert (FULL.population, FULL.iterations, FULL.seeds) == (20, 30, 10)
    assert [family_of(a) for a in ("fixed", "cma", "tgpso-noreseed")] == [
        "fixed", "optimizers", "ablation"]
    # quick: a re-seed after iteration 5 (N_stag = 5) must still be evaluated
    assert QUICK.iterations > 6
