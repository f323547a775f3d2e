"""The progress hook of long experiments: plain data, no display.

A long call (``run_optimization``, ``run_comparison``, ``reproduce``) takes an optional
``progress`` callback and calls it with a ``Progress`` once at its start (what is already
done: on a resume, the finished runs and the checkpointed evaluations of a partial one) and
after every batch of evaluations.  How it is shown (a terminal bar, log lines, nothing) is
the caller's business: the command line adapts it to tqdm in ``cli/progress.py``.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Progress:
    """Where a long job stands: ``done`` of ``total`` evaluations (the whole job's, not one
    run's), the run at work (``label``, e.g. ``rock/pso/seed3``) and the best reward that run
    has found so far (NaN before its first evaluation)."""

    done: int
    total: int
    label: str = ""
    best_reward: float = math.nan


ProgressFn = Callable[[Progress], None]


class GridTally:
    """The evaluations of a grid of runs added up for one overall ``Progress``.

    ``done_by_run`` maps every run's label to what it already holds; ``run_hook(label)`` is
    the per-run callback to hand to ``run_optimization``: each of its reports replaces that
    run's count, so the sum never counts a resumed run's evaluations twice.
    """

    def __init__(self, progress: ProgressFn, done_by_run: dict[str, int], total: int) -> None:
        self._progress = progress
        self._lock = threading.Lock()  # runs of a grid report from several threads
        self._by_run = dict(done_by_run)
        self.done = sum(self._by_run.values())
        self.total = total

    def start(self) -> None:
        """Report what is already done, before any run starts."""
        self._progress(Progress(self.done, self.total))

    def set(self, label: str, done: int, best_reward: float = math.nan) -> None:
        """Run ``label`` now holds ``done`` evaluations; report the grid's state."""
        with self._lock:
            self.done += done - self._by_run[label]
            self._by_run[label] = done
            self._progress(Progress(self.done, self.total, label, best_reward))

    def run_hook(self, label: str) -> ProgressFn:
        return lambda p: self.set(label, p.done, p.best_reward)
