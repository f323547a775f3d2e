"""Feel the ground and classify it: sinkage at every landing -> a debounced class.

``GroundDetector.sense(latest, period_s)`` reads the newest interval's sensor samples (with a
tail of the one before, which gives its first landings their preceding swing) and, per landing
of a support group of the gait family walked (the tripod's two tripods by default) in them,

1. estimates the sinkage (``tgpso.control.sensing``: robot sensors only; or, labelled
   ``oracle``, the true sinkage of the same feet against the known ground plane, read from
   privileged traces the detector's owner must declare: ``privileged_channels``);
2. classifies the largest of this and the previous landings' values, one landing per support
   group (each estimate is a lower bound of the supporting feet's sinkage; the tripod: this
   and the previous landing) with sinkage thresholds, and debounces the classes
   (``Debouncer``: a new class is accepted only after ``confirm_landings`` consecutive
   landings agree, so one noisy step does not flip it).

It also keeps the ground's shape as sensed (``shape``: the mean slope along the heading and
roughness of the stance planes of the last landings, one per support group), which the
adaptive controller reads beside the class.

The adaptive controller acts on the accepted class; the fixed-gait strategies keep a detector
only so that the course can score what it would have detected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Literal

from tgpso.control.oracle import ORACLE_CHANNELS, oracle_sinkage_m
from tgpso.control.protocol import Landing
from tgpso.control.sensing import EstimatorSettings, estimate_sinkage, landing_groups
from tgpso.gait.families import TRIPOD, GaitFamily
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry
from tgpso.sim.sensed import SensedSignals
from tgpso.terrain.classify import Thresholds, classify

__all__ = ["AdaptiveSettings", "Debouncer", "GroundDetector", "GroundShape", "Sensing",
           "detection_record"]

Sensing = Literal["robot", "oracle"]


@dataclass(frozen=True)
class AdaptiveSettings:
    """How the controller senses, classifies and switches."""

    thresholds: Thresholds
    sensing: Sensing = "robot"
    """"robot": estimator on encoders, IMU and foot forces; "oracle": true sinkage below the
    known ground plane (simulator truth, for comparison only)."""
    confirm_landings: int = 3
    """Consecutive landings of one class needed to accept it (1 = no debouncing)."""
    estimator: EstimatorSettings = field(default_factory=EstimatorSettings)
    ramp_cycles: float = 1.0
    transition_cycles: float = 1.0

    def __post_init__(self) -> None:
        if self.sensing not in ("robot", "oracle"):
            raise ValueError(f"adaptive: sensing must be robot or oracle, got {self.sensing!r}")
        if self.confirm_landings < 1:
            raise ValueError("adaptive: confirm_landings must be >= 1")

    @property
    def privileged_channels(self) -> frozenset[str]:
        """The simulator truth this sensing reads: none for the robot, the oracle's traces."""
        return ORACLE_CHANNELS if self.sensing == "oracle" else frozenset()


@dataclass(frozen=True)
class GroundShape:
    """The ground's shape as sensed at the last landings (level and smooth: zeros)."""

    slope_deg: float = 0.0
    """Slope along the heading (degrees, positive uphill)."""
    roughness_m: float = 0.0
    """Rms residual of the stance-plane fit (m)."""


def detection_record(settings: AdaptiveSettings) -> dict[str, Any]:
    """The course record's keys for how a detector sensed and classified."""
    a = settings
    return {
        "sensing": a.sensing,
        "sensing_note": ("robot: sinkage estimated from joint encoders (leg kinematics), IMU "
                         "orientation and foot forces" if a.sensing == "robot" else
                         "oracle: true sinkage below the known ground plane (simulator truth)"),
        "thresholds": {"sand_m": a.thresholds.sand_m, "clay_m": a.thresholds.clay_m,
                       "source": a.thresholds.source},
        "confirm_landings": a.confirm_landings,
        **({"slope_correction": {"level_below_deg": a.estimator.level_below_deg}}
           if a.estimator.slope_correction else {}),
    }


class Debouncer:
    """Accepts a class once ``confirm`` consecutive observations agree on it."""

    def __init__(self, confirm: int) -> None:
        if confirm < 1:
            raise ValueError("debouncer: confirm must be >= 1")
        self.confirm = confirm
        self.stable: str | None = None
        self._candidate: str | None = None
        self._count = 0

    def update(self, label: str) -> str | None:
        """The accepted class after observing ``label``."""
        if label == self.stable:
            self._candidate, self._count = None, 0
            return self.stable
        if label == self._candidate:
            self._count += 1
        else:
            self._candidate, self._count = label, 1
        if self._count >= self.confirm:
            self.stable, self._candidate, self._count = label, None, 0
        return self.stable


class GroundDetector:
    """Landings and the accepted class from the sensed record, interval by interval."""

    def __init__(self, settings: AdaptiveSettings, dt_s: float,
                 robot: RobotGeometry = DEFAULT_ROBOT, family: GaitFamily = TRIPOD) -> None:
        self.settings, self.dt_s, self.robot = settings, dt_s, robot
        self.family = family
        self._groups = landing_groups(family)
        self.debouncer = Debouncer(settings.confirm_landings)
        self.landings: list[Landing] = []
        self._previous: SensedSignals | None = None
        self._accepted_until = 0

    @property
    def accepted(self) -> str | None:
        """The class accepted so far (None before the first)."""
        return self.debouncer.stable

    @property
    def sinkage_m(self) -> float:
        """The last value classified (m; NaN before the first landing)."""
        return self.landings[-1].classified_m if self.landings else float("nan")

    @property
    def shape(self) -> GroundShape:
        """Mean slope and roughness of the last landings that fitted a plane, one per support
        group (level and smooth before any)."""
        recent = [ln.estimate for ln in self.landings[-len(self._groups.groups):]]
        slopes = [e.slope_deg for e in recent if math.isfinite(e.slope_deg)]
        rough = [e.roughness_m for e in recent if math.isfinite(e.roughness_m)]
        return GroundShape(sum(slopes) / len(slopes) if slopes else 0.0,
                           sum(rough) / len(rough) if rough else 0.0)

    def walk_family(self, family: GaitFamily) -> None:
        """Read the landings sensed from now on as ``family``'s support groups."""
        if family != self.family:
            self.family, self._groups = family, landing_groups(family)

    def sense(self, latest: SensedSignals, period_s: float) -> tuple[Landing, ...]:
        """The landings of the record's newest samples (``period_s``: the period of the gait
        walked in them, s), classified and debounced in order."""
        est = self.settings.estimator
        margin = round((est.group_window_cycles * period_s + est.stance.bridge_gap_s + 0.02)
                       / self.dt_s)
        window = latest
        if self._previous is not None:
            tail = min(self._previous.n_steps, margin + round(period_s / self.dt_s))
            window = SensedSignals.concat([self._previous.select(slice(-tail, None)), latest])
        first = round(window.time_s[0] / self.dt_s)
        until = max(self._accepted_until, first + window.n_steps - margin)
        estimates = estimate_sinkage(window.joint_pos_rad, window.body_quat,
                                     window.foot_force_n, self.dt_s, period_s, first,
                                     self._accepted_until, until, self.robot, est,
                                     window.gravity_mps2, self._groups)
        self._accepted_until = until
        self._previous = latest
        new = []
        for e in estimates:
            value = (e.sinkage_m if self.settings.sensing == "robot"
                     else oracle_sinkage_m(window, e, first))
            previous = len(self._groups.groups) - 1  # one landing of each group in all
            recent = [value] + [ln.sinkage_m for ln in
                                (self.landings[-previous:] if previous else [])]
            classified = max(recent)
            observed = classify(classified, self.settings.thresholds)
            accepted = self.debouncer.update(observed)
            landing = Landing(e, value, classified, observed, accepted)
            self.landings.append(landing)
            new.append(landing)
        return tuple(new)
