"""The report's sentences are computed: they change when the numbers change."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

from tgpso.analysis import load_comparison, table3_rows
from tgpso.analysis.paper import PAPER_TABLE2, PAPER_TABLE3
from tgpso.analysis.report.findings import (
    convergence_findings,
    gait_findings,
    indicator_findings,
    level_findings,
)


def test_paper_constants_are_consistent() -> None:
    assert len(PAPER_TABLE3) == 15
    for terrain, optimum in PAPER_TABLE2.items():
        assert PAPER_TABLE3[(terrain, "tgpso")].reward == optimum.reward
        assert PAPER_TABLE3[(terrain, "fixed")].step_length_m == 0.18


def test_gait_words_follow_the_terrains(shared_compare: Path,
                                        make_compare: Callable[..., Path]) -> None:
    comp = load_comparison(shared_compare)
    sentences = gait_findings(comp, table3_rows(comp))
    assert len(sentences) == 3
    assert all("differs between terrains" in s and "(same)" in s for s in sentences)
    # the same runs filed under three terrains: nothing differs
    root = make_compare("same", terrains=("a", "b", "c"))
    for terrain in ("b", "c"):
        shutil.rmtree(root / "runs" / terrain)
        shutil.copytree(root / "runs" / "a", root / "runs" / terrain)
        for config in (root / "runs" / terrain).glob("*/*/config.json"):
            config.write_text(config.read_text().replace('"terrain": "a"',
                                                         f'"terrain": "{terrain}"'))
    same = load_comparison(root)
    sentences = gait_findings(same, table3_rows(same))
    assert all("does not differ significantly" in s and "p = 1," in s for s in sentences)
    assert all("Friedman, blocked by seed" in s for s in sentences)
    assert not any("Ordering" in s for s in sentences)  # the paper has no such terrains


def test_levels_indicators_and_convergence(shared_compare: Path) -> None:
    comp = load_comparison(shared_compare)
    table3 = table3_rows(comp)
    levels = level_findings(table3, [])
    assert levels[0].startswith("Our median rewards are on average")
    assert sum("improves on the fixed gait" in s for s in levels) == 3
    indicators = indicator_findings(comp)
    assert [s.split()[1] for s in indicators] == ["rock", "sand", "clay"]
    assert "cost of transport" in indicators[2]
    rows = [{"terrain": "sand", "algorithm": a, "evals_to_1pct_median": e,
             "iterations_to_1pct_median": e / 20, "final_best_fitness_median": f,
             "paper_final_fitness": None} for a, e, f in (("pso", 500, 0.2), ("tgpso", 300, 0.19))]
    (text,) = convergence_findings(rows)
    assert "after a median of 300 evaluations" in text and "agrees" in text
    rows[1]["evals_to_1pct_median"] = 550
    (text,) = convergence_findings(rows)
    assert "differs" in text and "Lowest median final fitness: TGPSO" in text
