"""The rows of a run's evaluations.csv: where an evaluation sits in its run, then its record.

Every file a run writes is a deterministic function of its configuration (no timestamps, no
host names), so an interrupted-and-resumed run and an uninterrupted one produce the same bytes;
the files themselves are read and written through ``tgpso.results``.
"""

from __future__ import annotations

from tgpso.tasks.records import EVALUATION_COLUMNS

__all__ = ["ROW_COLUMNS", "RUN_COLUMNS"]

RUN_COLUMNS = ("eval_index", "iteration", "index")
"""Where an evaluation sits in its run: running number, optimizer iteration, index in batch."""
ROW_COLUMNS = RUN_COLUMNS + EVALUATION_COLUMNS
