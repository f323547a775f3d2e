"""Best-so-far curves over seeds and convergence speed (evaluations to within 1% of the final best).

Curves are running minima of fitness (exp(-2.5 reward), dimensionless, lower is better) in
evaluation order.  The primary axis is evaluations, since NGO spends two per agent per iteration.
The fixed gait has no search and is excluded from convergence statistics.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tgpso.analysis.load import Comparison, Run
from tgpso.analysis.paper import PAPER_CONVERGENCE, PAPER_FINAL_FITNESS

__all__ = [
    "CONSTANT_ALGORITHMS",
    "CONVERGENCE_COLUMNS",
    "Band",
    "convergence_rows",
    "evals_to_within",
    "iterations_to_within",
    "median_band",
    "searching_algorithms",
]

CONSTANT_ALGORITHMS = frozenset({"fixed"})
"""Algorithms that do not search (plotted as a constant line, left out of convergence stats)."""

CONVERGENCE_COLUMNS = (
    "terrain", "algorithm", "n_seeds", "evaluations_median", "final_best_fitness_median",
    "final_best_fitness_iqr", "evals_to_1pct_median", "evals_to_1pct_q1", "evals_to_1pct_q3",
    "iterations_to_1pct_median", "paper_final_fitness", "paper_stable_iteration_low",
    "paper_stable_iteration_high",
)

Band = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""(x, median, q1, q3): x is 1-based (evaluations or iterations), the rest fitness."""


def searching_algorithms(algorithms: Sequence[str]) -> list[str]:
    """The algorithms that search (everything but the constant baselines)."""
    return [a for a in algorithms if a not in CONSTANT_ALGORITHMS]


def median_band(curves: Sequence[np.ndarray]) -> Band:
    """Median and inter-quartile band of best-so-far curves over seeds.

    Shorter curves (a run that stopped early) are extended with their final value, since the
    best found so far does not change after a run stops.
    """
    if not curves or any(len(c) == 0 for c in curves):
        raise ValueError("median_band: need at least one non-empty curve")
    length = max(len(c) for c in curves)
    stack = np.vstack([np.pad(np.asarray(c, dtype=float), (0, length - len(c)), mode="edge")
                       for c in curves])
    q1, median, q3 = np.percentile(stack, [25.0, 50.0, 75.0], axis=0)
    return np.arange(1, length + 1), median, q1, q3


def evals_to_within(curve: np.ndarray, rel: float = 0.01) -> int:
    """Evaluations (1-based count) until the best-so-far fitness is within ``rel`` of its final.

    ``curve`` is a best-so-far fitness curve; "within 1%" means curve <= final x (1 + rel).
    """
    curve = np.asarray(curve, dtype=float)
    if curve.size == 0:
        raise ValueError("evals_to_within: empty curve")
    if rel < 0:
        raise ValueError(f"evals_to_within: rel must be >= 0, got {rel}")
    final = curve[-1]
    return int(np.flatnonzero(curve <= final * (1.0 + rel))[0]) + 1


def iterations_to_within(run: Run, rel: float = 0.01) -> int:
    """Iterations (1-based: the iteration index + 1) in which the run got within ``rel``."""
    k = evals_to_within(run.best_so_far(), rel)
    return int(run.columns["iteration"][k - 1]) + 1


def _quartiles(values: Sequence[float]) -> tuple[float, float, float]:
    q1, med, q3 = np.percentile(np.asarray(values, dtype=float), [25.0, 50.0, 75.0])
    return float(q1), float(med), float(q3)


def _paper_stable(terrain: str, algorithm: str) -> tuple[float | None, float | None]:
    span = PAPER_CONVERGENCE.get(terrain, {}).get(algorithm)
    return (None, None) if span is None else (float(span[0]), float(span[1]))


def convergence_row(runs: Sequence[Run], rel: float = 0.01) -> dict[str, object]:
    """Convergence summary of one (terrain, algorithm) cell over its seeds."""
    terrain, algorithm = runs[0].terrain, runs[0].algorithm
    finals = [run.best_so_far()[-1] for run in runs]
    evals = [evals_to_within(run.best_so_far(), rel) for run in runs]
    iters = [iterations_to_within(run, rel) for run in runs]
    f_q1, f_med, f_q3 = _quartiles(finals)
    e_q1, e_med, e_q3 = _quartiles(evals)
    low, high = _paper_stable(terrain, algorithm)
    return {
        "terrain": terrain, "algorithm": algorithm, "n_seeds": len(runs),
        "evaluations_median": float(np.median([run.n_evaluations for run in runs])),
        "final_best_fitness_median": f_med, "final_best_fitness_iqr": f_q3 - f_q1,
        "evals_to_1pct_median": e_med, "evals_to_1pct_q1": e_q1, "evals_to_1pct_q3": e_q3,
        "iterations_to_1pct_median": float(np.median(iters)),
        "paper_final_fitness": PAPER_FINAL_FITNESS.get(terrain, {}).get(algorithm),
        "paper_stable_iteration_low": low, "paper_stable_iteration_high": high,
    }


def convergence_rows(comparison: Comparison, rel: float = 0.01) -> list[dict[str, object]]:
    """One convergence row per terrain and searching algorithm (see ``CONVERGENCE_COLUMNS``)."""
    return [convergence_row(comparison.group(t, a), rel)
            for t in comparison.terrains for a in searching_algorithms(comparison.algorithms)]
