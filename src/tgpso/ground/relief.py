"""Heights of a ground layout's surfaces: inclined planes, and relief grids on them.

Each patch's surface is an inclined plane (``Surface.slope_deg`` along x, ``cross_slope_deg``
along y) plus, where the surface has relief (roughness, steps, obstacles), a grid of heights
over a bounded region of the patch (``ReliefGrid``; a MuJoCo height field in the scene).  The
planes join at the patch boundaries (y = 0), and the whole layout is shifted so that the
surface passes through the origin, where the robot stands.

Relief region: the patch's x range cut to [``RELIEF_START_M``, ``RELIEF_STOP_M``] (from
behind the standing robot, whose feet reach 0.83 m either way, to where no evaluation walks),
``RELIEF_HALF_WIDTH_M`` to either side.  Roughness fades in and out over one wavelength at the
region's ends so the grid meets the plane; a staircase's first riser is at ``STEPS_START_M``
(or the region's start, if later: the robot starts on a landing) and it leaves its
accumulated rise to the rest of the patch and to the patches after it; obstacles stay inside
the region and off the standing robot's footprint (``START_PAD_HALF_M``).  Pure NumPy; the
same surface gives the same heights.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from tgpso.ground.surface import Surface

__all__ = [
    "RELIEF_HALF_WIDTH_M",
    "RELIEF_START_M",
    "RELIEF_STOP_M",
    "START_PAD_HALF_M",
    "STEPS_START_M",
    "PatchShape",
    "ReliefGrid",
    "plane_axes",
    "relief_grid",
]

RELIEF_START_M = -1.0
"""Where relief may start along x (m): behind the standing robot's rear feet."""
STEPS_START_M = 0.9
"""A staircase's first riser, just ahead of the standing robot's front feet (m)."""
START_PAD_HALF_M = 0.95
"""No obstacle on the square |x|, |y| <= this (m): where the robot stands at the start."""
RELIEF_STOP_M = 9.0
"""The far end of an open-ended patch's relief (m): past every protocol's walk."""
RELIEF_HALF_WIDTH_M = 2.0
"""Half width of a relief region (m), across the walk."""
_OBSTACLE_SIDE_M = (0.1, 0.3)
_OBSTACLE_HEIGHT_SHARE = (0.5, 1.0)


def _slopes(surface: Surface) -> tuple[float, float]:
    return (math.tan(math.radians(surface.slope_deg)),
            math.tan(math.radians(surface.cross_slope_deg)))


def plane_axes(surface: Surface) -> np.ndarray:
    """(3, 3) rotation whose columns are the plane's x tangent, y tangent and normal.

    The y tangent has no x component, so a box of these axes ends in lines x = const on its
    top face (patches join along y); the x tangent is then the normal's cross with it."""
    a, b = _slopes(surface)
    normal = np.array([-a, -b, 1.0]) / math.sqrt(1.0 + a * a + b * b)
    t_y = np.array([0.0, 1.0, b]) / math.sqrt(1.0 + b * b)
    t_x = np.cross(t_y, normal)
    return np.column_stack([t_x, t_y, normal])


@dataclass(frozen=True, eq=False)
class ReliefGrid:
    """Relief heights (m, above the plane) on a regular grid: row j at y0 + j dy, column i at
    x0 + i dx; beyond the last column the relief is ``rise_after_m`` (a staircase's rise)."""

    x0_m: float
    y0_m: float
    dx_m: float
    dy_m: float
    heights_m: np.ndarray
    """(ny, nx)."""
    rise_after_m: float

    @property
    def x1_m(self) -> float:
        return self.x0_m + self.dx_m * (self.heights_m.shape[1] - 1)

    @property
    def y1_m(self) -> float:
        return self.y0_m + self.dy_m * (self.heights_m.shape[0] - 1)

    def at(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Relief at each (x, y) (m): bilinear inside the grid, 0 before it, ``rise_after_m``
        after it, the edge rows beside it."""
        x, y = np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float)
        ny, nx = self.heights_m.shape
        u = np.clip((x - self.x0_m) / self.dx_m, 0.0, nx - 1.0)
        v = np.clip((y - self.y0_m) / self.dy_m, 0.0, ny - 1.0)
        i = np.minimum(np.floor(u).astype(int), nx - 2)
        j = np.minimum(np.floor(v).astype(int), ny - 2)
        fu, fv = u - i, v - j
        h = self.heights_m
        inside = ((h[j, i] * (1 - fu) + h[j, i + 1] * fu) * (1 - fv)
                  + (h[j + 1, i] * (1 - fu) + h[j + 1, i + 1] * fu) * fv)
        return np.where(x < self.x0_m, 0.0, np.where(x > self.x1_m, self.rise_after_m, inside))


def _grid_spacing_m(surface: Surface) -> float:
    if surface.roughness_rms_m > 0:
        return float(np.clip(surface.roughness_wavelength_m / 8.0, 0.02, 0.04))
    return 0.02


def _roughness(surface: Surface, ny: int, nx: int, dy: float, dx: float) -> np.ndarray:
    """Band-limited noise of rms ``roughness_rms_m``: white noise, Gaussian low-pass at
    spatial frequency 1 / wavelength (numpy FFT), scaled to the rms."""
    rng = np.random.default_rng([surface.seed, 0])
    noise = rng.standard_normal((ny, nx))
    kx = np.fft.rfftfreq(nx, dx)
    ky = np.fft.fftfreq(ny, dy)
    k2 = kx[None, :] ** 2 + ky[:, None] ** 2
    filtered = np.fft.irfft2(np.fft.rfft2(noise) * np.exp(-0.5 * k2 * surface.roughness_wavelength_m
                                                           ** 2), s=(ny, nx))
    std = float(np.std(filtered))
    return filtered * (surface.roughness_rms_m / std) if std > 0 else filtered


def _fade(x: np.ndarray, x0: float, x1: float, width: float) -> np.ndarray:
    """1 inside, smooth ramps to 0 over ``width`` at both ends."""
    t = np.clip(np.minimum(x - x0, x1 - x) / width, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _obstacles(surface: Surface, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """(ny, nx) obstacle heights: Poisson-many square blocks placed uniformly in the region."""
    layer = np.zeros((y.size, x.size))
    if not (surface.obstacle_height_m > 0 and surface.obstacle_density > 0):
        return layer
    rng = np.random.default_rng([surface.seed, 1])
    x0, x1, y0, y1 = x[0], x[-1], y[0], y[-1]
    count = int(rng.poisson(surface.obstacle_density * (x1 - x0) * (y1 - y0)))
    for _ in range(count):
        side = rng.uniform(*_OBSTACLE_SIDE_M)
        height = surface.obstacle_height_m * rng.uniform(*_OBSTACLE_HEIGHT_SHARE)
        cx = rng.uniform(x0 + side, x1 - side) if x1 - x0 > 2 * side else (x0 + x1) / 2
        cy = rng.uniform(y0 + side, y1 - side)
        reach = START_PAD_HALF_M + side / 2
        if abs(cx) < reach and abs(cy) < reach:
            continue  # on the standing robot's footprint
        cols = np.abs(x - cx) <= side / 2
        rows = np.abs(y - cy) <= side / 2
        block = layer[np.ix_(rows, cols)]
        layer[np.ix_(rows, cols)] = np.maximum(block, height)
    return layer


def _treads(surface: Surface, x: np.ndarray, x0_m: float) -> np.ndarray:
    """Risers climbed at each x: one at the first riser (``STEPS_START_M`` or the region's
    start), one more every ``step_run_m``."""
    first = max(x0_m, STEPS_START_M)
    climbed = np.floor((x - first) / surface.step_run_m + 1e-9) + 1.0
    return np.where(x >= first, climbed, 0.0)


@functools.lru_cache(maxsize=32)
def relief_grid(surface: Surface, x0_m: float, x1_m: float) -> ReliefGrid:
    """The relief of ``surface`` over x0_m <= x <= x1_m (m) and |y| <= RELIEF_HALF_WIDTH_M."""
    d = _grid_spacing_m(surface)
    nx = max(2, round((x1_m - x0_m) / d) + 1)
    ny = round(2 * RELIEF_HALF_WIDTH_M / d) + 1
    x = np.linspace(x0_m, x1_m, nx)
    y = np.linspace(-RELIEF_HALF_WIDTH_M, RELIEF_HALF_WIDTH_M, ny)
    dx, dy = float(x[1] - x[0]), float(y[1] - y[0])
    heights = np.zeros((ny, nx))
    rise = 0.0
    if surface.step_height_m != 0.0:
        treads = _treads(surface, x, x0_m)
        heights += surface.step_height_m * treads[None, :]
        rise = float(surface.step_height_m * treads[-1])
    if surface.roughness_rms_m > 0:
        fade = _fade(x, x0_m, x1_m, surface.roughness_wavelength_m)
        heights += _roughness(surface, ny, nx, dy, dx) * fade[None, :]
    heights += _obstacles(surface, x, y)
    heights.setflags(write=False)
    return ReliefGrid(float(x0_m), float(y[0]), dx, dy, heights, rise)


@dataclass(frozen=True)
class PatchShape:
    """Where one patch's surface lies: the plane through (x_ref_m, 0, z_ref_m) inclined by its
    surface, and its relief (None: a bare plane)."""

    surface: Surface
    start_x_m: float
    stop_x_m: float
    x_ref_m: float
    z_ref_m: float
    relief: ReliefGrid | None

    def plane_height_m(self, x_m: np.ndarray | float, y_m: np.ndarray | float) -> np.ndarray:
        a, b = _slopes(self.surface)
        return self.z_ref_m + a * (np.asarray(x_m) - self.x_ref_m) + b * np.asarray(y_m)

    def height_m(self, x_m: np.ndarray | float, y_m: np.ndarray | float) -> np.ndarray:
        base = self.plane_height_m(x_m, y_m)
        if self.relief is None:
            return base
        return base + self.relief.at(np.asarray(x_m), np.asarray(y_m))

    def level_m(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """The ground level at each (x, y) (m): the plane and its staircase, without roughness
        and obstacles (what the body's height is measured from)."""
        base = self.plane_height_m(x_m, y_m)
        s, grid = self.surface, self.relief
        if grid is None or s.step_height_m == 0.0:
            return base
        x = np.asarray(x_m, dtype=float)
        treads = _treads(s, np.clip(x, grid.x0_m, grid.x1_m), grid.x0_m)
        return base + s.step_height_m * np.where(x < grid.x0_m, 0.0, treads)

    def end_height_m(self) -> float:
        """Height at the patch's end, y = 0, with a staircase's rise (where the next starts)."""
        rise = 0.0 if self.relief is None else self.relief.rise_after_m
        return float(self.plane_height_m(np.float64(self.stop_x_m), np.float64(0.0))) + rise

    @property
    def cos_incline(self) -> float:
        """Cosine of the plane's inclination from level."""
        a, b = _slopes(self.surface)
        return 1.0 / math.sqrt(1.0 + a * a + b * b)


def relief_region(start_x_m: float, stop_x_m: float) -> tuple[float, float] | None:
    """The x range of a patch's relief region, or None if nothing of it lies ahead."""
    lo, hi = max(start_x_m, RELIEF_START_M), min(stop_x_m, RELIEF_STOP_M)
    return (lo, hi) if hi - lo > 0.05 else None


def layout_shapes(patches: tuple[tuple[Surface, float, float], ...]) -> tuple[PatchShape, ...]:
    """The shapes of contiguous patches ((surface, start m, stop m) in x order): each plane
    starts where the previous ended (at y = 0), the surface passes through the origin."""
    shapes: list[PatchShape] = []
    z = 0.0
    for k, (surface, lo, hi) in enumerate(patches):
        x_ref = (0.0 if not math.isfinite(lo) and not math.isfinite(hi)
                 else hi if not math.isfinite(lo) else lo)
        if k:
            z = shapes[-1].end_height_m()
        region = relief_region(lo, hi) if surface.has_relief else None
        relief = relief_grid(surface, *region) if region else None
        shapes.append(PatchShape(surface, lo, hi, x_ref, z, relief))
    origin = next(s for s in shapes if s.start_x_m <= 0.0 < s.stop_x_m)
    shift = float(origin.height_m(np.float64(0.0), np.float64(0.0)))
    if shift == 0.0:
        return tuple(shapes)
    return tuple(PatchShape(s.surface, s.start_x_m, s.stop_x_m, s.x_ref_m, s.z_ref_m - shift,
                            s.relief) for s in shapes)
