"""A gait oscillator that carries its phase, so L, H, f and the gait family can change while
walking.

The open-loop targets of ``tgpso.gait.trajectory`` read the phase from absolute time,
phi = t f: changing f mid-walk would make the phase jump.  The oscillator instead integrates
the phase, phi(t + dt) = phi(t) + f(t) dt, and changes the gait only at a cycle boundary
(phi an integer: one tripod lifts off, the other lands) through a smooth transition:

    p(t) = p_from + w(t) (p_to - p_from),   w = (1 - cos(pi s)) / 2,  s = (t - t0) / T in [0, 1]

for p = (L, H, f), over T = ``transition_cycles`` / f_from seconds.  w and its derivative are
continuous (w' = 0 at both ends), so the foot targets and their rates have no jump: the
position depends on (L, H, phi), all continuous; the rate on (L', H', f), all continuous.
The start-up is the same transition from (0, 0, f) to the first gait over ``ramp_cycles``,
which is exactly the open-loop raised-cosine ramp (same positions to rounding).

A change of gait family (``request(gait, family)``) also starts at a cycle boundary and blends
the foot offsets themselves over the same transition, (1 - w) old family + w new family at the
blended (L, H, phi): both families' offsets are continuous in phi, so the joint targets are
continuous across the switch and at its end (w = 1: the new family alone).  Without a family
change nothing is blended and the targets are those of before.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tgpso.gait.families import TRIPOD, GaitFamily
from tgpso.gait.params import GaitParams
from tgpso.gait.trajectory import SwingProfile, joint_targets_at_phase_rad
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry

__all__ = ["CycleTargets", "GaitOscillator"]


@dataclass(frozen=True)
class CycleTargets:
    """One gait cycle of targets: joint angles and the gait in force at every sample."""

    joint_targets_rad: np.ndarray
    """(n, 18) joint targets (rad)."""
    phase_cycles: np.ndarray
    """(n,) gait phase, cycles since the gait started."""
    gait_params: np.ndarray
    """(n, 3) (L m, H m, f Hz) in force (blended during a transition)."""
    start_s: float
    """Time of the first sample (s since the oscillator started)."""


class GaitOscillator:
    """Joint targets cycle by cycle; ``request`` a new gait, it starts at the next boundary."""

    def __init__(self, gait: GaitParams, dt_s: float, robot: RobotGeometry = DEFAULT_ROBOT, *,
                 ramp_cycles: float = 1.0, transition_cycles: float = 1.0,
                 swing_profile: SwingProfile = "body-cycloid",
                 family: GaitFamily = TRIPOD) -> None:
        if not dt_s > 0:
            raise ValueError("oscillator: dt_s must be positive")
        if not (ramp_cycles > 0 and transition_cycles > 0):
            raise ValueError("oscillator: ramp_cycles and transition_cycles must be > 0")
        self.dt_s, self.robot, self.swing_profile = dt_s, robot, swing_profile
        self.transition_cycles = transition_cycles
        self.gait = gait
        self.family = family
        """The family walked from the last boundary on (the target of a family blend)."""
        self._pending: tuple[GaitParams, GaitFamily] | None = None
        self._family_from: GaitFamily | None = None
        """The family being blended out during a family transition, else None."""
        self._phase = 0.0
        self._step = 0
        start = np.array([0.0, 0.0, gait.step_frequency_hz])
        self._blend = (start, np.array(gait.as_tuple()), 0.0, ramp_cycles / gait.step_frequency_hz)

    @property
    def phase_cycles(self) -> float:
        """Phase at the next sample (cycles since the start)."""
        return self._phase

    @property
    def time_s(self) -> float:
        """Time of the next sample (s)."""
        return self._step * self.dt_s

    def request(self, gait: GaitParams, family: GaitFamily | None = None) -> None:
        """Walk ``gait`` (in ``family``, default: the current one) from the next cycle boundary
        on (replaces an earlier request); while a change of family is being blended in, the
        request waits for the boundary after the blend."""
        self._pending = (gait, self.family if family is None else family)

    def next_cycle(self) -> CycleTargets:
        """Targets from now to the next cycle boundary (the sample at which phi reaches the
        next integer is the first sample of the next call)."""
        if self._pending is not None:  # every call starts at a boundary
            if self._family_from is None:  # else it waits for the family blend to end
                self._start_transition(*self._pending)
                self._pending = None
        boundary = math.floor(self._phase + 1e-9) + 1.0
        params, phase = self._integrate_until(boundary)
        t = (self._step + np.arange(phase.shape[0])) * self.dt_s
        if self._family_from is None:
            targets = joint_targets_at_phase_rad(params[:, 0], params[:, 1], phase, t,
                                                 self.robot, swing_profile=self.swing_profile,
                                                 family=self.family)
        else:
            w = self._weight_at(t)
            targets = joint_targets_at_phase_rad(params[:, 0], params[:, 1], phase, t,
                                                 self.robot, swing_profile=self.swing_profile,
                                                 family=self._family_from,
                                                 next_family=self.family, next_weight=w)
        out = CycleTargets(targets, phase, params, self._step * self.dt_s)
        self._step += phase.shape[0]
        if self._family_from is not None and self._weight_at(np.array([self.time_s]))[0] >= 1:
            self._family_from = None  # the blend is over: the new family alone from here
        return out

    def _start_transition(self, gait: GaitParams, family: GaitFamily) -> None:
        now = self._params_at(np.array([self.time_s]))[0]
        self._blend = (now, np.array(gait.as_tuple()), self.time_s,
                       self.transition_cycles / now[2])
        self.gait = gait
        if family != self.family:
            self._family_from, self.family = self.family, family

    def _weight_at(self, t_s: np.ndarray) -> np.ndarray:
        """(n,) raised-cosine transition weight w in [0, 1] at times t_s (s)."""
        _, _, t0, span = self._blend
        s = np.clip((t_s - t0) / span, 0.0, 1.0)
        w: np.ndarray = 0.5 * (1.0 - np.cos(np.pi * s))
        return w

    def _params_at(self, t_s: np.ndarray) -> np.ndarray:
        """(n, 3) blended (L, H, f) at times t_s (s)."""
        p_from, p_to, _, _ = self._blend
        w = self._weight_at(t_s)
        return p_from + w[:, None] * (p_to - p_from)

    def _integrate_until(self, boundary: float) -> tuple[np.ndarray, np.ndarray]:
        """Params and phase of the samples from now while phi < boundary (at least one)."""
        f_min = min(self._blend[0][2], self._blend[1][2])
        n_max = math.ceil((boundary - self._phase) / (f_min * self.dt_s)) + 2
        t = (self._step + np.arange(n_max)) * self.dt_s
        params = self._params_at(t)
        # phi_k = phi_0 + dt * sum_{j<k} f_j; sample k belongs to this cycle while phi_k < b
        phase = self._phase + self.dt_s * np.concatenate(([0.0], np.cumsum(params[:-1, 2])))
        n = max(1, int(np.searchsorted(phase, boundary - 1e-9, side="left")))
        self._phase = float(phase[n]) if n < n_max else float(phase[-1] + params[-1, 2] * self.dt_s)
        return params[:n], phase[:n]
