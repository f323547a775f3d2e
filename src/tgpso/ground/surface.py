"""The shape of a patch's ground: a slope, random roughness, steps and scattered obstacles.

A ``Surface`` is geometry only (what the ground model is made of is the ground model's); the
default is flat, and a flat surface is the scene of before, byte for byte.  What each field
means:

- ``slope_deg``: inclination along the walk, positive uphill along +x; ``cross_slope_deg``:
  inclination across it, positive rising towards +y (the robot's left).  At most
  ``MAX_SLOPE_DEG`` each.
- ``roughness_rms_m``, ``roughness_wavelength_m``: a band-limited random height field (white
  noise low-passed with a Gaussian filter of cut-off 1 / wavelength, scaled to the rms), added
  to the inclined plane; the same ``seed`` gives the same field.
- ``step_height_m``, ``step_run_m``: a staircase, a riser of ``step_height_m`` (negative: down)
  every ``step_run_m`` along x.
- ``obstacle_height_m``, ``obstacle_density``: square blocks (0.1 to 0.3 m wide, 0.5 to 1 times
  ``obstacle_height_m`` high) scattered at ``obstacle_density`` per square metre, placed from
  ``seed``.

Pure Python and NumPy: the heights are computed in ``tgpso.ground.relief`` and compiled into
MuJoCo geoms by ``tgpso.model``.  Every problem is one ValueError line.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

__all__ = ["FLAT", "MAX_SLOPE_DEG", "SURFACE_KEYS", "Surface", "surface_from_table"]

MAX_SLOPE_DEG = 30.0
"""The steepest slope or cross slope a surface may have (degrees)."""
_MAX_RMS_M = 0.1
_MAX_STEP_M = 0.3
_MIN_STEP_RUN_M = 0.05
_MAX_OBSTACLE_M = 0.3
_MAX_DENSITY_PER_M2 = 10.0


def _check_range(name: str, value: float, lo: float, hi: float) -> None:
    if not lo <= value <= hi:
        raise ValueError(f"surface: {name} must be in [{lo:g}, {hi:g}], got {value:g}")


@dataclass(frozen=True)
class Surface:
    """The shape of one patch's ground (SI units; degrees for angles); flat by default."""

    slope_deg: float = 0.0
    cross_slope_deg: float = 0.0
    roughness_rms_m: float = 0.0
    roughness_wavelength_m: float = 0.3
    step_height_m: float = 0.0
    step_run_m: float = 0.4
    obstacle_height_m: float = 0.0
    obstacle_density: float = 0.0
    """Obstacles per square metre."""
    seed: int = 0
    """Seeds the roughness and the obstacles' placement (``numpy.random.default_rng``)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "seed":
                if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                    raise ValueError(f"surface: seed must be an integer >= 0, got {value!r}")
            elif (isinstance(value, bool) or not isinstance(value, (int, float))
                  or not math.isfinite(value)):
                raise ValueError(f"surface: {f.name} must be a finite number, got {value!r}")
        for name in ("slope_deg", "cross_slope_deg"):
            if abs(getattr(self, name)) > MAX_SLOPE_DEG:
                raise ValueError(f"surface: {name} must be within +-{MAX_SLOPE_DEG:g} degrees, "
                                 f"got {getattr(self, name):g}")
        _check_range("roughness_rms_m", self.roughness_rms_m, 0.0, _MAX_RMS_M)
        if not self.roughness_wavelength_m > 0:
            raise ValueError("surface: roughness_wavelength_m must be > 0, got "
                             f"{self.roughness_wavelength_m:g}")
        _check_range("step_height_m", self.step_height_m, -_MAX_STEP_M, _MAX_STEP_M)
        if not self.step_run_m >= _MIN_STEP_RUN_M:
            raise ValueError(f"surface: step_run_m must be >= {_MIN_STEP_RUN_M:g} m, got "
                             f"{self.step_run_m:g}")
        _check_range("obstacle_height_m", self.obstacle_height_m, 0.0, _MAX_OBSTACLE_M)
        _check_range("obstacle_density", self.obstacle_density, 0.0, _MAX_DENSITY_PER_M2)

    @property
    def is_flat(self) -> bool:
        """Level and smooth: today's ground at z = 0."""
        return not self.is_inclined and not self.has_relief

    @property
    def is_inclined(self) -> bool:
        return self.slope_deg != 0.0 or self.cross_slope_deg != 0.0

    @property
    def has_relief(self) -> bool:
        """Roughness, steps or obstacles on top of the (inclined) plane."""
        return (self.roughness_rms_m > 0 or self.step_height_m != 0.0
                or (self.obstacle_height_m > 0 and self.obstacle_density > 0))

    def as_dict(self) -> dict[str, float | int]:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def describe(self) -> str:
        """One line: what is not flat about it."""
        parts = []
        if self.is_inclined:
            parts.append(f"slope {self.slope_deg:g} deg, cross slope {self.cross_slope_deg:g} deg")
        if self.roughness_rms_m > 0:
            parts.append(f"roughness rms {self.roughness_rms_m:g} m over "
                         f"{self.roughness_wavelength_m:g} m")
        if self.step_height_m != 0.0:
            parts.append(f"steps {self.step_height_m:g} m every {self.step_run_m:g} m")
        if self.obstacle_height_m > 0 and self.obstacle_density > 0:
            parts.append(f"obstacles {self.obstacle_height_m:g} m high, "
                         f"{self.obstacle_density:g} per m^2")
        if self.has_relief:
            parts.append(f"seed {self.seed}")
        return ", ".join(parts) or "flat"


FLAT = Surface()
"""The flat surface: z = 0 everywhere."""

SURFACE_KEYS: tuple[str, ...] = tuple(f.name for f in fields(Surface))
"""The keys of a ``[surface]`` table (all optional; units in the names)."""


def surface_from_table(data: object, origin: str) -> Surface:
    """A surface from a ``[surface]`` TOML table (one-line ValueErrors naming ``origin``)."""
    if not isinstance(data, Mapping):
        raise ValueError(f"{origin}: surface must be a table of {', '.join(SURFACE_KEYS)}")
    unknown = sorted(set(data) - set(SURFACE_KEYS))
    if unknown:
        raise ValueError(f"{origin}: unknown surface key(s) {', '.join(unknown)}; expected "
                         f"{', '.join(SURFACE_KEYS)}")
    values: dict[str, Any] = dict(data)
    for key, value in values.items():
        if key != "seed" and isinstance(value, int) and not isinstance(value, bool):
            values[key] = float(value)
    try:
        return Surface(**values)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{origin}: {exc}") from None
