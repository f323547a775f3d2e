"""How well the robot senses sinkage: estimator error per preset, and thresholds calibrated
from the robot's own estimate.

``measure_sensing(ground, gait)`` walks one uniform ground with one gait and compares every
landing's estimate with the true sinkage of the same feet at the same instant (and with the
true mean stance sinkage, the quantity the one-gait task classifies).  ``calibrate(...)``
measures the mean estimate on one reference ground per class, walking that class's gait of a
gait table, and puts each threshold at the geometric mean of its neighbours, as
``tgpso calibrate`` does for the true sinkage (SPEC section 4).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from tgpso.control.adaptive import AdaptiveSettings
from tgpso.control.gait_table import GaitTable
from tgpso.gait.params import GaitParams
from tgpso.ground.base import GroundModel
from tgpso.ground.courses import Course
from tgpso.tasks.course import CourseSettings, course_simulator, walk_course
from tgpso.terrain.classify import TerrainClass, Thresholds
from tgpso.terrain.thresholds import CALIBRATED_THRESHOLDS, thresholds_from_reference

__all__ = ["SensingReport", "calibrate", "measure_sensing"]


@dataclass(frozen=True)
class SensingReport:
    """The estimator on one ground and gait, after the ramp-in (SI units)."""

    terrain: str
    gait: GaitParams
    n_landings: int
    estimated_m: float
    """Mean estimate (m)."""
    estimated_std_m: float
    """Standard deviation of the landing estimates (m)."""
    true_end_m: float
    """Mean true sinkage of the same feet at the same instants (m)."""
    classified_m: float
    """Mean of the values the controller classifies (the larger of two successive
    estimates) (m): what thresholds are calibrated from."""
    error_m: float
    """Mean (estimate - truth) (m)."""
    rms_error_m: float
    true_mean_stance_m: float
    """True mean stance sinkage over the walk (m; what the one-gait task classifies)."""
    speed_mps: float


def measure_sensing(ground: GroundModel, gait: GaitParams, walk_s: float = 10.0,
                    skip_cycles: float = 2.0, settings: CourseSettings | None = None
                    ) -> SensingReport:
    """Walk ``ground`` with ``gait`` for ``walk_s`` (s) and measure the estimator on the
    landings after ``skip_cycles`` gait cycles."""
    s = settings or CourseSettings(max_time_s=walk_s)
    course = Course(((ground, 1000.0),), spec=ground.name)
    with course_simulator(course, s) as sim:
        result = walk_course(sim, course, GaitTable.uniform(gait, "calibration gait"),
                             AdaptiveSettings(CALIBRATED_THRESHOLDS), s, "calibration")
    start_s = skip_cycles * gait.period_s
    lands = [ln for ln in result.landings if ln.time_s >= start_s]
    est = np.array([ln.estimated_sinkage_m for ln in lands])
    true = np.array([ln.true_sinkage_m for ln in lands])
    cycles = [c for c in result.cycles if c.start_s >= start_s]
    nan = math.nan
    return SensingReport(
        terrain=ground.name, gait=gait, n_landings=len(lands),
        estimated_m=float(est.mean()) if est.size else nan,
        estimated_std_m=float(est.std()) if est.size else nan,
        true_end_m=float(true.mean()) if true.size else nan,
        classified_m=float(np.mean([ln.classified_m for ln in lands])) if lands else nan,
        error_m=float((est - true).mean()) if est.size else nan,
        rms_error_m=float(np.sqrt(np.mean((est - true) ** 2))) if est.size else nan,
        true_mean_stance_m=float(np.mean([c.sinkage_m for c in cycles])) if cycles else nan,
        speed_mps=float(np.mean([c.speed_mps for c in cycles])) if cycles else nan)


def calibrate(references: Mapping[str, GroundModel], table: GaitTable, name: str,
              walk_s: float = 10.0) -> tuple[Thresholds, dict[str, SensingReport]]:
    """Thresholds from the robot's mean estimate on ``references`` (class -> ground), each
    walked with ``table``'s gait for its class."""
    reports: dict[str, SensingReport] = {
        c: measure_sensing(references[c], table.gait_for(c), walk_s) for c in TerrainClass}
    means: dict[str, float] = {c: r.classified_m for c, r in reports.items()}
    text = ", ".join(f"{c} {references[c].name} {means[c] * 1e3:.4g} mm" for c in TerrainClass)
    return thresholds_from_reference(
        means, source=f"{name}: robot's own estimate with the {table.source.split(':')[0]} "
                      f"gaits on {text}"), reports
