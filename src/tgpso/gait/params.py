"""Gait parameters theta = (L, H, f) and their search box (SPEC section 2)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

STEP_LENGTH_BOUNDS_M = (0.0, 0.3)
STEP_HEIGHT_BOUNDS_M = (0.0, 0.2)
STEP_FREQUENCY_BOUNDS_HZ = (0.5, 2.0)
BOUNDS = (STEP_LENGTH_BOUNDS_M, STEP_HEIGHT_BOUNDS_M, STEP_FREQUENCY_BOUNDS_HZ)
"""Lower/upper bounds of (L m, H m, f Hz), in the order of ``GaitParams.as_tuple``."""


@dataclass(frozen=True)
class GaitParams:
    """One tripod gait.

    step_length_m is the stride: the body's advance per full gait cycle, so the ideal speed is
    step_length_m * step_frequency_hz and each stance stroke is step_length_m / 2.
    step_height_m is the swing foot's peak lift; step_frequency_hz is gait cycles per second.
    """

    step_length_m: float
    step_height_m: float
    step_frequency_hz: float

    def __post_init__(self) -> None:
        names = ("step_length_m", "step_height_m", "step_frequency_hz")
        for name, (lo, hi) in zip(names, BOUNDS, strict=True):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"gait: {name} must be a finite number, got {value!r}")
            if not lo <= value <= hi:
                raise ValueError(
                    f"gait: {name}={value:g} outside the allowed range [{lo:g}, {hi:g}]"
                )

    @property
    def period_s(self) -> float:
        return 1.0 / self.step_frequency_hz

    @property
    def ideal_speed_mps(self) -> float:
        return self.step_length_m * self.step_frequency_hz

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.step_length_m, self.step_height_m, self.step_frequency_hz)

    @classmethod
    def from_tuple(cls, values: Sequence[float]) -> GaitParams:
        if len(values) != 3:
            raise ValueError(f"gait: expected 3 numbers L,H,f, got {len(values)}")
        return cls(float(values[0]), float(values[1]), float(values[2]))


FIXED_GAIT = GaitParams(0.18, 0.07, 1.0)
"""The paper's fixed baseline ("Based" in Table 3)."""
