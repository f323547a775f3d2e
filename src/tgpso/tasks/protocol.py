"""The evaluation protocol: how long a gait is walked and which part of it is measured.

SPEC section 5: after settling and a ramp-in cycle, over whole gait cycles (at least two).

Version 2 (the default) walks each gait only as long as it needs: its ramp-in cycles, then
``n = max(min_window_cycles, ceil(min_window_s f))`` measured cycles, so a 2 Hz gait walks
0.5 s + 3 s and a 0.5 Hz gait 2 s + 4 s.  Every gait is measured over whole cycles lasting at
least ``min_window_s``; ``benchmarks/window_length.py`` measured how far a reward moves with
the window's length and chose that minimum (see benchmarks/README.md).

Version 1 (the protocol of results made before it; ``walk_s`` set) walks every gait the same
``walk_s`` and measures the largest whole number of its cycles that fits after its ramp-in:
6 s gave the slowest gait two measured cycles and the fastest eleven.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from tgpso.gait.params import STEP_FREQUENCY_BOUNDS_HZ, GaitParams

__all__ = ["PROTOCOL_VERSION", "Protocol"]

PROTOCOL_VERSION = 2
"""The default protocol: each gait walks its ramp-in plus whole measured cycles."""

_TOL = 1e-9


@dataclass(frozen=True)
class Protocol:
    """Timing of one evaluation (seconds, cycles)."""

    settle_s: float = 1.0
    """Standing still on the terrain before the gait starts (done once per scene)."""
    ramp_cycles: int = 1
    """Gait cycles over which stride and lift ramp from zero (excluded from measurement)."""
    min_window_cycles: int = 2
    """The fewest measured cycles (both versions)."""
    min_window_s: float = 3.0
    """Version 2: the shortest measurement, in seconds, rounded up to whole cycles."""
    tail_s: float = 0.05
    """Version 2: walked after the window, so that stance read at the window's end sees what
    follows (the stance debouncing of ``metrics.stance`` looks up to 30 ms ahead): a gait
    scores the same bits as when it walks on."""
    walk_s: float | None = None
    """Version 1 when set: every gait walks this long (s) and is measured over the whole
    cycles that fit; None (version 2): each gait walks ramp-in plus its measured cycles."""
    version: int = field(init=False)
    """1 or 2, from ``walk_s`` (recorded with the settings in every results file)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "version", 2 if self.walk_s is None else 1)
        if self.settle_s < 0:
            raise ValueError("protocol: settle_s must be >= 0")
        if self.ramp_cycles < 0 or self.min_window_cycles < 1:
            raise ValueError("protocol: need ramp_cycles >= 0 and min_window_cycles >= 1")
        if not (self.min_window_s >= 0 and self.tail_s >= 0):
            raise ValueError("protocol: min_window_s and tail_s must be >= 0")
        if self.walk_s is None:
            return
        if not self.walk_s > 0:
            raise ValueError("protocol: walk_s must be > 0")
        slowest = STEP_FREQUENCY_BOUNDS_HZ[0]
        need_s = (self.ramp_cycles + self.min_window_cycles) / slowest
        if self.walk_s + _TOL < need_s:
            raise ValueError(
                f"protocol: walk_s={self.walk_s:g} s is too short: the slowest gait "
                f"({slowest:g} Hz) needs {need_s:g} s for {self.ramp_cycles} ramp and "
                f"{self.min_window_cycles} measured cycles"
            )

    def window_cycles(self, gait: GaitParams) -> int:
        """Measured cycles of ``gait``."""
        period = gait.period_s
        if self.walk_s is not None:
            start = self.ramp_cycles * period
            return math.floor((self.walk_s - start) / period + _TOL)
        return max(self.min_window_cycles,
                   math.ceil(self.min_window_s * gait.step_frequency_hz - _TOL))

    def walk_s_for(self, gait: GaitParams) -> float:
        """How long ``gait`` walks (s, from the end of settling)."""
        if self.walk_s is not None:
            return self.walk_s
        return (self.ramp_cycles + self.window_cycles(gait)) * gait.period_s + self.tail_s

    def n_steps(self, gait: GaitParams, dt_s: float) -> int:
        """Physics steps of ``gait``'s rollout: every sample of its window is recorded."""
        if self.walk_s is not None:
            return round(self.walk_s / dt_s)
        return math.ceil(self.walk_s_for(gait) / dt_s - _TOL)

    def window_s(self, gait: GaitParams) -> tuple[float, float]:
        """(start, stop) of the measurement window in seconds since the gait started."""
        period = gait.period_s
        start = self.ramp_cycles * period
        return (start, start + self.window_cycles(gait) * period)
