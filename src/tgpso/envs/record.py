"""The newest stretch of a walk's signals, kept in preallocated arrays.

A joint-level episode appends a short interval (10 samples) per step and scores a trailing
window of a second or two; concatenating a list of hundreds of parts at every step would cost
more than the physics.  ``RollingSignals`` copies each part once into arrays that hold twice
the kept length, moves the newest ``keep_steps`` samples to the front when they fill up, and
hands out the kept stretch as a ``Signals`` of views.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from tgpso.signals import SENSORS, Signals

__all__ = ["RollingSignals"]


class RollingSignals:
    """The last ``keep_steps`` samples of the parts appended so far (at least one part)."""

    def __init__(self, keep_steps: int) -> None:
        if keep_steps < 1:
            raise ValueError("record: keep_steps must be >= 1")
        self.keep_steps = keep_steps
        self._template: Signals | None = None
        self._arrays: dict[str, np.ndarray] = {}
        self._n = 0

    def clear(self) -> None:
        self._template, self._arrays, self._n = None, {}, 0

    def append(self, part: Signals) -> None:
        """Copy ``part`` (consecutive to what came before) in after the kept samples."""
        k = part.n_steps
        if self._template is None:
            cap = 2 * self.keep_steps + k
            self._arrays = {c.name: np.empty((cap, *c.shape)) for c in SENSORS}
            self._arrays["time_s"] = np.empty(cap)
            self._template = part
        cap = self._arrays["time_s"].shape[0]
        if self._n + k > cap:  # move the kept tail to the front (amortised: once per keep)
            if k > cap - self.keep_steps:
                raise ValueError(f"record: a part of {k} samples exceeds the buffer")
            lo = self._n - self.keep_steps
            for a in self._arrays.values():
                a[:self.keep_steps] = a[lo:self._n]
            self._n = self.keep_steps
        for name, a in self._arrays.items():
            a[self._n:self._n + k] = getattr(part, name)
        self._n += k

    def signals(self) -> Signals:
        """The kept samples (views: valid until the next ``append``)."""
        if self._template is None:
            raise ValueError("record: nothing appended yet")
        lo = max(0, self._n - self.keep_steps)
        traces: dict[str, Any] = {name: a[lo:self._n] for name, a in self._arrays.items()}
        return dataclasses.replace(self._template, **traces)
