"""Analysis of finished comparisons: tables, statistics, figures and a report beside the paper.

Reads results folders from disk (never live objects).  A results folder keeps compact per-run
data (``data/``, see ``dataset``) and the report is a function of that folder alone.

- the readers and the paper's values: ``load``, ``dataset``, ``landscape_load``,
  ``sensitivity_band``, ``paper``, and the IOHprofiler export ``ioh_export`` (import no
  subpackage);
- ``statistics/``: tables, tests, convergence, re-seeding, gaps, anytime performance (no
  prose, no figures);
- ``figures/``: PNG files (matplotlib, imported only to draw; never the report);
- ``report/``: the report's prose and the writer of a folder's report (the top).

Usage::

    from tgpso.analysis import write_comparison, write_report
    written = write_comparison(Path("out/compare"))   # exports data/ from runs/, then reports
    write_report(Path("docs/results/quick"), Path("/tmp/again"))   # the same bytes again
"""

from tgpso.analysis.dataset import export_dataset, has_dataset, load_dataset
from tgpso.analysis.ioh_export import write_ioh_data
from tgpso.analysis.load import Comparison, Run, load_comparison, load_run
from tgpso.analysis.report.writer import (
    OPTIONAL_REPORT_FILES,
    REPORT_FILES,
    write_comparison,
    write_report,
)
from tgpso.analysis.statistics.convergence import (
    CONVERGENCE_COLUMNS,
    convergence_rows,
    evals_to_within,
    median_band,
)
from tgpso.analysis.statistics.inference import (
    TestResult,
    cliffs_delta,
    holm,
    mann_whitney,
    sign_test,
    signed_rank,
    tost,
)
from tgpso.analysis.statistics.reseeding import RESEED_COLUMNS, reseed_rows
from tgpso.analysis.statistics.stats import STATS_COLUMNS, practical_margin, stats_rows
from tgpso.analysis.statistics.tables import (
    TABLE2_COLUMNS,
    TABLE3_COLUMNS,
    median_run,
    table2_rows,
    table3_rows,
)

__all__ = [
    "CONVERGENCE_COLUMNS",
    "OPTIONAL_REPORT_FILES",
    "REPORT_FILES",
    "RESEED_COLUMNS",
    "STATS_COLUMNS",
    "TABLE2_COLUMNS",
    "TABLE3_COLUMNS",
    "Comparison",
    "Run",
    "TestResult",
    "cliffs_delta",
    "convergence_rows",
    "evals_to_within",
    "export_dataset",
    "has_dataset",
    "holm",
    "load_comparison",
    "load_dataset",
    "load_run",
    "mann_whitney",
    "median_band",
    "median_run",
    "practical_margin",
    "reseed_rows",
    "sign_test",
    "signed_rank",
    "stats_rows",
    "table2_rows",
    "table3_rows",
    "tost",
    "write_comparison",
    "write_ioh_data",
    "write_report",
]
