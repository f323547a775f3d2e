"""The paper's figures from a comparison folder, as PNG files.

Uses matplotlib's object API with the Agg canvas, so importing this module never changes the
caller's pyplot backend and needs no display.

- ``convergence_<terrain>.png`` (Figs 9/11/13): best fitness so far against evaluations and against
  iterations, median over seeds with an inter-quartile band; the fixed gait as a dashed line.
- ``final_reward.png`` (Fig 7): each run's best reward, box plots per method and terrain.
- ``indicator_<terrain>.png`` (Figs 8/10/12): the terrain's leading indicator of each run's best.
- ``exploration.png`` (Fig 6): the reference method's evaluations in (L, H, f), coloured by
  reward, for its median seed on each terrain.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Literal

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PathCollection
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

from tgpso.analysis.load import Comparison, Run
from tgpso.analysis.paper import (
    PAPER_FINAL_FITNESS,
    PAPER_INDICATOR_VALUES,
    PAPER_TABLE2,
    PAPER_TABLE3,
    display_name,
    leading_indicator,
)
from tgpso.analysis.statistics.convergence import CONSTANT_ALGORITHMS, median_band
from tgpso.analysis.statistics.tables import median_run

__all__ = [
    "method_color",
    "plot_convergence",
    "plot_exploration",
    "plot_final_rewards",
    "plot_indicator",
    "write_figures",
]

DPI = 110
_COLORS = {"fixed": "#7f7f7f", "pso": "#1f77b4", "gwo": "#2ca02c", "ngo-sequential": "#ff7f0e",
           "ngo": "#ffbb78", "tgpso": "#d62728", "tgpso-noreseed": "#ff9896", "cma": "#9467bd",
           "tpe": "#8c564b", "random": "#bcbd22"}
_SPARE = ("#e377c2", "#17becf", "#393b79", "#637939", "#843c39")
_BOX = ((0.0, 0.3), (0.0, 0.2), (0.5, 2.0))
"""The SPEC section 2 search box (L m, H m, f Hz), the default extent of the 3-D axes."""


def method_color(algorithm: str, algorithms: Sequence[str]) -> str:
    """A method's colour, the same in every figure (the landscape's slices too)."""
    if algorithm in _COLORS:
        return _COLORS[algorithm]
    spare = [a for a in algorithms if a not in _COLORS]
    return _SPARE[spare.index(algorithm) % len(_SPARE)]


def _figure(width: float, height: float,
            layout: Literal["constrained", "compressed", "tight"] | None = "constrained",
            ) -> Figure:
    fig = Figure(figsize=(width, height), layout=layout)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path


def _band(ax: Axes, curves: list[np.ndarray], color: str, label: str) -> None:
    x, median, q1, q3 = median_band(curves)
    ax.plot(x, median, color=color, lw=1.8, label=label)
    ax.fill_between(x, q1, q3, color=color, alpha=0.18, lw=0)


def plot_convergence(comparison: Comparison, terrain: str, path: Path) -> Path:
    """Best fitness so far against evaluations (left) and iterations (right), one terrain."""
    fig = _figure(11.0, 4.2)
    by_evals, by_iters = fig.subplots(1, 2)
    algorithms = comparison.algorithms
    for algorithm in algorithms:
        runs = comparison.group(terrain, algorithm)
        color, name = method_color(algorithm, algorithms), display_name(algorithm)
        if algorithm in CONSTANT_ALGORITHMS:
            level = float(np.median([run.best_so_far()[-1] for run in runs]))
            for ax in (by_evals, by_iters):
                ax.axhline(level, color=color, ls="--", lw=1.4, label=f"{name} (constant)")
            continue
        _band(by_evals, [run.best_so_far() for run in runs], color, name)
        _band(by_iters, [run.best_per_iteration() for run in runs], color, name)
        paper = PAPER_FINAL_FITNESS.get(terrain, {}).get(algorithm)
        if paper is not None:
            end = max(run.n_evaluations for run in runs)
            by_evals.plot([end], [paper], marker="D", mfc="none", mec=color, ms=7, ls="none")
    by_evals.set_xlabel("evaluations")
    by_iters.set_xlabel("iteration (1-based)")
    for ax in (by_evals, by_iters):
        ax.set_ylabel("best fitness so far  (exp(-2.5 reward), lower is better)")
        ax.grid(alpha=0.3)
    handles, labels = by_evals.get_legend_handles_labels()
    if any(terrain in PAPER_FINAL_FITNESS and a in PAPER_FINAL_FITNESS[terrain]
           for a in algorithms):
        handles.append(Line2D([], [], marker="D", mfc="none", mec="k", ls="none"))
        labels.append("paper's final fitness")
    by_iters.legend(handles, labels, fontsize=8, loc="upper right")
    fig.suptitle(f"Convergence on {terrain}: median and inter-quartile band over "
                 f"{len(comparison.seeds)} seeds")
    return _save(fig, path)


def _boxes(ax: Axes, positions: Sequence[float], samples: Sequence[np.ndarray],
           colors: Sequence[str], width: float) -> None:
    parts = ax.boxplot([np.asarray(s)[np.isfinite(s)] for s in samples], positions=positions,
                       widths=width, patch_artist=True, showfliers=False,
                       medianprops={"color": "k"})
    for patch, color in zip(parts["boxes"], colors, strict=True):
        patch.set_facecolor(color)
        patch.set_alpha(0.55)
    rng = np.random.default_rng(0)  # fixed jitter: the figure is reproducible
    for pos, sample, color in zip(positions, samples, colors, strict=True):
        jitter = rng.uniform(-width / 4, width / 4, len(sample))
        ax.plot(pos + jitter, sample, "o", ms=3, color=color, mec="k", mew=0.4)


def plot_final_rewards(comparison: Comparison, path: Path) -> Path:
    """Each run's best reward: box plots over seeds per method, grouped by terrain (Fig 7)."""
    algorithms, terrains = comparison.algorithms, comparison.terrains
    fig = _figure(max(6.0, 2.2 * len(terrains) + 2.0), 4.4)
    ax = fig.subplots()
    width = 0.8 / len(algorithms)
    offsets = (np.arange(len(algorithms)) - (len(algorithms) - 1) / 2) * width
    colors = [method_color(a, algorithms) for a in algorithms]
    for t_index, terrain in enumerate(terrains):
        samples = [np.asarray([r.best_reward for r in comparison.group(terrain, a)])
                   for a in algorithms]
        positions = list(t_index + offsets)
        _boxes(ax, positions, samples, colors, width * 0.8)
        for pos, algorithm in zip(positions, algorithms, strict=True):
            cell = PAPER_TABLE3.get((terrain, algorithm))
            if cell is not None:
                ax.plot([pos], [cell.reward], "kx", ms=7, mew=1.8)
    ax.set_xticks(range(len(terrains)), terrains)
    ax.set_ylabel("best reward of each run (higher is better)")
    ax.grid(axis="y", alpha=0.3)
    handles = [Line2D([], [], color=c, lw=6, alpha=0.55) for c in colors]
    handles.append(Line2D([], [], color="k", marker="x", ls="none", mew=1.8))
    ax.legend(handles, [*map(display_name, algorithms), "paper (Table 3)"], fontsize=8,
              ncols=min(len(handles), 6), loc="lower center", bbox_to_anchor=(0.5, 1.0))
    ax.set_title(f"Final reward per method ({len(comparison.seeds)} seeds)", pad=30)
    return _save(fig, path)


def plot_indicator(comparison: Comparison, terrain: str, path: Path) -> Path:
    """The terrain's leading indicator of each run's best, per method (Figs 8/10/12)."""
    indicator = leading_indicator(terrain)
    algorithms = comparison.algorithms
    fig = _figure(max(5.0, 1.1 * len(algorithms) + 1.5), 4.0)
    ax = fig.subplots()
    samples = [np.asarray([r.best_value(indicator.key) for r in comparison.group(terrain, a)])
               for a in algorithms]
    colors = [method_color(a, algorithms) for a in algorithms]
    _boxes(ax, list(range(len(algorithms))), samples, colors, 0.6)
    quoted = PAPER_INDICATOR_VALUES.get(terrain, {})
    label: str | None = "paper (quoted in its text)"
    for index, algorithm in enumerate(algorithms):
        if algorithm in quoted:
            ax.plot([index], [quoted[algorithm]], "kx", ms=8, mew=1.8, ls="none", label=label)
            label = None
    ax.set_xticks(range(len(algorithms)), [display_name(a) for a in algorithms])
    better = "higher" if indicator.higher_is_better else "lower"
    ax.set_ylabel(f"{indicator.label} ({better} is better)")
    ax.grid(axis="y", alpha=0.3)
    if label is None:
        ax.legend(fontsize=8)
    ax.set_title(f"{terrain}: {indicator.label} of each run's best")
    return _save(fig, path)


def _explore_axes(fig: Figure, position: int, total: int, run: Run, norm: Normalize,
                  paper: tuple[float, float, float] | None) -> PathCollection:
    ax = fig.add_subplot(1, total, position, projection="3d", computed_zorder=False)
    lhf = [run.column(c) for c in ("step_length_m", "step_height_m", "step_frequency_hz")]
    failed = run.columns["failed"]
    ok = ~failed
    points = ax.scatter(*(v[ok] for v in lhf), c=run.column("reward")[ok], cmap="viridis",
                        norm=norm, s=14, depthshade=False)
    if failed.any():
        ax.scatter(*(v[failed] for v in lhf), c="0.6", marker="x", s=14, label="failed")
    best = [run.best_value(c) for c in ("step_length_m", "step_height_m", "step_frequency_hz")]
    ax.scatter(*([b] for b in best), c="red", marker="*", s=180, edgecolors="k", label="best")
    if paper is not None:
        ax.scatter(*([p] for p in paper), c="none", marker="D", s=60, edgecolors="k",
                   label="paper optimum")
    for setter, (low, high), values in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), _BOX, lhf,
                                           strict=True):
        setter(min(low, np.nanmin(values)), max(high, np.nanmax(values)))
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax.set_xlabel("L (m)")
    ax.set_ylabel("H (m)")
    ax.set_zlabel("f (Hz)")
    ax.set_box_aspect(None, zoom=0.85)  # leaves room for the z label
    ax.set_title(f"{run.terrain} (seed {run.seed}, {run.n_evaluations} evaluations)")
    ax.legend(fontsize=7, loc="upper left")
    return points


def plot_exploration(comparison: Comparison, path: Path, reference: str = "tgpso") -> Path:
    """The reference method's evaluations in (L, H, f) coloured by reward, median seed (Fig 6)."""
    terrains = comparison.terrains
    runs = [median_run(comparison.group(t, reference)) for t in terrains]
    rewards = np.concatenate([run.column("reward")[~run.columns["failed"]] for run in runs])
    finite = rewards[np.isfinite(rewards)]
    norm = Normalize(float(finite.min()), float(finite.max())) if finite.size else None
    fig = _figure(4.6 * len(terrains) + 0.8, 4.9, layout=None)
    fig.subplots_adjust(left=0.02, right=0.9, bottom=0.04, top=0.86, wspace=0.08)
    points: PathCollection | None = None
    for position, run in enumerate(runs, start=1):
        paper = PAPER_TABLE2.get(run.terrain) if reference == "tgpso" else None
        gait = None if paper is None else (paper.step_length_m, paper.step_height_m,
                                           paper.step_frequency_hz)
        points = _explore_axes(fig, position, len(runs), run, norm or Normalize(0, 1), gait)
    if points is None:
        raise ValueError("exploration figure: no runs to draw")
    fig.colorbar(points, cax=fig.add_axes((0.92, 0.15, 0.012, 0.6)), label="reward")
    fig.suptitle(f"{display_name(reference)} exploration of (L, H, f), median seed per terrain")
    return _save(fig, path)


def write_figures(comparison: Comparison, out_dir: Path,
                  reference: str = "tgpso") -> dict[str, Path]:
    """Write every figure into ``out_dir``; keys name the figures (e.g. ``convergence_rock``)."""
    out_dir = Path(out_dir)
    written: dict[str, Path] = {}
    for terrain in comparison.terrains:
        written[f"convergence_{terrain}"] = plot_convergence(
            comparison, terrain, out_dir / f"convergence_{terrain}.png")
    written["final_reward"] = plot_final_rewards(comparison, out_dir / "final_reward.png")
    for terrain in comparison.terrains:
        written[f"indicator_{terrain}"] = plot_indicator(
            comparison, terrain, out_dir / f"indicator_{terrain}.png")
    if reference in comparison.algorithms:
        written["exploration"] = plot_exploration(comparison, out_dir / "exploration.png",
                                                  reference)
    return written
