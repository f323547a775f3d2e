"""Pictures that explain a landscape's optimum: slices of the grid through it, as PNG files.

One PNG per quantity (``landscape_<column>.png`` in ``DIR/figures/``): the reward, the three
objective scores (speed, stability, efficiency), the cost of transport and the stance
sinkage, each as two panels: over (L, f) at the grid's H nearest the optimum's, and over
(L, H) at the grid's f nearest the optimum's.  The reference optimum is a star (projected onto
the slice), failed grid points are crosses, and with a compare/reproduce results folder each
method's best gaits on the terrain (one marker shape per method, every seed) are drawn too,
also projected.  Reads the landscape folder (and the results folder's data/) only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from tgpso.analysis.dataset import load_dataset
from tgpso.analysis.figures.comparison import method_color
from tgpso.analysis.landscape_load import Landscape, load_landscape
from tgpso.analysis.paper import display_name

__all__ = ["QUANTITIES", "method_bests", "plot_slices", "write_landscape_figures"]

DPI = 110
QUANTITIES: tuple[tuple[str, str, float], ...] = (
    ("reward", "reward F", 1.0),
    ("speed_score", "speed score", 1.0),
    ("stability_score", "stability score", 1.0),
    ("efficiency_score", "efficiency score", 1.0),
    ("cot", "cost of transport", 1.0),
    ("sinkage_m", "mean stance sinkage (mm)", 1e3),
)
"""(column, label, factor to the label's unit) of each figure."""
_MARKERS = ("o", "s", "^", "v", "D", "P", "X", "<", ">", "h")
Points = Mapping[str, np.ndarray]
"""Method -> (n, 3) array of its runs' best gaits (L m, H m, f Hz)."""


def method_bests(results_dir: Path, terrain: str) -> dict[str, np.ndarray]:
    """Each method's best gaits (one per seed) on ``terrain`` in a results folder."""
    comparison = load_dataset(results_dir)
    if terrain not in comparison.terrains:
        raise ValueError(f"{results_dir}: no runs on terrain {terrain!r} (it has "
                         f"{', '.join(comparison.terrains)})")
    keys = ("step_length_m", "step_height_m", "step_frequency_hz")
    return {a: np.array([[run.best_value(k) for k in keys]
                         for run in comparison.group(terrain, a)])
            for a in comparison.algorithms}


def _nearest(axis: np.ndarray, value: float) -> int:
    return int(np.argmin(np.abs(axis - value)))


def _panel(ax: Axes, x: np.ndarray, y: np.ndarray, values: np.ndarray, failed: np.ndarray,
           norm: Normalize, optimum: tuple[float, float]) -> None:
    mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(values.T), shading="nearest",
                         cmap="viridis", norm=norm)
    xx, yy = np.meshgrid(x, y, indexing="ij")
    if failed.any():
        ax.plot(xx[failed], yy[failed], "x", color="0.85", ms=5, mew=1.2, ls="none",
                label="failed")
    ax.plot([optimum[0]], [optimum[1]], "*", color="red", mec="k", ms=16, ls="none",
            label="reference optimum", clip_on=False, zorder=5)
    ax.set(xlim=(x[0], x[-1]), ylim=(y[0], y[-1]))
    ax.figure.colorbar(mesh, ax=ax)


def _methods(ax: Axes, points: Points, columns: tuple[int, int]) -> None:
    algorithms = list(points)
    for number, (algorithm, gaits) in enumerate(points.items()):
        ax.plot(gaits[:, columns[0]], gaits[:, columns[1]], _MARKERS[number % len(_MARKERS)],
                ms=6, mfc=method_color(algorithm, algorithms), mec="k", mew=0.6, ls="none",
                alpha=0.85, label=display_name(algorithm), clip_on=False, zorder=4)


def plot_slices(land: Landscape, column: str, label: str, factor: float, path: Path,
                points: Points | None = None) -> Path:
    """Two slices of ``column`` through the reference optimum (see the module doc)."""
    lengths, heights, freqs = land.axes
    best = land.best_gait()
    j, k = _nearest(heights, best[1]), _nearest(freqs, best[2])
    values, failed = land.grid(column) * factor, land.grid("failed") > 0
    slices = (values[:, j, :], values[:, :, k])
    finite = np.concatenate([s[np.isfinite(s)] for s in slices])
    norm = Normalize(float(finite.min()), float(finite.max())) if finite.size else Normalize()
    fig = Figure(figsize=(11.5, 5.0), layout="constrained")
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    _panel(left, lengths, freqs, slices[0], failed[:, j, :], norm, (best[0], best[2]))
    _panel(right, lengths, heights, slices[1], failed[:, :, k], norm, (best[0], best[1]))
    if points:
        _methods(left, points, (0, 2))
        _methods(right, points, (0, 1))
    left.set(xlabel="step length L (m)", ylabel="step frequency f (Hz)",
             title=f"over (L, f) at H = {heights[j]:.3f} m (optimum {best[1]:.3f} m)")
    right.set(xlabel="step length L (m)", ylabel="step height H (m)",
              title=f"over (L, H) at f = {freqs[k]:.2f} Hz (optimum {best[2]:.2f} Hz)")
    handles, labels = right.get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="outside lower center", markerscale=0.7,
               ncols=min(len(labels), 6))
    reward = float(land.summary["best"]["reward"])
    fig.suptitle(f"{land.summary.get('terrain', '')}: {label} through the reference optimum "
                 f"(L {best[0]:.3f} m, H {best[1]:.3f} m, f {best[2]:.2f} Hz, reward "
                 f"{reward:.4f})" + ("\nmarkers: each method's best gaits, projected onto the "
                                     "slice" if points else ""))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path


def write_landscape_figures(folder: Path, results: Path | None = None,
                            quantities: Sequence[tuple[str, str, float]] = QUANTITIES,
                            ) -> dict[str, Path]:
    """Every figure of a landscape folder into ``folder/figures``; keys name them."""
    folder = Path(folder)
    land = load_landscape(folder)
    points = (method_bests(results, str(land.summary["terrain"]))
              if results is not None else None)
    return {f"landscape_{c}": plot_slices(land, c, label, factor,
                                          folder / "figures" / f"landscape_{c}.png", points)
            for c, label, factor in quantities}
