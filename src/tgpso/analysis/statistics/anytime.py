"""Anytime performance: pure functions over best-so-far reward curves (arrays in, numbers out).

How benchmarking compares optimizers over the whole budget, not only at its end (COCO/BBOB,
IOHprofiler, rliable), for rewards (higher is better):

- ``best_so_far``: a run's best reward after each evaluation, in evaluation order; a failed
  evaluation (or a missing reward) is no improvement;
- ``at_budget``: the best reward within the first b evaluations (a run that stopped before b
  keeps its last best); ``budgets_within`` keeps the budgets a study reached;
- ``reward_targets``: targets as gaps to a reference optimum: reward >= (1 - g) x reference;
- ``first_hits``/``ert``: the evaluation at which a run first reaches a target and the expected
  running time with simulated restarts as COCO defines it: the evaluations of every run until
  it reached the target or ended (successful or not), summed, over the number of successes
  (infinite with none);
- ``ecdf``: the share of (problem x target) pairs reached within x evaluations, each pair
  averaged over its runs (the empirical runtime distribution within the budget);
- ``iqm``/``stratified_iqm_interval``: the interquartile mean (the mean of the middle 50 %,
  ``scipy.stats.trim_mean`` with 25 % cut from each end, as rliable) and its percentile
  interval from a stratified bootstrap (runs resampled within each stratum, here a terrain),
  with an explicit generator; fewer than 2 runs in a stratum gives no interval (NaN).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy

__all__ = [
    "BUDGETS",
    "CURVE_RESAMPLES",
    "IQM_RESAMPLES",
    "TARGET_GAPS",
    "at_budget",
    "best_so_far",
    "budgets_within",
    "ecdf",
    "ert",
    "first_hits",
    "iqm",
    "reward_targets",
    "stratified_iqm_interval",
]

BUDGETS = (40, 100, 200, 600)
"""The fixed budgets (evaluations) every comparison reports, where the study reached them."""
TARGET_GAPS = (0.05, 0.01, 0.005, 0.001)
"""Targets as gaps to the reference optimum, as a share of its reward (5 %, 1 %, 0.5 %, 0.1 %)."""
IQM_RESAMPLES = 4_999
"""Bootstrap resamples of an IQM interval in a table."""
CURVE_RESAMPLES = 999
"""Bootstrap resamples per point of an IQM curve in a figure (fewer: one per drawn point)."""


def best_so_far(reward: np.ndarray, failed: np.ndarray | None = None) -> np.ndarray:
    """Running maximum of ``reward`` in evaluation order (entry k: best of the first k + 1).

    A failed evaluation (``failed`` true) or a NaN reward is no improvement; before the first
    success the curve is -inf.
    """
    values = np.asarray(reward, dtype=float).reshape(-1)
    bad = np.isnan(values)
    if failed is not None:
        bad = bad | np.asarray(failed, dtype=bool).reshape(-1)
    return np.maximum.accumulate(np.where(bad, -np.inf, values))


def at_budget(curve: np.ndarray, budget: int) -> float:
    """The best reward within the first ``budget`` evaluations of one curve; a run that ended
    earlier keeps its final best."""
    curve = np.asarray(curve, dtype=float)
    if curve.size == 0 or budget < 1:
        raise ValueError(f"at_budget: need a non-empty curve and budget >= 1, got {budget}")
    return float(curve[min(budget, curve.size) - 1])


def budgets_within(study_budget: int | None, budgets: Sequence[int] = BUDGETS,
                   ) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """(kept, left out): budgets up to the study's (every budget when it is unknown)."""
    if study_budget is None:
        return tuple(budgets), ()
    return (tuple(b for b in budgets if b <= study_budget),
            tuple(b for b in budgets if b > study_budget))


def reward_targets(reference: float, gaps: Sequence[float] = TARGET_GAPS) -> np.ndarray:
    """Reward targets (1 - g) x reference for each gap share g (reference > 0)."""
    if not (np.isfinite(reference) and reference > 0):
        raise ValueError(f"reward_targets: need a positive reference reward, got {reference}")
    return (1.0 - np.asarray(gaps, dtype=float)) * reference


def first_hits(curves: Sequence[np.ndarray], target: float) -> np.ndarray:
    """Per run, the evaluation (1-based) at which its curve first reaches ``target``; inf when
    it never does."""
    out = np.full(len(curves), np.inf)
    for index, curve in enumerate(curves):
        reached = np.flatnonzero(np.asarray(curve, dtype=float) >= target)
        if reached.size:
            out[index] = reached[0] + 1
    return out


def ert(curves: Sequence[np.ndarray], target: float) -> tuple[float, int]:
    """(ERT, successes): evaluations summed over all runs until each reached ``target`` or
    ended, divided by the number of runs that reached it; ERT is inf when none did.

    This is COCO's expected running time, the expected evaluations of an algorithm restarted
    (with a fresh run drawn from these) until one run reaches the target.
    """
    if not curves:
        raise ValueError("ert: no runs")
    hits = first_hits(curves, target)
    spent = np.where(np.isfinite(hits), hits, [len(c) for c in curves])
    successes = int(np.sum(np.isfinite(hits)))
    return (float(spent.sum() / successes) if successes else float("inf")), successes


def ecdf(hits: np.ndarray, evaluations: np.ndarray) -> np.ndarray:
    """Share of (problem x target) pairs reached within each of ``evaluations``.

    ``hits`` is (pairs, runs): each run's first-hit evaluation of each pair (inf: never); a
    pair counts 1 / runs for each run that reached it by then.
    """
    hits = np.asarray(hits, dtype=float)
    if hits.ndim != 2 or hits.size == 0:
        raise ValueError("ecdf: hits must be a non-empty (pairs, runs) array")
    x = np.asarray(evaluations, dtype=float).reshape(-1)
    return (hits.reshape(-1)[None, :] <= x[:, None]).mean(axis=1)


def iqm(values: np.ndarray, axis: int | None = None) -> np.ndarray:
    """Interquartile mean: the mean of the middle 50 % (25 % trimmed from each end)."""
    return np.asarray(scipy.stats.trim_mean(np.asarray(values, dtype=float), 0.25, axis=axis))


def stratified_iqm_interval(strata: Sequence[np.ndarray], rng: np.random.Generator,
                            resamples: int = IQM_RESAMPLES, level: float = 0.95,
                            ) -> tuple[np.ndarray, np.ndarray]:
    """Percentile interval of the IQM of the pooled runs, by a stratified bootstrap.

    ``strata`` are arrays of shape (runs, ...) (e.g. one terrain's runs, or runs x curve
    points); each resample draws every stratum's runs with replacement within it, and the IQM
    is over the pooled draws (along the runs axis).  Returns (low, high) of shape ``...``;
    NaN when a stratum has fewer than 2 runs (no interval to speak of).
    """
    arrays = [np.asarray(s, dtype=float) for s in strata]
    if not arrays:
        raise ValueError("stratified_iqm_interval: no strata")
    tail = arrays[0].shape[1:]
    if any(a.shape[1:] != tail for a in arrays):
        raise ValueError("stratified_iqm_interval: strata differ in shape beyond the runs axis")
    if any(a.shape[0] < 2 for a in arrays):
        nan = np.full(tail, np.nan)
        return nan, nan.copy()
    drawn = np.concatenate([a[rng.integers(0, a.shape[0], size=(resamples, a.shape[0]))]
                            for a in arrays], axis=1)
    stats = iqm(drawn, axis=1)
    tail_share = (1.0 - level) / 2.0
    low, high = np.percentile(stats, [100.0 * tail_share, 100.0 * (1.0 - tail_share)], axis=0)
    return np.asarray(low), np.asarray(high)
