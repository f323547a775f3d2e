"""The rows of a run's evaluations.csv: where an evaluation sits in its run, then its record.

Every file a run writes is a deterministic function of its configuration (no timestamps, no
host names), so an interrupted-and-resumed run and an uninterrupted one produce the same bytes;
the files themselves are read and written through ``tgpso.results``.

The record's gait columns follow the families the run searches (``row_columns``): a tripod
run's rows are ``ROW_COLUMNS``, the rows of before; a run of another family has that family's
record (``tasks.record_columns``: ``gait_family`` and its declared parameters); a run of
several families has ``gait_family`` and every parameter any of them declares, a parameter
its family does not declare left blank.
"""

from __future__ import annotations

from collections.abc import Sequence

from tgpso.gait.families import TRIPOD, GaitFamily
from tgpso.tasks.records import EVALUATION_COLUMNS, FAMILY_COLUMN, record_columns

__all__ = ["FAMILY_COLUMN", "ROW_COLUMNS", "RUN_COLUMNS", "row_columns"]

RUN_COLUMNS = ("eval_index", "iteration", "index")
"""Where an evaluation sits in its run: running number, optimizer iteration, index in batch."""
ROW_COLUMNS = RUN_COLUMNS + EVALUATION_COLUMNS
"""The rows of a tripod run."""


def row_columns(families: Sequence[GaitFamily] = (TRIPOD,)) -> tuple[str, ...]:
    """The columns of evaluations.csv of a run searching ``families``."""
    families = tuple(families)
    if families == (TRIPOD,):
        return ROW_COLUMNS
    if len(families) == 1:
        return RUN_COLUMNS + record_columns(families[0])
    names: list[str] = []
    for family in families:
        names.extend(n for n in family.parameter_names if n not in names)
    wide = max(families, key=lambda f: len(f.parameter_names))
    if wide == TRIPOD:  # only three-parameter families: any non-tripod record has the layout
        wide = next(f for f in families if f != TRIPOD)
    columns = record_columns(wide)
    k = columns.index(FAMILY_COLUMN) + 1
    return (*RUN_COLUMNS, *columns[:k], *names, *columns[k + len(wide.parameter_names):])
