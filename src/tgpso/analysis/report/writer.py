"""From a results folder to its tables, figures and report; the report is a function of the
folder's compact data alone.

- ``write_report(results_dir, out_dir)`` reads ``compare.json``, ``data/`` (see ``dataset``)
  and, when present, ``cross_terrain.csv`` and ``landscape/<terrain>/landscape.json`` (see
  ``statistics.gaps``), and writes ``table3.csv``, ``table2.csv``, ``stats.csv``,
  ``convergence.csv``, ``reseeding.csv``, ``gap.csv`` (only with a landscape),
  ``figures/*.png`` and ``report.md`` into ``out_dir``.  The same folder gives the same
  bytes (``tgpso report``).
- ``write_comparison(compare_dir)`` first exports ``data/`` from the run folders
  (``runs/``), then writes the report into the comparison folder itself.

Figures need matplotlib, a core dependency: if it cannot be imported the call fails with
``MissingDependencyError`` (the package's one way of reporting a missing package) instead of
silently writing a report without figures.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from tgpso.analysis.dataset import export_dataset, load_dataset
from tgpso.analysis.load import Comparison
from tgpso.analysis.report.notes import results_notes
from tgpso.analysis.report.render import ReportInputs, render_report
from tgpso.analysis.sensitivity_band import SENSITIVITY_COLUMNS, band_rows
from tgpso.analysis.statistics.convergence import CONVERGENCE_COLUMNS, convergence_rows
from tgpso.analysis.statistics.gaps import (
    GAP_COLUMNS,
    GAP_FILE,
    GAP_TOLERANCE,
    gap_rows,
    read_references,
)
from tgpso.analysis.statistics.reseeding import RESEED_COLUMNS, reseed_rows
from tgpso.analysis.statistics.stats import STATS_COLUMNS, stats_rows
from tgpso.analysis.statistics.tables import (
    TABLE2_COLUMNS,
    TABLE3_COLUMNS,
    table2_rows,
    table3_rows,
    write_csv,
)
from tgpso.extras import MissingDependencyError
from tgpso.results.files import write_atomic

__all__ = ["REPORT_FILES", "write_comparison", "write_report"]

REPORT_FILES = ("table3.csv", "table2.csv", "stats.csv", "convergence.csv", "reseeding.csv",
                "report.md")
"""The text files ``write_report`` writes (besides figures/*.png)."""


def _draw(comparison: Comparison, out_dir: Path, reference: str) -> dict[str, Path]:
    try:
        from tgpso.analysis.figures.comparison import write_figures
    except ImportError as exc:
        raise MissingDependencyError(
            f"figures need matplotlib, a core dependency of tgpso ({exc}); reinstall tgpso "
            "or pip install matplotlib") from exc
    return write_figures(comparison, out_dir / "figures", reference)


def write_report(results_dir: Path, out_dir: Path | None = None, *, notes: Sequence[str] = (),
                 reference: str = "tgpso", alpha: float = 0.05,
                 figures: bool = True) -> dict[str, Path]:
    """Compute every table, figure and sentence from ``results_dir`` into ``out_dir``.

    ``out_dir`` defaults to ``results_dir``; ``notes`` are extra paragraphs (Markdown) after
    the computed ones (a report with extra notes is no longer re-derivable by
    ``tgpso report``).  Returns the written files by name (``table3``, ..., ``report`` and one
    key per figure).  Raises ``ValueError`` naming a missing or corrupt file or folder.
    """
    results_dir = Path(results_dir)
    out_dir = Path(out_dir) if out_dir is not None else results_dir
    comparison = load_dataset(results_dir)
    table3 = table3_rows(comparison)
    table2 = table2_rows(comparison, reference)
    stats = stats_rows(comparison, reference, alpha)
    convergence = convergence_rows(comparison)
    reseeding = reseed_rows(comparison, reference)
    gap = gap_rows(comparison, read_references(results_dir, comparison), GAP_TOLERANCE)
    bands = band_rows(results_dir, comparison.terrains)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = {
        "table3": write_csv(out_dir / "table3.csv", TABLE3_COLUMNS, table3),
        "table2": write_csv(out_dir / "table2.csv", TABLE2_COLUMNS, table2),
        "stats": write_csv(out_dir / "stats.csv", STATS_COLUMNS, stats),
        "convergence": write_csv(out_dir / "convergence.csv", CONVERGENCE_COLUMNS,
                                 convergence),
        "reseeding": write_csv(out_dir / "reseeding.csv", RESEED_COLUMNS, reseeding),
    }
    if gap:
        written["gap"] = write_csv(out_dir / GAP_FILE, GAP_COLUMNS, gap)
    if bands:
        written["sensitivity"] = write_csv(out_dir / "sensitivity.csv", SENSITIVITY_COLUMNS,
                                           bands)
    drawn = _draw(comparison, out_dir, reference) if figures else {}
    inputs = ReportInputs(comparison=comparison, table3=table3, table2=table2, stats=stats,
                          convergence=convergence, reseeding=reseeding, figures=drawn,
                          reference=reference, alpha=alpha,
                          missing_figures="" if figures else "figures were not requested",
                          gap=gap, gap_tolerance=GAP_TOLERANCE, sensitivity=bands)
    report = out_dir / "report.md"
    all_notes = [*results_notes(results_dir, comparison.meta), *notes]
    write_atomic(report, render_report(inputs, out_dir, all_notes))
    return {**written, **drawn, "report": report}


def write_comparison(compare_dir: Path, notes: Sequence[str] = (), *, reference: str = "tgpso",
                     alpha: float = 0.05, figures: bool = True) -> dict[str, Path]:
    """Export ``data/`` from the comparison's run folders, then ``write_report`` into it.

    Returns the written files by name, ``data`` and ``runs_data`` included.
    """
    compare_dir = Path(compare_dir)
    evaluations, runs = export_dataset(compare_dir)
    written = write_report(compare_dir, compare_dir, notes=notes, reference=reference,
                           alpha=alpha, figures=figures)
    return {**written, "data": evaluations, "runs_data": runs}
