"""Evaluations a comparison has already made, served again instead of simulated.

An evaluation is a pure function of the gait, the terrain and the evaluator settings: the
simulation is deterministic, and every run of one terrain in a comparison shares the settings.
Runs of one seed can ask for the very same gaits. TGPSO and its no-reseed ablation draw the
same random numbers until the first re-seed, so up to there the ablation asks for TGPSO's
gaits bit for bit. ``ReusingExecutor`` answers a gait it holds a record of (the same family
and every parameter equal exactly) from that record and sends the rest to the pool. A record
read back from a results file is the record that was written, because floats are stored
with ``repr``. So a run's files are the same bytes as when every gait is simulated
(tested); only its timing differs, and ``timing.json`` counts the evaluations reused.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

from tgpso.experiments.executors import Executor, Gait, Job, Record, as_jobs
from tgpso.experiments.records import FAMILY_COLUMN, RUN_COLUMNS
from tgpso.gait.families import FAMILIES, TRIPOD, gait_family
from tgpso.results.rows import read_rows

__all__ = ["ReusingExecutor", "known_records"]


def known_records(evaluation_files: Iterable[Path]) -> dict[Job, Record]:
    """Every evaluation in these ``evaluations.csv`` files (of finished runs: a running one
    may be mid-line), by its family and gait (a row without ``gait_family`` is a tripod's);
    the record as the executor gives it (the family's columns only); a missing file holds
    none."""
    known: dict[Job, Record] = {}
    for path in evaluation_files:
        if not path.is_file():
            continue
        for row in read_rows(path):
            family = gait_family(str(row.get(FAMILY_COLUMN) or TRIPOD.name))
            names = family.parameter_names
            job = (family.name, tuple(float(row[c]) for c in names))
            record = {k: v for k, v in row.items() if k not in RUN_COLUMNS
                      and not (k == FAMILY_COLUMN and family == TRIPOD)
                      and not (v is None and k not in names and _is_parameter(k))}
            known.setdefault(job, record)
    return known


def _is_parameter(column: str) -> bool:
    """A parameter column another family of a multi-family file declares (blank here)."""
    return any(column in f.parameter_names for f in FAMILIES.values())


class ReusingExecutor:
    """``pool`` for the gaits not in ``known``; the rest (and repeats within a run) answered
    from the records.  ``reused`` counts the evaluations that were not simulated."""

    def __init__(self, pool: Executor, known: Mapping[Job, Record] | None = None) -> None:
        self.workers = pool.workers
        self._pool = pool
        self._known: dict[Job, Record] = dict(known or {})
        self.reused = 0

    def evaluate(self, gaits: Sequence[Gait],
                 families: Sequence[str] | None = None) -> list[Record]:
        jobs = as_jobs(gaits, families)
        new = list(dict.fromkeys(j for j in jobs if j not in self._known))
        if new:
            records = (self._pool.evaluate([g for _, g in new]) if families is None else
                       self._pool.evaluate([g for _, g in new], [f for f, _ in new]))
            self._known.update(zip(new, records, strict=True))
        self.reused += len(jobs) - len(new)
        return [dict(self._known[j]) for j in jobs]

    def close(self) -> None:
        """The pool is the caller's: left open."""
