"""Pictures that explain a landscape's optimum: slices of the grid through it, as PNG files.

One PNG per quantity (``landscape_<column>.png`` in ``DIR/figures/``): the reward, the three
objective scores (speed, stability, efficiency), the cost of transport and the stance
sinkage, each as two panels: over (L, f) at the grid's H nearest the optimum's, and over
(L, H) at the grid's f nearest the optimum's; each panel's title names the plane drawn and
where the optimum lies, and its colour bar the quantity.  The reference optimum is a filled
star when it lies in the drawn plane, and a hollow star (its projection) when it lies off it
(a polished optimum between grid planes, or a coarse grid), so it never marks a cell whose
value it does not have.  Failed grid points are crosses, and with a compare/reproduce results
folder each method's best gaits on the terrain (one marker shape per method, every seed) are
drawn too, projected.  Reads the landscape folder (and the results folder's data/) only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from tgpso.analysis.dataset import load_dataset
from tgpso.analysis.figures.comparison import method_color
from tgpso.analysis.landscape_load import Landscape, load_landscape
from tgpso.analysis.paper import display_name

__all__ = ["QUANTITIES", "Plane", "method_bests", "plot_slices", "slice_figure", "slice_plane",
           "write_landscape_figures"]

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


@dataclass(frozen=True)
class Plane:
    """The grid plane a slice draws: its index and value on the cut axis, and whether the
    optimum (``optimum``, on the same axis) lies in it."""

    index: int
    value: float
    optimum: float
    on_plane: bool

    def describe(self, name: str, unit: str, digits: int) -> str:
        """Two title lines: the plane drawn, and where the optimum lies relative to it."""
        at = f"at {name} = {self.value:.{digits}f} {unit}"
        if self.on_plane:
            return f"{at}\nthe optimum's plane (filled star: the optimum)"
        return (f"{at}, the grid plane nearest the optimum\noptimum at {name} = "
                f"{self.optimum:.{digits}f} {unit}, off this plane (hollow star: its projection)")


def slice_plane(axis: np.ndarray, optimum: float) -> Plane:
    """The grid plane of ``axis`` nearest ``optimum``; in it when equal to within 1e-9 of the
    axis' span (grid values are written exactly; a polished optimum falls between planes)."""
    index = int(np.argmin(np.abs(axis - optimum)))
    value = float(axis[index])
    span = float(axis[-1] - axis[0]) if len(axis) > 1 else 1.0
    return Plane(index, value, float(optimum), abs(value - optimum) <= 1e-9 * abs(span))


def _panel(ax: Axes, x: np.ndarray, y: np.ndarray, values: np.ndarray, failed: np.ndarray,
           norm: Normalize, optimum: tuple[float, float], on_plane: bool, label: str) -> None:
    mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(values.T), shading="nearest",
                         cmap="viridis", norm=norm)
    xx, yy = np.meshgrid(x, y, indexing="ij")
    if failed.any():
        ax.plot(xx[failed], yy[failed], "x", color="0.85", ms=5, mew=1.2, ls="none",
                label="failed")
    if on_plane:
        ax.plot([optimum[0]], [optimum[1]], "*", color="red", mec="k", ms=16, ls="none",
                label="reference optimum (in this plane)", clip_on=False, zorder=5)
    else:
        ax.plot([optimum[0]], [optimum[1]], "*", mfc="none", mec="red", mew=1.6, ms=16,
                ls="none", label="reference optimum, projected (off this plane)",
                clip_on=False, zorder=5)
    ax.set(xlim=(x[0], x[-1]), ylim=(y[0], y[-1]))
    ax.figure.colorbar(mesh, ax=ax, label=label)


def _methods(ax: Axes, points: Points, columns: tuple[int, int]) -> None:
    algorithms = list(points)
    for number, (algorithm, gaits) in enumerate(points.items()):
        ax.plot(gaits[:, columns[0]], gaits[:, columns[1]], _MARKERS[number % len(_MARKERS)],
                ms=6, mfc=method_color(algorithm, algorithms), mec="k", mew=0.6, ls="none",
                alpha=0.85, label=display_name(algorithm), clip_on=False, zorder=4)


def slice_figure(land: Landscape, column: str, label: str, factor: float,
                 points: Points | None = None) -> Figure:
    """Two slices of ``column`` through the reference optimum (see the module doc)."""
    lengths, heights, freqs = land.axes
    best = land.best_gait()
    at_h, at_f = slice_plane(heights, best[1]), slice_plane(freqs, best[2])
    j, k = at_h.index, at_f.index
    values, failed = land.grid(column) * factor, land.grid("failed") > 0
    slices = (values[:, j, :], values[:, :, k])
    finite = np.concatenate([s[np.isfinite(s)] for s in slices])
    norm = Normalize(float(finite.min()), float(finite.max())) if finite.size else Normalize()
    fig = Figure(figsize=(11.5, 5.4), layout="constrained")
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    _panel(left, lengths, freqs, slices[0], failed[:, j, :], norm, (best[0], best[2]),
           at_h.on_plane, label)
    _panel(right, lengths, heights, slices[1], failed[:, :, k], norm, (best[0], best[1]),
           at_f.on_plane, label)
    if points:
        _methods(left, points, (0, 2))
        _methods(right, points, (0, 1))
    left.set(xlabel="step length L (m)", ylabel="step frequency f (Hz)")
    left.set_title(f"over (L, f) {at_h.describe('H', 'm', 3)}", fontsize=9)
    right.set(xlabel="step length L (m)", ylabel="step height H (m)")
    right.set_title(f"over (L, H) {at_f.describe('f', 'Hz', 2)}", fontsize=9)
    legend: dict[str, Any] = {}
    for ax in (left, right):  # each panel may mark the optimum differently
        for handle, name in zip(*ax.get_legend_handles_labels(), strict=True):
            legend.setdefault(name, handle)
    fig.legend(list(legend.values()), list(legend), fontsize=8, loc="outside lower center",
               markerscale=0.7, ncols=min(len(legend), 6))
    reward = float(land.summary["best"]["reward"])
    fig.suptitle(f"{land.summary.get('terrain', '')}: {label} through the reference optimum "
                 f"(L {best[0]:.3f} m, H {best[1]:.3f} m, f {best[2]:.2f} Hz, reward "
                 f"{reward:.4f})" + ("\nmarkers: each method's best gaits, projected onto the "
                                     "slice" if points else ""))
    return fig


def plot_slices(land: Landscape, column: str, label: str, factor: float, path: Path,
                points: Points | None = None) -> Path:
    """``slice_figure`` as a PNG at ``path``."""
    fig = slice_figure(land, column, label, factor, points)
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
