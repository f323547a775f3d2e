"""The surface a force ground's pads press on: height and gradient under a pad, compiled.

The soil engine (``tgpso.sim.soil_engine``) needs, every step and for every pad over soil,
the undisturbed surface's height h(x, y) and its gradient (dh/dx, dh/dy) under the pad (the
normal is (-dh/dx, -dh/dy, 1) / |.|).  ``surface_row`` packs a patch's shape
(``tgpso.ground.relief.PatchShape``) into a row of floats (``SURFACE_NAMES``) and its relief
heights into a flat array; ``surface_at`` (numba) reads them back:

- ``LEVEL``: a flat patch at z = 0, today's scene: h = 0, gradient 0 (the engine then takes
  the level law's path, so flat ground computes exactly what it did);
- ``PLANE``: the patch's inclined plane through (x_ref, 0, z_ref), analytically:
  h = z_ref + a (x - x_ref) + b y with a, b the tangents of the slope and cross slope;
- ``RELIEF``: that plane plus the relief grid (``relief.ReliefGrid``, the grid the rigid
  ground's height field is written from), bilinear as ``ReliefGrid.at`` (0 before the grid,
  the staircase's rise after it, the edge rows beside it) and the gradient of the bilinear
  patch (0 where the relief is constant: before, after and beside the grid).

So the soil sees the surface that ``GroundLayout.surface_height_m`` (and with it the signals'
``ground_height_m``) reports.  Pure functions; no MuJoCo.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tgpso.ground.relief import PatchShape

__all__ = ["LEVEL", "PLANE", "RELIEF", "SURFACE_NAMES", "SURFACE_WIDTH", "surface_at",
           "surface_row"]

SURFACE_NAMES = ("kind", "x_ref_m", "z_ref_m", "slope_tan", "cross_slope_tan", "grid_x0_m",
                 "grid_y0_m", "grid_dx_m", "grid_dy_m", "grid_nx", "grid_ny", "rise_after_m")
"""Layout of a patch's surface row (``surface_row``)."""
SURFACE_WIDTH = len(SURFACE_NAMES)
LEVEL, PLANE, RELIEF = 0.0, 1.0, 2.0
"""The row's ``kind``: flat at z = 0, an inclined plane, a plane with relief."""


def surface_row(shape: PatchShape | None) -> tuple[np.ndarray, np.ndarray]:
    """(row, heights) of a patch: the ``SURFACE_NAMES`` row and its relief heights (ny x nx,
    C order, empty without relief).  ``None`` (a layout that is flat everywhere) and a flat
    patch at z = 0 are ``LEVEL``."""
    row = np.zeros(SURFACE_WIDTH)
    if shape is None or (shape.surface.is_flat and shape.z_ref_m == 0.0):
        return row, np.zeros(0)
    s = shape.surface
    row[0:5] = (PLANE, shape.x_ref_m, shape.z_ref_m, math.tan(math.radians(s.slope_deg)),
                math.tan(math.radians(s.cross_slope_deg)))
    grid = shape.relief
    if grid is None:
        return row, np.zeros(0)
    ny, nx = grid.heights_m.shape
    row[0] = RELIEF
    row[5:12] = (grid.x0_m, grid.y0_m, grid.dx_m, grid.dy_m, nx, ny, grid.rise_after_m)
    return row, np.ascontiguousarray(grid.heights_m, dtype=np.float64).ravel()


@njit(cache=True)
def surface_at(row: np.ndarray, heights: np.ndarray, x: float, y: float
               ) -> tuple[float, float, float]:
    """(h, dh/dx, dh/dy) of the surface ``row`` (with its relief ``heights``) at (x, y) (m)."""
    if row[0] == LEVEL:
        return 0.0, 0.0, 0.0
    a, b = row[3], row[4]
    h = row[2] + a * (x - row[1]) + b * y
    if row[0] != RELIEF:
        return h, a, b
    x0, y0, dx, dy = row[5], row[6], row[7], row[8]
    nx, ny = int(row[9]), int(row[10])
    x1 = x0 + dx * (nx - 1)
    if x < x0:
        return h, a, b
    if x > x1:
        return h + row[11], a, b
    y1 = y0 + dy * (ny - 1)
    u = min(max((x - x0) / dx, 0.0), nx - 1.0)
    v = min(max((y - y0) / dy, 0.0), ny - 1.0)
    i = min(int(u), nx - 2)  # u, v >= 0: truncation is the floor
    j = min(int(v), ny - 2)
    fu, fv = u - i, v - j
    h00, h01 = heights[j * nx + i], heights[j * nx + i + 1]
    h10, h11 = heights[(j + 1) * nx + i], heights[(j + 1) * nx + i + 1]
    relief = (h00 * (1 - fu) + h01 * fu) * (1 - fv) + (h10 * (1 - fu) + h11 * fu) * fv
    gx = ((h01 - h00) * (1 - fv) + (h11 - h10) * fv) / dx
    gy = 0.0
    if y0 <= y <= y1:
        gy = ((h10 - h00) * (1 - fu) + (h11 - h01) * fu) / dy
    return h + relief, a + gx, b + gy
