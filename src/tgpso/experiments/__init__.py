"""Experiments: run configurations, where evaluations run (inline, process pool, Ray), the
resumable optimisation runner, comparisons over terrains x algorithms x seeds, the paper's
reproduction, the calibration survey and the throughput benchmark; their files are read and
written through ``tgpso.results``.

Every file a run writes is a deterministic function of its configuration; an interrupted run
resumes to the same bytes (``runner``); 1 or N workers give the same records (``executors``).
"""

from tgpso.experiments.config import FIXED, RunConfig, algorithm_names, evaluations_per_iteration
from tgpso.experiments.executors import InlineExecutor, LocalExecutor, RayExecutor, make_executor
from tgpso.experiments.records import ROW_COLUMNS, RUN_COLUMNS
from tgpso.experiments.runner import run_optimization
from tgpso.results.rows import format_row, read_rows

__all__ = [
    "FIXED",
    "ROW_COLUMNS",
    "RUN_COLUMNS",
    "InlineExecutor",
    "LocalExecutor",
    "RayExecutor",
    "RunConfig",
    "algorithm_names",
    "evaluations_per_iteration",
    "format_row",
    "make_executor",
    "read_rows",
    "run_optimization",
]
