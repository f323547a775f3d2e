"""Anytime-performance figures (PNG): how far each method got at every point of the budget.

- ``anytime_<terrain>.png``: the interquartile mean over seeds of the best reward so far against
  evaluations (log axis), with a 95 % bootstrap band, one line per searching method; the
  reference optimum and the 5 % and 1 % targets as horizontal lines when known;
- ``anytime_iqm.png``: the IQM of the relative gap to the reference optimum over every run of
  every terrain with one, with a 95 % stratified-bootstrap band (strata: terrains), on a log
  axis from ``GAP_FLOOR_PERCENT``;
- ``anytime_ecdf.png``: the share of (terrain x target) pairs reached against evaluations, one
  curve per method (the empirical runtime distribution, COCO's ECDF).

Bands are drawn at up to ``POINTS`` evaluation counts, spaced evenly on the log axis, with
``anytime.CURVE_RESAMPLES`` resamples each and a generator fixed per figure and method;
ablations of the reference are dashed.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from tgpso.analysis.figures.comparison import _figure, _save, method_color
from tgpso.analysis.load import Comparison
from tgpso.analysis.paper import display_name
from tgpso.analysis.statistics import anytime as at
from tgpso.analysis.statistics import inference as inf
from tgpso.analysis.statistics.anytime_rows import pair_hits, relative_gaps, run_curve
from tgpso.analysis.statistics.convergence import searching_algorithms
from tgpso.analysis.statistics.gaps import Reference
from tgpso.analysis.statistics.stats import ABLATIONS

__all__ = ["POINTS", "plot_anytime_ecdf", "plot_anytime_iqm", "plot_anytime_terrain",
           "write_anytime_figures"]

POINTS = 40
"""Evaluation counts at which a band is drawn."""
GAP_FLOOR_PERCENT = 1e-3
"""The log axis of the gap figure starts here: smaller or negative gaps (a run beyond the
reference optimum) are drawn at it."""


def _style(algorithm: str) -> str:
    return "--" if algorithm in ABLATIONS else "-"


def _grid(length: int) -> np.ndarray:
    """Up to ``POINTS`` distinct evaluation counts in 1..length, even on a log axis."""
    return np.unique(np.round(np.geomspace(1, length, POINTS)).astype(int))


def _finite_grid(stacks: list[np.ndarray]) -> np.ndarray:
    """The drawn evaluation counts at which every run has a finite value (a run whose first
    evaluations failed has none before its first success)."""
    x = _grid(min(s.shape[1] for s in stacks))
    keep = np.all([np.all(np.isfinite(s[:, x - 1]), axis=0) for s in stacks], axis=0)
    return x[keep]


def _stack(curves: list[np.ndarray]) -> np.ndarray:
    length = max(len(c) for c in curves)
    return np.vstack([np.pad(c, (0, length - len(c)), mode="edge") for c in curves])


def plot_anytime_terrain(comparison: Comparison, terrain: str, reference: Reference | None,
                         path: Path) -> Path:
    """IQM of the best reward so far over seeds, with a 95 % bootstrap band, one terrain."""
    fig = _figure(7.5, 4.6)
    ax = fig.subplots()
    algorithms = comparison.algorithms
    for algorithm in searching_algorithms(algorithms):
        stack = _stack([run_curve(run) for run in comparison.group(terrain, algorithm)])
        x = _finite_grid([stack])
        points = stack[:, x - 1]
        low, high = at.stratified_iqm_interval(
            [points], inf.keyed_rng("anytime", terrain, algorithm), at.CURVE_RESAMPLES)
        color = method_color(algorithm, algorithms)
        ax.plot(x, at.iqm(points, axis=0), color=color, lw=1.6, ls=_style(algorithm),
                label=display_name(algorithm))
        if np.all(np.isfinite(low)):
            ax.fill_between(x, low, high, color=color, alpha=0.15, lw=0)
    if reference is not None and reference.reward > 0:
        ax.axhline(reference.reward, color="k", lw=1.0, label="reference optimum")
        for gap, style in ((0.05, ":"), (0.01, "--")):
            ax.axhline((1 - gap) * reference.reward, color="k", lw=0.8, ls=style,
                       label=f"target: {gap:.0%} gap")
        ax.set_ylim(bottom=0.8 * reference.reward, top=1.01 * reference.reward)
    ax.set_xscale("log")
    ax.set_xlabel("evaluations")
    ax.set_ylabel("best reward so far, IQM over seeds (higher is better)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="lower right", ncols=2)
    ax.set_title(f"Anytime performance on {terrain}: IQM and 95% bootstrap band over "
                 f"{len(comparison.seeds)} seeds", fontsize=10)
    return _save(fig, path)


def plot_anytime_iqm(comparison: Comparison, references: Mapping[str, Reference],
                     path: Path) -> Path:
    """IQM of the relative gap over every terrain with a reference (stratified band)."""
    terrains = [t for t in comparison.terrains if t in references and references[t].reward > 0]
    fig = _figure(7.5, 4.6)
    ax = fig.subplots()
    algorithms = comparison.algorithms
    for algorithm in searching_algorithms(algorithms):
        gaps = [relative_gaps(comparison, references, t, algorithm) for t in terrains]
        x = _finite_grid(gaps)
        strata = [g[:, x - 1] for g in gaps]
        low, high = at.stratified_iqm_interval(
            strata, inf.keyed_rng("anytime-iqm", algorithm), at.CURVE_RESAMPLES)
        color = method_color(algorithm, algorithms)
        def percent(values: np.ndarray) -> np.ndarray:
            return np.maximum(100 * values, GAP_FLOOR_PERCENT)
        ax.plot(x, percent(at.iqm(np.vstack(strata), axis=0)), color=color, lw=1.6,
                ls=_style(algorithm), label=display_name(algorithm))
        if np.all(np.isfinite(low)):
            ax.fill_between(x, percent(low), percent(high), color=color, alpha=0.15, lw=0)
    for gap in at.TARGET_GAPS:
        ax.axhline(100 * gap, color="k", lw=0.6, ls=":")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(bottom=0.5 * GAP_FLOOR_PERCENT)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("gap to the reference optimum (% of it), IQM")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper right", ncols=2)
    ax.set_title(f"IQM of the relative gap over {len(terrains)} terrains x "
                 f"{len(comparison.seeds)} seeds, 95% stratified-bootstrap band\n(dotted: the "
                 f"targets; gaps below {GAP_FLOOR_PERCENT:g}% or negative drawn at it)",
                 fontsize=9)
    return _save(fig, path)


def plot_anytime_ecdf(comparison: Comparison, references: Mapping[str, Reference],
                      path: Path) -> Path:
    """Share of (terrain x target) pairs reached against evaluations, one curve per method."""
    fig = _figure(7.5, 4.6)
    ax = fig.subplots()
    algorithms = comparison.algorithms
    pairs = 0
    for algorithm in searching_algorithms(algorithms):
        hits = pair_hits(comparison, references, algorithm)
        pairs = hits.shape[0]
        length = max(run.n_evaluations for t in comparison.terrains
                     for run in comparison.group(t, algorithm))
        x = np.arange(1, length + 1)
        ax.step(x, at.ecdf(hits, x), where="post", color=method_color(algorithm, algorithms),
                lw=1.6, ls=_style(algorithm), label=display_name(algorithm))
    ax.set_xscale("log")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("share of (terrain x target) pairs reached")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper left", ncols=2)
    gaps = ", ".join(f"{g:.1%}" for g in at.TARGET_GAPS)
    ax.set_title(f"ECDF of {pairs} (terrain x target) pairs (gaps {gaps}), "
                 f"{len(comparison.seeds)} runs each", fontsize=9)
    return _save(fig, path)


def write_anytime_figures(comparison: Comparison, references: Mapping[str, Reference],
                          out_dir: Path) -> dict[str, Path]:
    """Every anytime figure into ``out_dir``; the aggregate ones only with a reference."""
    out_dir = Path(out_dir)
    if not searching_algorithms(comparison.algorithms):
        return {}
    written = {f"anytime_{t}": plot_anytime_terrain(comparison, t, references.get(t),
                                                    out_dir / f"anytime_{t}.png")
               for t in comparison.terrains}
    if any(r.reward > 0 for r in references.values()):
        written["anytime_iqm"] = plot_anytime_iqm(comparison, references,
                                                  out_dir / "anytime_iqm.png")
        written["anytime_ecdf"] = plot_anytime_ecdf(comparison, references,
                                                    out_dir / "anytime_ecdf.png")
    return written
