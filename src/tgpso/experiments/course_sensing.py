"""How well the robot senses sinkage: estimator error per preset, and the experiment that
calibrates the thresholds on the robot's own estimate and writes what it finds.

``measure_sensing(ground, gait)`` walks one uniform ground with one gait and compares every
landing's estimate with the true sinkage of the same feet at the same instant (and with the
true mean stance sinkage, the quantity the one-gait task classifies).  ``calibrate(...)``
measures the mean estimate on one reference ground per class, walking that class's gait of a
gait table, and puts each threshold at the geometric mean of its neighbours, as
``tgpso calibrate`` does for the true sinkage (SPEC section 4).  ``measure_references`` does so
for one of the registry's ``estimate-*`` sets (``ESTIMATE_SET_DEFINITIONS``) and
``recalibrated`` decides what the data file then holds: a measurement that agrees with the
file at its digits keeps the set as written; one that differs makes a new version.
``benchmarks/course_sensing.py`` runs it for every set and writes
``src/tgpso/data/estimate_thresholds.toml`` (read by ``tgpso.terrain.estimate_thresholds``).

``shape_error_rows()`` measures the estimator on sloped and rough ground (``SHAPE_CASES``),
level and slope-aware (``EstimatorSettings.slope_correction``) on the same walk's conditions:
``benchmarks/course_sensing.py --errors`` prints them as the course README's table.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from tgpso.control.adaptive import AdaptiveSettings
from tgpso.control.gait_table import SOIL_GAITS, TABLE1_GAITS, GaitTable
from tgpso.control.sensing import EstimatorSettings
from tgpso.gait.params import GaitParams
from tgpso.ground.base import GroundModel
from tgpso.ground.courses import Course
from tgpso.ground.files import resolve_terrain
from tgpso.ground.generator import family_surface
from tgpso.ground.surface import FLAT, Surface
from tgpso.model.scene import PHYSICS_VERSION
from tgpso.provenance import versions
from tgpso.tasks.course import CourseSettings, course_simulator, walk_course
from tgpso.terrain.classify import TerrainClass, Thresholds
from tgpso.terrain.estimate_thresholds import (
    EstimateCalibration,
    agrees_at_stored_digits,
    round_significant,
)
from tgpso.terrain.thresholds import CALIBRATED_THRESHOLDS, thresholds_from_reference

__all__ = [
    "ESTIMATE_SET_DEFINITIONS",
    "SHAPE_CASES",
    "EstimateSetDefinition",
    "SensingReport",
    "ShapeCase",
    "ShapeErrorRow",
    "calibrate",
    "conditions_now",
    "measure_references",
    "measure_sensing",
    "new_calibration",
    "recalibrated",
    "reproduces",
    "shape_error_rows",
]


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
    max_error_m: float = math.nan
    """Largest |estimate - truth| of a landing (m)."""
    slope_deg: float = math.nan
    """Mean sensed slope along the heading (degrees, uphill positive; landings that fit a
    plane)."""
    roughness_m: float = math.nan
    """Mean sensed roughness (the stance-plane fit's rms residual, m)."""


def measure_sensing(ground: GroundModel, gait: GaitParams, walk_s: float = 10.0,
                    skip_cycles: float = 2.0, settings: CourseSettings | None = None,
                    estimator: EstimatorSettings | None = None) -> SensingReport:
    """Walk ``ground`` with ``gait`` for ``walk_s`` (s) and measure the estimator (default
    settings unless ``estimator``) on the landings after ``skip_cycles`` gait cycles."""
    s = settings or CourseSettings(max_time_s=walk_s)
    course = Course(((ground, 1000.0),), spec=ground.name)
    adaptive = AdaptiveSettings(CALIBRATED_THRESHOLDS, estimator=estimator or EstimatorSettings())
    with course_simulator(course, s) as sim:
        result = walk_course(sim, course, GaitTable.uniform(gait, "calibration gait"),
                             adaptive, s, "calibration")
    start_s = skip_cycles * gait.period_s
    lands = [ln for ln in result.landings if ln.time_s >= start_s]
    est = np.array([ln.estimated_sinkage_m for ln in lands])
    true = np.array([ln.true_sinkage_m for ln in lands])
    sensed = [ln.estimate for d in result.decisions for ln in d.landings
              if ln.estimate.time_s >= start_s]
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
        speed_mps=float(np.mean([c.speed_mps for c in cycles])) if cycles else nan,
        max_error_m=float(np.abs(est - true).max()) if est.size else nan,
        slope_deg=_nanmean([e.slope_deg for e in sensed]),
        roughness_m=_nanmean([e.roughness_m for e in sensed]))


def _nanmean(values: list[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return float(np.mean(finite)) if finite else math.nan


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


@dataclass(frozen=True)
class EstimateSetDefinition:
    """What an ``estimate-*`` set is calibrated on: its references and the gaits walking them."""

    name: str
    label: str
    """How its source names it ("Table 1", "soil")."""
    references: Mapping[str, str]
    """Class -> reference preset."""
    table: GaitTable
    gaits: str
    """How the data file names the table ("built-in soil gaits")."""


ESTIMATE_SET_DEFINITIONS: tuple[EstimateSetDefinition, ...] = (
    EstimateSetDefinition("estimate-table1", "Table 1",
                          {"rock": "rock", "sand": "sand", "clay": "clay"}, TABLE1_GAITS,
                          "built-in Table 1 gaits"),
    EstimateSetDefinition("estimate-soil", "soil",
                          {"rock": "rock", "sand": "dry-sand", "clay": "wet-loam"}, SOIL_GAITS,
                          "built-in soil gaits"),
)
"""The registry's robot-estimate sets, in the data file's order."""


def reproduces(previous: EstimateCalibration, definition: EstimateSetDefinition,
               measured_m: Mapping[str, float]) -> bool:
    """Whether references measured for ``definition`` agree with ``previous`` (the same
    grounds, every value at the digits it is written with)."""
    return dict(previous.references) == dict(definition.references) and all(
        agrees_at_stored_digits(previous.reference_estimate_m[c], measured_m[c])
        for c in TerrainClass)


def new_calibration(definition: EstimateSetDefinition, measured_m: Mapping[str, float],
                    version: int, command: str, conditions: str) -> EstimateCalibration:
    """A set of ``version`` from measured references (m): rounded to the data file's
    significant digits, thresholds at their geometric means."""
    refs = {c.value: round_significant(measured_m[c]) for c in TerrainClass}
    text = ", ".join(f"{definition.references[c]} {refs[c] * 1e3:.4g} mm" for c in refs)
    source = (f"robot estimate, {definition.label} set v{version}: {text} with the "
              f"{definition.gaits}")
    return EstimateCalibration(
        name=definition.name, version=version, references=definition.references,
        gaits=definition.gaits, reference_estimate_m=refs,
        thresholds=thresholds_from_reference(refs, source), conditions=conditions,
        command=command)


def recalibrated(definition: EstimateSetDefinition, previous: EstimateCalibration | None,
                 measured_m: Mapping[str, float], version: int | None, command: str,
                 conditions: str) -> EstimateCalibration:
    """What the data file holds for ``definition`` after a measurement: ``previous`` as
    written if the measurement reproduces it, else a new set of ``version``, which must be
    given and exceed ``previous``'s (ValueError, one line)."""
    if previous is not None and reproduces(previous, definition, measured_m):
        return previous
    if version is None or (previous is not None and version <= previous.version):
        was = f"set v{previous.version}" if previous is not None else "no set"
        raise ValueError(f"{definition.name}: the measurement differs from {was}; write it "
                         f"as a new version (--version N, N > "
                         f"{previous.version if previous is not None else 0})")
    return new_calibration(definition, measured_m, version, command, conditions)


def measure_references(definition: EstimateSetDefinition, walk_s: float = 10.0
                       ) -> dict[str, SensingReport]:
    """Each class's reference ground of ``definition`` walked ``walk_s`` (s) with its gait."""
    references = {c: resolve_terrain(g) for c, g in definition.references.items()}
    _, reports = calibrate(references, definition.table, definition.name, walk_s)
    return reports


def conditions_now(definition: EstimateSetDefinition) -> str:
    """What a measurement made now is made under (MuJoCo, time step, versions)."""
    v = versions()
    soil = any(not resolve_terrain(g).uses_rigid_contact for g in definition.references.values())
    presets = f"terrain presets v{v['terrain_presets']}" + (
        f", soil presets v{v['soil_presets']}" if soil else "")
    dt_ms = CourseSettings().physics.timestep_s * 1e3
    return f"MuJoCo {v['mujoco']}, dt {dt_ms:g} ms, {presets}, physics v{PHYSICS_VERSION}"


@dataclass(frozen=True)
class ShapeCase:
    """A preset on one surface, walked with its class's gait of the built-in table."""

    preset: str
    surface: Surface
    label: str

    def ground(self) -> GroundModel:
        return dataclasses.replace(resolve_terrain(self.preset),  # type: ignore[type-var]
                                   surface=self.surface)


def _slopes(preset: str) -> list[ShapeCase]:
    return [ShapeCase(preset, FLAT, "level")] + [
        ShapeCase(preset, Surface(slope_deg=d), f"slope {d:+g} deg") for d in (-10, -5, 5, 10)]


SHAPE_CASES: tuple[ShapeCase, ...] = (
    *_slopes("rock"),
    *(ShapeCase("rock", family_surface("rough", d, 0), f"rough (generator, difficulty {d:g}, "
                f"seed 0: rms {family_surface('rough', d, 0).roughness_rms_m * 1e3:g} mm)")
      for d in (0.1, 0.2)),
    *_slopes("dry-sand"),
)
"""The grounds of the README's sensing-on-slopes table: rock and dry-sand level and at
-10, -5, +5, +10 degrees (uphill positive), and generated rough rock."""


@dataclass(frozen=True)
class ShapeErrorRow:
    """One case, the level estimator and the slope-aware one (each its own walk)."""

    case: ShapeCase
    level: SensingReport
    aware: SensingReport


def shape_error_rows(cases: tuple[ShapeCase, ...] = SHAPE_CASES, walk_s: float = 10.0
                     ) -> list[ShapeErrorRow]:
    """Each case walked ``walk_s`` (s) with the built-in table's gait of its class (Table 1 on
    rigid ground, soil on soil), once with the level estimator (the default) and once
    slope-aware."""
    aware = EstimatorSettings(slope_correction=True)
    rows = []
    for case in cases:
        ground = case.ground()
        table = TABLE1_GAITS if ground.uses_rigid_contact else SOIL_GAITS
        gait = table.gait_for(ground.terrain_class or TerrainClass.ROCK)
        rows.append(ShapeErrorRow(case, measure_sensing(ground, gait, walk_s),
                                  measure_sensing(ground, gait, walk_s, estimator=aware)))
    return rows
