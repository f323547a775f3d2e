"""Analysis of finished comparisons: tables, statistics, figures and a report beside the paper.

Reads results folders from disk (never live objects); the only package that imports matplotlib
(lazily, in ``figures``).

Usage::

    from tgpso.analysis import write_comparison
    written = write_comparison(Path("out/compare"), notes=["A paragraph for the report."])
    written["table3"]    # Path('out/compare/table3.csv'); also table2, stats, report, figures
"""

from tgpso.analysis.comparison import write_comparison
from tgpso.analysis.convergence import (
    CONVERGENCE_COLUMNS,
    convergence_rows,
    evals_to_within,
    median_band,
)
from tgpso.analysis.load import Comparison, Run, load_comparison, load_run
from tgpso.analysis.stats import (
    STATS_COLUMNS,
    PairedTest,
    holm,
    min_attainable_p,
    paired_wilcoxon,
    rank_biserial,
    stats_rows,
)
from tgpso.analysis.tables import (
    TABLE2_COLUMNS,
    TABLE3_COLUMNS,
    median_run,
    table2_rows,
    table3_rows,
)

__all__ = [
    "CONVERGENCE_COLUMNS",
    "STATS_COLUMNS",
    "TABLE2_COLUMNS",
    "TABLE3_COLUMNS",
    "Comparison",
    "PairedTest",
    "Run",
    "convergence_rows",
    "evals_to_within",
    "holm",
    "load_comparison",
    "load_run",
    "median_band",
    "median_run",
    "min_attainable_p",
    "paired_wilcoxon",
    "rank_biserial",
    "stats_rows",
    "table2_rows",
    "table3_rows",
    "write_comparison",
]
