"""Local maxima of a grid of rewards, plateaus counted once.

The rule (``local_maxima``):

- neighbours are the 26-neighbourhood in 3-D (every point of the 3 x 3 x 3 block around a
  point but itself; 8 in 2-D, 3**n - 1 in n-D), clipped at the edges of the grid;
- values are *equal* when they differ by at most ``tol`` (default ``EQUAL_TOL`` = 1e-9): a
  robot that stands still scores the same reward in every such cell up to the 16th digit
  (e.g. 0.19999999993085257 and ...368 on dry sand), and physics that differs gives rewards
  apart by 1e-6 or more;
- a *plateau* is a connected set (in that neighbourhood) of points not below any neighbour by
  more than ``tol``; a single point is a plateau of one; its value is its highest;
- a plateau is a local maximum when every neighbour of it outside it is lower by more than
  ``tol``; a plateau with no neighbour outside (a constant grid) is one maximum, the global
  one;
- a plateau made only of failed evaluations (``failed``; their reward is 0, the lowest a
  reward can be) counts only when it is the global best, i.e. when nothing walked;
- NaN counts as lower than every number and is never a maximum.

Each maximum is reported once, at the first point of its plateau in C order, with the
plateau's size; the list runs from the highest value down (ties: C order).  Pure NumPy/SciPy
(``scipy.ndimage``: ``maximum_filter`` finds the points not below any neighbour, ``label``
joins them into plateaus).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy  # scipy.ndimage loads on first use, not when the CLI starts

__all__ = ["EQUAL_TOL", "Maximum", "local_maxima"]

EQUAL_TOL = 1e-9
"""Rewards closer than this are equal (floating-point noise of one physical outcome)."""


@dataclass(frozen=True)
class Maximum:
    """One local maximum: where its plateau starts (grid indices), its value and size."""

    index: tuple[int, ...]
    value: float
    size: int
    """Grid points in the plateau (1 for a strict peak)."""


def _expanded(box: tuple[slice, ...], shape: tuple[int, ...]) -> tuple[slice, ...]:
    return tuple(slice(max(s.start - 1, 0), min(s.stop + 1, n))
                 for s, n in zip(box, shape, strict=True))


def local_maxima(values: np.ndarray, failed: np.ndarray | None = None,
                 tol: float = EQUAL_TOL) -> list[Maximum]:
    """The local maxima of ``values`` (any dimension >= 1) by the rule in the module doc.

    ``failed`` (same shape, bool) marks failed evaluations.  Raises ``ValueError`` for an empty
    grid, a ``failed`` mask of another shape or a negative ``tol``."""
    grid = np.asarray(values, dtype=float)
    if grid.size == 0:
        raise ValueError("local maxima: the grid is empty")
    if failed is not None and np.shape(failed) != grid.shape:
        raise ValueError(f"local maxima: failed mask has shape {np.shape(failed)}, values "
                         f"{grid.shape}")
    if not tol >= 0:
        raise ValueError(f"local maxima: tol must be >= 0, got {tol}")
    grid = np.where(np.isnan(grid), -np.inf, grid)
    footprint = np.ones((3,) * grid.ndim, dtype=bool)
    # mode="nearest" repeats edge values, which are the edge point's own neighbours: the
    # filter is the maximum over the neighbourhood clipped at the edges
    top = (grid >= scipy.ndimage.maximum_filter(grid, footprint=footprint, mode="nearest") - tol)
    top &= np.isfinite(grid)
    labels, _ = scipy.ndimage.label(top, structure=footprint)
    best = float(grid.max())
    found: list[tuple[float, int, Maximum]] = []
    for number, box in enumerate(scipy.ndimage.find_objects(labels), start=1):
        if box is None:
            continue
        near = _expanded(box, grid.shape)
        plateau = labels[near] == number
        value = float(grid[near][plateau].max())
        ring = scipy.ndimage.binary_dilation(plateau, structure=footprint) & ~plateau
        if np.any(grid[near][ring] >= value - tol):  # an equal neighbour below a higher one
            continue
        if failed is not None and np.all(np.asarray(failed)[near][plateau]) and value < best:
            continue
        first = tuple(int(i) + s.start for i, s in zip(np.argwhere(plateau)[0], near,
                                                       strict=True))
        flat = int(np.ravel_multi_index(first, grid.shape))
        found.append((-value, flat, Maximum(first, value, int(plateau.sum()))))
    return [m for _, _, m in sorted(found, key=lambda t: (t[0], t[1]))]
