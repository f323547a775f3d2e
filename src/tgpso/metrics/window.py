"""The measurement window: which samples of a rollout a metric averages over."""

from __future__ import annotations

import numpy as np

_TIME_TOL_S = 1e-9
"""Tolerance on sample times, the same rule as ``Signals.window``."""


def window_slice(time_s: np.ndarray, window_s: tuple[float, float]) -> slice:
    """Index range of the samples with start_s <= t < stop_s.

    ``window_s`` is (start_s, stop_s) in seconds since the start of the rollout.  The samples
    must be in time order (they are: one per physics step).  An empty window is an error.
    """
    start_s, stop_s = window_s
    if not stop_s > start_s:
        raise ValueError(f"metrics: window stop {stop_s} s must be after start {start_s} s")
    lo = int(np.searchsorted(time_s, start_s - _TIME_TOL_S, side="left"))
    hi = int(np.searchsorted(time_s, stop_s - _TIME_TOL_S, side="left"))
    if hi <= lo:
        raise ValueError(f"metrics: empty window [{start_s}, {stop_s}) s")
    return slice(lo, hi)
