"""What a controller is handed: the record so far, with the sensed traces only.

``SensedSignals`` is a read-only view of a ``Signals`` record that holds the traces the robot
measures on board (``tgpso.signals.SENSED_CHANNELS``: encoders, IMU/AHRS, foot forces,
servos) and, only when a controller was granted them on purpose, named privileged ones
(``PRIVILEGED_CHANNELS``: world positions, the ground's height).  The view keeps references
to the granted arrays alone, so a controller cannot reach the others through it; asking for
one is a ``PrivilegedTraceError`` naming the trace.  ``SensedSoFar`` is the record so far as
the closed loop (``tgpso.sim.closed_loop``) hands it to a controller each interval.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

import numpy as np

from tgpso.signals import PRIVILEGED_CHANNELS, SENSED_CHANNELS, Signals

__all__ = ["PrivilegedTraceError", "SensedSignals", "SensedSoFar", "granted_channels"]


class PrivilegedTraceError(AttributeError):
    """A controller asked for a trace that is simulator truth and was not granted it."""


def granted_channels(privileged: Collection[str] = ()) -> frozenset[str]:
    """The traces a controller may read: every sensed one and the privileged ones it names
    (an unknown name is a ValueError)."""
    unknown = sorted(set(privileged) - set(PRIVILEGED_CHANNELS) - set(SENSED_CHANNELS))
    if unknown:
        raise ValueError(f"privileged_channels: no trace {', '.join(unknown)}; privileged "
                         f"traces are {', '.join(PRIVILEGED_CHANNELS)}")
    return frozenset(SENSED_CHANNELS) | frozenset(privileged)


class SensedSignals:
    """The granted traces of a record (``Signals`` fields by name, same arrays), its time
    axis, ``dt_s``, ``foot_radius_m`` (the robot's own geometry) and ``gravity_mps2`` (what
    the IMU reads at rest)."""

    __slots__ = ("_dt_s", "_foot_radius_m", "_granted", "_gravity_mps2", "_time_s", "_traces")

    def __init__(self, signals: Signals, granted: frozenset[str] | None = None) -> None:
        allowed = granted_channels() if granted is None else granted
        self._traces = {name: getattr(signals, name) for name in sorted(allowed)}
        self._granted = allowed
        self._time_s = signals.time_s
        self._dt_s, self._foot_radius_m = signals.dt_s, signals.foot_radius_m
        self._gravity_mps2 = signals.gravity_mps2

    @classmethod
    def _of(cls, traces: dict[str, np.ndarray], time_s: np.ndarray, like: SensedSignals
            ) -> SensedSignals:
        view = cls.__new__(cls)
        view._traces, view._time_s, view._granted = traces, time_s, like._granted
        view._dt_s, view._foot_radius_m = like._dt_s, like._foot_radius_m
        view._gravity_mps2 = like._gravity_mps2
        return view

    def __getattr__(self, name: str) -> np.ndarray:
        # only called for names that are not slots or methods: the traces
        if name.startswith("_"):
            raise AttributeError(name)
        traces = object.__getattribute__(self, "_traces")
        if name in traces:
            return traces[name]  # type: ignore[no-any-return]
        if name in PRIVILEGED_CHANNELS:
            raise PrivilegedTraceError(
                f"{name} is privileged (simulator truth, not sensed on the robot); a "
                f"controller reads only sensed traces ({', '.join(SENSED_CHANNELS)}) unless "
                f"it declares privileged_channels = {{{name!r}}} on purpose")
        raise AttributeError(f"sensed signals: no trace {name!r}")

    @property
    def granted(self) -> frozenset[str]:
        """The names of the traces this view holds."""
        return self._granted

    @property
    def time_s(self) -> np.ndarray:
        """(T,) time since the start of the walk (s)."""
        return self._time_s

    @property
    def dt_s(self) -> float:
        return self._dt_s

    @property
    def foot_radius_m(self) -> float:
        return self._foot_radius_m

    @property
    def gravity_mps2(self) -> float:
        return self._gravity_mps2

    @property
    def n_steps(self) -> int:
        return int(self._time_s.shape[0])

    def trace(self, name: str) -> np.ndarray:
        """The trace ``name`` (as attribute access: a privileged one not granted raises)."""
        return self.__getattr__(name)

    def select(self, index: slice) -> SensedSignals:
        """The samples ``index`` of every trace (views for a slice)."""
        return self._of({k: v[index] for k, v in self._traces.items()}, self._time_s[index],
                        self)

    @staticmethod
    def concat(parts: Sequence[SensedSignals]) -> SensedSignals:
        """One view of consecutive parts (the same grant, dt, feet and gravity)."""
        if not parts:
            raise ValueError("sensed signals: nothing to concatenate")
        first = parts[0]
        key = (first._granted, first._dt_s, first._foot_radius_m, first._gravity_mps2)
        if any((p._granted, p._dt_s, p._foot_radius_m, p._gravity_mps2) != key for p in parts):
            raise ValueError("sensed signals: parts differ in grant, dt_s, foot_radius_m or "
                             "gravity_mps2")
        traces = {k: np.concatenate([p._traces[k] for p in parts]) for k in first._traces}
        return SensedSignals._of(traces, np.concatenate([p._time_s for p in parts]), first)

    def __repr__(self) -> str:
        return f"SensedSignals({self.n_steps} samples, {len(self._traces)} traces)"


class SensedSoFar:
    """The record up to now as a controller sees it: the last interval, and the whole
    (concatenated on demand), granted traces only."""

    def __init__(self, granted: frozenset[str] | None = None) -> None:
        self.granted = granted_channels() if granted is None else granted
        self._parts: list[SensedSignals] = []
        self._whole: SensedSignals | None = None

    def append(self, part: Signals) -> None:
        """Add an interval's signals (the view keeps the granted traces only)."""
        self._parts.append(SensedSignals(part, self.granted))
        self._whole = None

    @property
    def n_intervals(self) -> int:
        return len(self._parts)

    @property
    def latest(self) -> SensedSignals | None:
        """The last interval (None before the first)."""
        return self._parts[-1] if self._parts else None

    def whole(self) -> SensedSignals | None:
        """Every sample so far as one view (None before the first interval)."""
        if not self._parts:
            return None
        if self._whole is None:
            self._whole = (self._parts[0] if len(self._parts) == 1
                           else SensedSignals.concat(self._parts))
        return self._whole
