"""The ground of a scene: a sequence of patches along the walking direction (world x).

Each patch has its own ground model and parameters and covers start_x_m <= x < stop_x_m;
patches are contiguous and transitions sharp.  One patch from -inf to +inf is the uniform
ground of a single-terrain evaluation.  A patch's surface is its ground's ``surface``
(``tgpso.ground.surface``): flat surfaces lie at z = 0; inclined ones join at the patch
boundaries and pass through the origin where the robot stands (``tgpso.ground.relief``).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from tgpso.ground.base import GroundModel
from tgpso.ground.relief import PatchShape, layout_shapes
from tgpso.ground.surface import Surface

__all__ = ["GroundLayout", "Patch"]


@dataclass(frozen=True)
class Patch:
    """One stretch of ground, start_x_m <= x < stop_x_m (m, world frame)."""

    ground: GroundModel
    start_x_m: float = -math.inf
    stop_x_m: float = math.inf

    def __post_init__(self) -> None:
        if math.isnan(self.start_x_m) or math.isnan(self.stop_x_m):
            raise ValueError("patch: start_x_m and stop_x_m must be numbers")
        if not self.stop_x_m > self.start_x_m:
            raise ValueError(f"patch {self.ground.name}: stop_x_m ({self.stop_x_m:g}) must be "
                             f"after start_x_m ({self.start_x_m:g})")

    @property
    def length_m(self) -> float:
        return self.stop_x_m - self.start_x_m

    @property
    def surface(self) -> Surface:
        """The shape of this patch's ground (its ground model's ``surface``)."""
        return self.ground.surface


@dataclass(frozen=True)
class GroundLayout:
    """Contiguous patches in increasing x."""

    patches: tuple[Patch, ...]

    def __post_init__(self) -> None:
        if not self.patches:
            raise ValueError("ground layout: needs at least one patch")
        for a, b in zip(self.patches, self.patches[1:], strict=False):
            if a.stop_x_m != b.start_x_m:
                raise ValueError(f"ground layout: patch {b.ground.name} starts at "
                                 f"{b.start_x_m:g} m, the previous one ends at {a.stop_x_m:g} m")

    @classmethod
    def uniform(cls, ground: GroundModel) -> GroundLayout:
        """One ground everywhere."""
        return cls((Patch(ground),))

    @classmethod
    def from_lengths(cls, grounds: Sequence[tuple[GroundModel, float]],
                     start_x_m: float = 0.0) -> GroundLayout:
        """Patches of the given lengths (m) from start_x_m; the first extends back to -inf and
        the last forward to +inf, so the robot never walks off the ground."""
        if not grounds:
            raise ValueError("ground layout: needs at least one patch")
        edges = [start_x_m]
        for ground, length in grounds:
            if not (math.isfinite(length) and length > 0):
                raise ValueError(f"ground layout: patch {ground.name} needs a positive length, "
                                 f"got {length!r}")
            edges.append(edges[-1] + length)
        edges[0], edges[-1] = -math.inf, math.inf
        return cls(tuple(Patch(g, edges[i], edges[i + 1]) for i, (g, _) in enumerate(grounds)))

    @property
    def is_uniform(self) -> bool:
        return len(self.patches) == 1

    @property
    def name(self) -> str:
        """The ground's name for a uniform layout, else the patch names joined by '+'."""
        return "+".join(p.ground.name for p in self.patches)

    def grounds(self) -> tuple[GroundModel, ...]:
        return tuple(p.ground for p in self.patches)

    def patch_index(self, x_m: np.ndarray) -> np.ndarray:
        """Index of the patch under each x (m), same shape as x_m."""
        stops = np.array([p.stop_x_m for p in self.patches[:-1]])
        return np.searchsorted(stops, x_m, side="right")

    @property
    def is_flat(self) -> bool:
        """Every patch flat: the whole ground at z = 0."""
        return all(p.surface.is_flat for p in self.patches)

    def shapes(self) -> tuple[PatchShape, ...]:
        """Where each patch's surface lies (planes and relief grids), in patch order."""
        return _shapes(self)

    def surface_height_m(self, x_m: np.ndarray, y_m: np.ndarray | None = None) -> np.ndarray:
        """Height of the undisturbed surface at each (x, y) (m; y = 0 if not given): z = 0
        everywhere on flat patches."""
        return self._per_patch(PatchShape.height_m, x_m, y_m)

    def level_m(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """The ground level at each (x, y) (m): the inclined planes and their staircases,
        without roughness and obstacles; z = 0 on flat patches."""
        return self._per_patch(PatchShape.level_m, x_m, y_m)

    def _per_patch(self, of: Callable[[PatchShape, np.ndarray, np.ndarray], np.ndarray],
                   x_m: np.ndarray, y_m: np.ndarray | None) -> np.ndarray:
        """``of(shape, x, y)`` of the patch each (x, y) lies on (y = 0 if not given); 0 on
        flat ground."""
        if self.is_flat:
            return np.broadcast_to(np.float64(0.0), np.shape(x_m))
        x = np.asarray(x_m, dtype=float)
        y = np.zeros_like(x) if y_m is None else np.asarray(y_m, dtype=float)
        index = self.patch_index(x)
        out = np.zeros(x.shape)
        for k, shape in enumerate(self.shapes()):
            here = index == k
            if np.any(here):
                out[here] = of(shape, x[here], y[here])
        return out

    def sole_height_m(self, x_m: np.ndarray, y_m: np.ndarray, foot_radius_m: float
                      ) -> np.ndarray:
        """Where a resting spherical foot's sole (its centre less its radius) is at each
        (x, y) (m): the surface, raised by r (1 / cos theta - 1) on a plane inclined by theta
        (the sphere touches it off its lowest point); z = 0 on flat patches."""
        if self.is_flat:
            return np.broadcast_to(np.float64(0.0), np.shape(x_m))
        x = np.asarray(x_m, dtype=float)
        lift = np.array([foot_radius_m * (1.0 / s.cos_incline - 1.0) for s in self.shapes()])
        return self.surface_height_m(x, y_m) + lift[self.patch_index(x)]

    def as_dict(self) -> dict[str, object]:
        return {"patches": [{"start_x_m": p.start_x_m, "stop_x_m": p.stop_x_m,
                             "ground": p.ground.as_dict()} for p in self.patches]}


@functools.lru_cache(maxsize=16)
def _shapes(layout: GroundLayout) -> tuple[PatchShape, ...]:
    return layout_shapes(tuple((p.surface, p.start_x_m, p.stop_x_m) for p in layout.patches))
