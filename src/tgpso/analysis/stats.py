"""Paired statistics over seeds: the reference method (TGPSO) against each other method.

Per terrain and comparison: the per-seed best rewards are paired by seed, differences
d = reference - other are tested with the Wilcoxon signed-rank test (two-sided, scipy's exact
distribution for small n; zero differences dropped, the "wilcox" convention), the p-values of a
terrain's comparisons are Holm-Bonferroni adjusted, and the effect size is the matched-pairs
rank-biserial correlation r = (R+ - R-) / (R+ + R-) over the same non-zero differences
(Kerby 2014): +1 when the reference wins every seed, -1 when it loses every seed.

With n non-zero pairs the smallest two-sided exact p is 2 / 2**n (0.0625 at n = 5): too few seeds
can never give a significant verdict, and the table says so.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats as sps

from tgpso.analysis.convergence import CONSTANT_ALGORITHMS, evals_to_within
from tgpso.analysis.load import Comparison, Run
from tgpso.analysis.tables import best_rewards

__all__ = [
    "STATS_COLUMNS",
    "ZERO_TOL",
    "PairedTest",
    "holm",
    "min_attainable_p",
    "paired_wilcoxon",
    "rank_biserial",
    "stats_rows",
    "verdict",
]

ZERO_TOL = 1e-9
"""Paired reward differences at or below this (dimensionless) count as ties (zero)."""

STATS_COLUMNS = (
    "terrain", "reference", "other", "n", "n_nonzero", "reference_median_reward",
    "other_median_reward", "median_difference", "wilcoxon_statistic", "p_value", "p_holm",
    "min_attainable_p", "rank_biserial", "verdict", "note", "reference_evals_to_1pct",
    "other_evals_to_1pct",
)
"""stats.csv; differences and rank-biserial are reference minus other (positive: reference wins)."""


@dataclass(frozen=True)
class PairedTest:
    """Result of a paired two-sided Wilcoxon signed-rank test on differences (reference - other)."""

    n: int
    n_nonzero: int
    statistic: float
    p_value: float
    median_difference: float
    rank_biserial: float
    note: str


def holm(p_values: Sequence[float]) -> np.ndarray:
    """Holm-Bonferroni adjusted p-values (step-down, monotone, capped at 1), in input order."""
    p = np.asarray(p_values, dtype=float)
    if p.ndim != 1:
        raise ValueError("holm: expected a 1-D sequence of p-values")
    if np.any(np.isnan(p)) or np.any((p < 0) | (p > 1)):
        raise ValueError(f"holm: p-values must lie in [0, 1], got {p.tolist()}")
    m = p.size
    order = np.argsort(p, kind="stable")
    scaled = (m - np.arange(m)) * p[order]
    adjusted = np.empty(m)
    adjusted[order] = np.minimum(np.maximum.accumulate(scaled), 1.0)
    return adjusted


def _nonzero(differences: Sequence[float], atol: float) -> np.ndarray:
    d = np.asarray(differences, dtype=float)
    return d[np.abs(d) > atol]


def rank_biserial(differences: Sequence[float], atol: float = ZERO_TOL) -> float:
    """Matched-pairs rank-biserial correlation of paired differences, in [-1, 1].

    Zero differences (|d| <= atol) are dropped, as in the Wilcoxon test; ties in |d| get their
    average rank.  Returns 0 when no difference is non-zero.
    """
    d = _nonzero(differences, atol)
    if d.size == 0:
        return 0.0
    ranks = sps.rankdata(np.abs(d))
    return float((ranks[d > 0].sum() - ranks[d < 0].sum()) / ranks.sum())


def min_attainable_p(n_nonzero: int) -> float:
    """Smallest two-sided exact Wilcoxon signed-rank p-value with ``n_nonzero`` pairs."""
    return 1.0 if n_nonzero < 1 else min(1.0, 2.0 / 2.0**n_nonzero)


def paired_wilcoxon(reference: Sequence[float] | np.ndarray, other: Sequence[float] | np.ndarray,
                    atol: float = ZERO_TOL, alpha: float = 0.05) -> PairedTest:
    """Two-sided Wilcoxon signed-rank test of ``reference - other``, paired element-wise.

    Degenerate cases do not raise: with no non-zero difference p = 1 and the note says why; with
    too few non-zero pairs for significance at ``alpha`` the note says so.
    """
    ref, oth = np.asarray(reference, dtype=float), np.asarray(other, dtype=float)
    if ref.shape != oth.shape or ref.ndim != 1 or ref.size == 0:
        raise ValueError(f"paired_wilcoxon: need two equal-length 1-D samples, got "
                         f"{ref.shape} and {oth.shape}")
    diff = ref - oth
    d = _nonzero(diff, atol)
    median_diff = float(np.median(np.where(np.abs(diff) > atol, diff, 0.0)))
    effect = rank_biserial(diff, atol)
    if d.size == 0:
        return PairedTest(ref.size, 0, 0.0, 1.0, median_diff, effect,
                          "all paired differences are zero: p = 1")
    notes = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = sps.wilcoxon(d, zero_method="wilcox", alternative="two-sided")
    notes.extend(sorted({str(w.message).split(".")[0] for w in caught}))
    p_value = float(result.pvalue)
    if not np.isfinite(p_value):
        notes.append("test undefined: p = 1")
        p_value = 1.0
    if min_attainable_p(d.size) > alpha:
        notes.append(f"only {d.size} non-zero pairs: p cannot fall below "
                     f"{min_attainable_p(d.size):.3g}")
    return PairedTest(ref.size, int(d.size), float(result.statistic), p_value, median_diff,
                      effect, "; ".join(notes))


def verdict(p_adjusted: float, effect: float, alpha: float = 0.05) -> str:
    """``better`` / ``worse`` (reference against other) if significant at ``alpha``, else not."""
    if p_adjusted < alpha and effect != 0:
        return "better" if effect > 0 else "worse"
    return "no significant difference"


def _median_evals(runs: Sequence[Run], rel: float) -> float | None:
    if runs[0].algorithm in CONSTANT_ALGORITHMS:
        return None
    return float(np.median([evals_to_within(run.best_so_far(), rel) for run in runs]))


def _terrain_rows(comparison: Comparison, terrain: str, reference: str, alpha: float,
                  rel: float) -> list[dict[str, object]]:
    ref_runs = comparison.group(terrain, reference)
    ref_rewards = best_rewards(ref_runs)
    others = [a for a in comparison.algorithms if a != reference]
    rows, tests = [], []
    for other in others:
        runs = comparison.group(terrain, other)
        test = paired_wilcoxon(ref_rewards, best_rewards(runs), alpha=alpha)
        tests.append(test)
        rows.append({
            "terrain": terrain, "reference": reference, "other": other, "n": test.n,
            "n_nonzero": test.n_nonzero,
            "reference_median_reward": float(np.median(ref_rewards)),
            "other_median_reward": float(np.median(best_rewards(runs))),
            "median_difference": test.median_difference,
            "wilcoxon_statistic": test.statistic, "p_value": test.p_value,
            "min_attainable_p": min_attainable_p(test.n_nonzero),
            "rank_biserial": test.rank_biserial, "note": test.note,
            "reference_evals_to_1pct": _median_evals(ref_runs, rel),
            "other_evals_to_1pct": _median_evals(runs, rel),
        })
    adjusted = holm([t.p_value for t in tests]) if tests else np.empty(0)
    for row, test, p_adj in zip(rows, tests, adjusted, strict=True):
        row["p_holm"] = float(p_adj)
        row["verdict"] = verdict(float(p_adj), test.rank_biserial, alpha)
    return rows


def stats_rows(comparison: Comparison, reference: str = "tgpso", alpha: float = 0.05,
               rel: float = 0.01) -> list[dict[str, object]]:
    """stats.csv rows: per terrain, the reference against every other method (Holm per terrain).

    Seeds pair the runs (the loader guarantees every cell has every seed).  Empty when the
    reference method was not run.
    """
    if reference not in comparison.algorithms:
        return []
    rows: list[dict[str, object]] = []
    for terrain in comparison.terrains:
        rows.extend(_terrain_rows(comparison, terrain, reference, alpha, rel))
    return rows
