"""Anytime statistics on small hand-computed cases (best so far, budgets, targets, ERT, ECDF,
IQM and its stratified bootstrap)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tgpso.analysis.statistics import anytime as at
from tgpso.analysis.statistics.inference import bootstrap_ci


def test_best_so_far_skips_failed_and_missing_evaluations() -> None:
    reward = np.array([0.2, 0.9, 0.5, np.nan, 0.7, 0.95])
    failed = np.array([False, True, False, False, False, False])
    assert at.best_so_far(reward, failed).tolist() == [0.2, 0.2, 0.5, 0.5, 0.7, 0.95]
    assert at.best_so_far(np.array([0.3, 0.1]), np.array([True, False])).tolist() == [
        -math.inf, 0.1]


def test_at_budget_keeps_the_final_best_of_a_shorter_run() -> None:
    curve = np.array([0.1, 0.4, 0.4, 0.6])
    assert at.at_budget(curve, 2) == 0.4
    assert at.at_budget(curve, 100) == 0.6
    with pytest.raises(ValueError):
        at.at_budget(curve, 0)


def test_budgets_within_leave_out_what_the_study_did_not_reach() -> None:
    assert at.budgets_within(40) == ((40,), (100, 200, 600))
    assert at.budgets_within(600) == ((40, 100, 200, 600), ())
    assert at.budgets_within(150) == ((40, 100), (200, 600))
    assert at.budgets_within(None) == ((40, 100, 200, 600), ())


def test_targets_are_gaps_to_the_reference() -> None:
    np.testing.assert_allclose(at.reward_targets(2.0, (0.05, 0.01)), [1.9, 1.98])
    with pytest.raises(ValueError):
        at.reward_targets(0.0)


def test_ert_without_restarts_is_the_mean_hitting_time() -> None:
    curves = [np.array([0.1, 0.5, 0.9]), np.array([0.6, 0.6, 0.6])]
    assert at.first_hits(curves, 0.5).tolist() == [2.0, 1.0]
    assert at.ert(curves, 0.5) == (1.5, 2)


def test_ert_with_restarts_charges_the_failed_runs_whole_length() -> None:
    # run 1 reaches 0.8 at evaluation 3; run 2 never does in its 4; run 3 ends after 2
    curves = [np.array([0.1, 0.5, 0.9]), np.array([0.2, 0.3, 0.4, 0.5]), np.array([0.1, 0.2])]
    assert at.first_hits(curves, 0.8).tolist() == [3.0, math.inf, math.inf]
    assert at.ert(curves, 0.8) == ((3 + 4 + 2) / 1, 1)
    assert at.ert(curves, 0.95) == (math.inf, 0)


def test_ecdf_counts_pairs_and_runs() -> None:
    # two (problem, target) pairs x two runs: hits at 1, 3 and 2, never
    hits = np.array([[1.0, 3.0], [2.0, math.inf]])
    assert at.ecdf(hits, np.array([0, 1, 2, 3, 10])).tolist() == [0.0, 0.25, 0.5, 0.75, 0.75]


def test_iqm_is_the_mean_of_the_middle_half() -> None:
    assert float(at.iqm(np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 100.0]))) == 4.5
    np.testing.assert_allclose(at.iqm(np.array([[0.0, 1, 2, 3], [4, 4, 4, 4]]), axis=1),
                               [1.5, 4.0])


def test_stratified_interval_resamples_within_each_stratum() -> None:
    # each stratum constant: every resample pools the same values, a zero-width interval
    strata = [np.full(4, 1.0), np.full(4, 3.0)]
    low, high = at.stratified_iqm_interval(strata, np.random.default_rng(1), resamples=200)
    assert float(low) == float(high) == float(at.iqm(np.concatenate(strata))) == 2.0
    # a spread stratum: the interval holds the estimate and lies within the data's range
    rng = np.random.default_rng(2)
    spread = [rng.normal(0.0, 1.0, 12), rng.normal(5.0, 1.0, 12)]
    low, high = at.stratified_iqm_interval(spread, np.random.default_rng(3), resamples=999)
    estimate = float(at.iqm(np.concatenate(spread)))
    assert float(low) < estimate < float(high)
    # curves: one interval per point
    curves = [rng.random((5, 7)), rng.random((6, 7))]
    low, high = at.stratified_iqm_interval(curves, np.random.default_rng(4), resamples=99)
    assert low.shape == high.shape == (7,) and np.all(low <= high)


def test_interval_with_fewer_than_two_runs_is_unavailable() -> None:
    low, high = at.stratified_iqm_interval([np.array([1.0, 2.0]), np.array([3.0])],
                                           np.random.default_rng(0))
    assert math.isnan(float(low)) and math.isnan(float(high))
    assert all(math.isnan(v) for v in bootstrap_ci(
        [np.array([0.5])], lambda x, axis=-1: np.median(x, axis=axis), paired=False,
        rng=np.random.default_rng(0)))
