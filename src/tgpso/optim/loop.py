"""A plain ask -> evaluate -> tell loop, for test functions and quick use.

The experiments runner owns its own loop (parallel map, checkpoints); this one is serial and
keeps nothing but the result.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from tgpso.optim.base import Optimizer
from tgpso.optim.space import FloatArray


@dataclass(frozen=True)
class OptimizeResult:
    """Read-only record of a finished run (losses are minimised)."""

    algorithm: str
    best_x: FloatArray
    best_value: float
    evaluations: int
    iterations: int
    stop_reason: str
    history_iteration: FloatArray
    """Best loss so far after each iteration (iteration 0 = the initial population)."""
    history_evaluation: FloatArray
    """Best loss so far after each evaluation."""


def minimize(
    optimizer: Optimizer,
    evaluate: Callable[[FloatArray], ArrayLike],
) -> OptimizeResult:
    """Run ``optimizer`` to its stop; ``evaluate`` maps a batch (k, d) to k losses."""
    while optimizer.stop() is None:
        x = optimizer.ask()
        optimizer.tell(x, np.asarray(evaluate(x), dtype=float).reshape(-1))
    best_x = optimizer.best_x
    assert best_x is not None  # the budget is >= 1, so something was evaluated
    return OptimizeResult(
        algorithm=optimizer.name,
        best_x=best_x,
        best_value=optimizer.best_value,
        evaluations=optimizer.evaluations,
        iterations=optimizer.iterations,
        stop_reason=str(optimizer.stop()),
        history_iteration=optimizer.history_iteration,
        history_evaluation=optimizer.history_evaluation,
    )
