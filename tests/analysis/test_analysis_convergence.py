"""Best-so-far curves over seeds and evaluations to within 1% of the final best."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tgpso.analysis import convergence_rows, evals_to_within, load_comparison, median_band
from tgpso.analysis.load import Run
from tgpso.analysis.statistics.convergence import iterations_to_within


def test_evals_to_within_hand_case() -> None:
    curve = np.array([0.40, 0.30, 0.2030, 0.2019, 0.2000])
    assert evals_to_within(curve, 0.01) == 4  # 0.2019 <= 0.202 first at the 4th evaluation
    assert evals_to_within(curve, 0.0) == 5
    assert evals_to_within(curve, 1.0) == 1
    assert evals_to_within(np.array([0.3]), 0.01) == 1
    with pytest.raises(ValueError, match="empty"):
        evals_to_within(np.array([]))


def test_iterations_to_within(run_factory: Callable[..., Run]) -> None:
    run = run_factory(0, 0.6, fitness=[0.5, 0.4, 0.3, 0.25, 0.2, 0.2],
                      iterations=[0, 0, 1, 1, 2, 2])
    assert iterations_to_within(run) == 3  # evaluation 5 is in iteration index 2
    assert run.best_per_iteration() == pytest.approx([0.4, 0.25, 0.2])


def test_median_band_pads_short_curves() -> None:
    x, median, q1, q3 = median_band([np.array([3.0, 2.0, 1.0]), np.array([4.0, 2.0]),
                                     np.array([5.0, 3.0, 3.0])])
    assert list(x) == [1, 2, 3]
    assert median == pytest.approx([4.0, 2.0, 2.0])
    assert q1 == pytest.approx([3.5, 2.0, 1.5]) and q3 == pytest.approx([4.5, 2.5, 2.5])
    with pytest.raises(ValueError, match="non-empty"):
        median_band([])


def test_convergence_rows_exclude_fixed(shared_compare: Path) -> None:
    rows = convergence_rows(load_comparison(shared_compare))
    assert {r["algorithm"] for r in rows} == {"pso", "tgpso"}
    assert len(rows) == 6
    rock = next(r for r in rows if r["terrain"] == "rock" and r["algorithm"] == "tgpso")
    assert 1 <= rock["evals_to_1pct_median"] <= 40
    assert rock["evals_to_1pct_q1"] <= rock["evals_to_1pct_median"] <= rock["evals_to_1pct_q3"]
    assert rock["paper_final_fitness"] == 0.190
    assert (rock["paper_stable_iteration_low"], rock["paper_stable_iteration_high"]) == (14, 16)
