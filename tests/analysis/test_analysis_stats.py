"""Holm correction, rank-biserial effect size, the paired Wilcoxon test and verdicts."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tgpso.analysis import holm, load_comparison, paired_wilcoxon, rank_biserial, stats_rows
from tgpso.analysis.findings import seeds_needed
from tgpso.analysis.stats import min_attainable_p, verdict


def test_holm_hand_computed() -> None:
    # sorted: 0.005*4 = 0.02, 0.01*3 = 0.03, 0.03*2 = 0.06, 0.04*1 = 0.04 -> monotone 0.06
    adjusted = holm([0.01, 0.04, 0.03, 0.005])
    assert adjusted == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])  # capped at 1
    assert holm([0.02]) == pytest.approx([0.02])
    assert holm([]).size == 0
    with pytest.raises(ValueError, match="in \\[0, 1\\]"):
        holm([0.1, 1.5])


def test_rank_biserial_hand_computed() -> None:
    # |d| ranks 1, 2, 3, 4; R+ = 1 + 3 + 4 = 8, R- = 2 -> (8 - 2) / 10
    assert rank_biserial([1.0, -2.0, 3.0, 4.0]) == pytest.approx(0.6)
    # zeros dropped; ties share rank 1.5: R+ = 1.5, R- = 1.5 + 3
    assert rank_biserial([0.0, 1.0, -1.0, -2.0]) == pytest.approx((1.5 - 4.5) / 6.0)
    assert rank_biserial([0.0, 0.0]) == 0.0
    assert rank_biserial([-0.1, -0.2, -0.3]) == -1.0


def test_paired_wilcoxon_degenerate_cases() -> None:
    same = paired_wilcoxon([0.6, 0.6, 0.6], [0.6, 0.6, 0.6])
    assert same.p_value == 1.0 and same.n_nonzero == 0
    assert "all paired differences are zero" in same.note
    one = paired_wilcoxon([0.7, 0.6], [0.6, 0.6])
    assert one.p_value == pytest.approx(1.0) and one.n_nonzero == 1
    assert "only 1 non-zero pairs" in one.note
    with pytest.raises(ValueError, match="equal-length"):
        paired_wilcoxon([0.1, 0.2], [0.1])


def test_paired_wilcoxon_exact_p_and_minimum() -> None:
    test = paired_wilcoxon([0.9] * 6, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    assert test.p_value == pytest.approx(2 / 2**6)  # all six positive: exact two-sided p
    assert test.rank_biserial == 1.0 and test.median_difference == pytest.approx(0.55)
    assert min_attainable_p(5) == 0.0625 and min_attainable_p(0) == 1.0
    assert seeds_needed(4) == 8  # 4 x 2/2^8 = 0.031 < 0.05, 4 x 2/2^7 = 0.0625
    assert verdict(0.01, -0.5) == "worse" and verdict(0.2, 1.0) == "no significant difference"


def test_clear_winner_is_significantly_better(make_compare: Callable[..., Path]) -> None:
    root = make_compare(terrains=("sand",), algorithms=("fixed", "pso", "tgpso"),
                        seeds=tuple(range(8)), targets={"tgpso": 0.85, "pso": 0.60})
    rows = stats_rows(load_comparison(root))
    assert [r["other"] for r in rows] == ["fixed", "pso"]
    for row in rows:
        assert row["p_value"] == pytest.approx(2 / 2**8)
        assert row["p_holm"] == pytest.approx(2 * 2 / 2**8)  # Holm over two comparisons
        assert row["rank_biserial"] == 1.0 and row["median_difference"] > 0.1
        assert row["verdict"] == "better" and row["n"] == 8
    assert rows[0]["other_evals_to_1pct"] is None  # the fixed gait does not converge
    assert rows[1]["reference_evals_to_1pct"] > 0


def test_clear_loser_is_worse_and_no_reference_gives_no_rows(
        make_compare: Callable[..., Path]) -> None:
    root = make_compare(terrains=("rock",), algorithms=("pso", "tgpso"), seeds=tuple(range(6)),
                        targets={"tgpso": 0.55, "pso": 0.80})
    comp = load_comparison(root)
    (row,) = stats_rows(comp)
    assert row["verdict"] == "worse" and row["rank_biserial"] == -1.0
    assert stats_rows(comp, reference="gwo") == []
    assert np.isfinite(row["wilcoxon_statistic"])
