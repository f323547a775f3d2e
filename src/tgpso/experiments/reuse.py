"""Evaluations a comparison has already made, served again instead of simulated.

An evaluation is a pure function of the gait, the terrain and the evaluator settings: the
simulation is deterministic, and every run of one terrain in a comparison shares the settings.
Runs of one seed can ask for the very same gaits. TGPSO and its no-reseed ablation draw the
same random numbers until the first re-seed, so up to there the ablation asks for TGPSO's
gaits bit for bit. ``ReusingExecutor`` answers a gait it holds a record of (the three floats
equal exactly) from that record and sends the rest to the pool. A record read back from a
results file is the record that was written, because floats are stored with ``repr``. So a
run's files are the same bytes as when every gait is simulated (tested); only its timing
differs, and ``timing.json`` counts the evaluations reused.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

from tgpso.experiments.executors import Executor, Gait, Record
from tgpso.experiments.records import RUN_COLUMNS
from tgpso.results.rows import read_rows

__all__ = ["ReusingExecutor", "known_records"]

_GAIT_COLUMNS = ("step_length_m", "step_height_m", "step_frequency_hz")


def known_records(evaluation_files: Iterable[Path]) -> dict[Gait, Record]:
    """Every evaluation in these ``evaluations.csv`` files (of finished runs: a running one
    may be mid-line), by its gait; a missing file holds none."""
    known: dict[Gait, Record] = {}
    for path in evaluation_files:
        if not path.is_file():
            continue
        for row in read_rows(path):
            gait = tuple(float(row[c]) for c in _GAIT_COLUMNS)
            record = {k: v for k, v in row.items() if k not in RUN_COLUMNS}
            known.setdefault(gait, record)  # type: ignore[arg-type]
    return known


class ReusingExecutor:
    """``pool`` for the gaits not in ``known``; the rest (and repeats within a run) answered
    from the records.  ``reused`` counts the evaluations that were not simulated."""

    def __init__(self, pool: Executor, known: Mapping[Gait, Record] | None = None) -> None:
        self.workers = pool.workers
        self._pool = pool
        self._known: dict[Gait, Record] = dict(known or {})
        self.reused = 0

    def evaluate(self, gaits: Sequence[Gait]) -> list[Record]:
        gaits = [tuple(map(float, g)) for g in gaits]  # type: ignore[misc]
        new = list(dict.fromkeys(g for g in gaits if g not in self._known))
        if new:
            self._known.update(zip(new, self._pool.evaluate(new), strict=True))
        self.reused += len(gaits) - len(new)
        return [dict(self._known[g]) for g in gaits]

    def close(self) -> None:
        """The pool is the caller's: left open."""
