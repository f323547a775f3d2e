"""``write_comparison``: one call from a finished comparison folder to its tables, figures, report.

Files written into the comparison folder: ``table3.csv``, ``table2.csv``, ``stats.csv``,
``convergence.csv``, ``figures/*.png`` and ``report.md``.  Figures need matplotlib (the ``plots``
extra); without it the tables and report are still written and the report says why figures
are missing.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from tgpso.analysis.convergence import CONVERGENCE_COLUMNS, convergence_rows
from tgpso.analysis.load import load_comparison
from tgpso.analysis.report import ReportInputs, render_report
from tgpso.analysis.stats import STATS_COLUMNS, stats_rows
from tgpso.analysis.tables import (
    TABLE2_COLUMNS,
    TABLE3_COLUMNS,
    table2_rows,
    table3_rows,
    write_csv,
)

__all__ = ["write_comparison"]


def write_comparison(compare_dir: Path, notes: Sequence[str] = (), *, reference: str = "tgpso",
                     alpha: float = 0.05, figures: bool = True) -> dict[str, Path]:
    """Read ``compare_dir`` and write every table, figure and the report into it.

    ``notes`` are paragraphs (Markdown) added verbatim to the report's Notes section.
    ``reference`` is the method tested against all others; ``alpha`` the significance level.
    Returns the written files by name (``table3``, ``table2``, ``stats``, ``convergence``,
    ``report`` and one key per figure).  Raises ``ValueError`` naming the path of a missing or
    corrupt file or folder.
    """
    compare_dir = Path(compare_dir)
    comparison = load_comparison(compare_dir)
    table3 = table3_rows(comparison)
    table2 = table2_rows(comparison, reference)
    stats = stats_rows(comparison, reference, alpha)
    convergence = convergence_rows(comparison)
    written = {
        "table3": write_csv(compare_dir / "table3.csv", TABLE3_COLUMNS, table3),
        "table2": write_csv(compare_dir / "table2.csv", TABLE2_COLUMNS, table2),
        "stats": write_csv(compare_dir / "stats.csv", STATS_COLUMNS, stats),
        "convergence": write_csv(compare_dir / "convergence.csv", CONVERGENCE_COLUMNS,
                                 convergence),
    }
    drawn: dict[str, Path] = {}
    missing = "figures were not requested"
    if figures:
        try:
            from tgpso.analysis.figures import write_figures
        except ImportError as exc:  # the optional 'plots' extra is not installed
            missing = f"matplotlib is not installed ({exc}); pip install 'tgpso[plots]'"
        else:
            drawn = write_figures(comparison, compare_dir / "figures", reference)
            missing = ""
    inputs = ReportInputs(comparison=comparison, table3=table3, table2=table2, stats=stats,
                          convergence=convergence, figures=drawn, reference=reference,
                          alpha=alpha, missing_figures=missing)
    report = compare_dir / "report.md"
    report.write_text(render_report(inputs, compare_dir, notes), encoding="utf-8")
    return {**written, **drawn, "report": report}
