"""Sensing that knows the slope: the stance plane, support groups of any gait family, and
gait tables indexed by the sensed slope and roughness."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from tgpso.control import (
    TABLE1_GAITS,
    AdaptiveController,
    AdaptiveSettings,
    GaitTable,
    estimate_sinkage,
    gait_table_from_toml,
)
from tgpso.control.detection import GroundDetector
from tgpso.control.gait_table import GaitBin
from tgpso.control.oracle import oracle_sinkage_m
from tgpso.control.scheduled import GaitSchedule
from tgpso.control.sensing import EstimatorSettings, landing_groups, stance_plane
from tgpso.gait.families import FAMILIES, TETRAPOD, TRIPOD
from tgpso.gait.params import GaitParams
from tgpso.ground import resolve_terrain
from tgpso.ground.courses import Course
from tgpso.ground.surface import Surface
from tgpso.robot import TRIPOD_GROUPS
from tgpso.sim import Simulator
from tgpso.sim.sensed import SensedSignals
from tgpso.tasks.course import CourseSettings, course_simulator, walk_controller
from tgpso.terrain.thresholds import CALIBRATED_THRESHOLDS

ROCK_GAIT = TABLE1_GAITS.gait_for("rock")
AWARE = EstimatorSettings(slope_correction=True)


def test_the_tripods_land_on_each_other() -> None:
    tripod = landing_groups(TRIPOD)
    assert tripod.groups == TRIPOD_GROUPS
    assert tripod.supports == (TRIPOD_GROUPS[1], TRIPOD_GROUPS[0])


@pytest.mark.parametrize("name", list(FAMILIES))
def test_every_group_lands_on_the_legs_standing_before_it(name: str) -> None:
    family = FAMILIES[name]
    lg = landing_groups(family)
    assert lg.groups == family.support_groups
    for group, support in zip(lg.groups, lg.supports, strict=True):
        assert set(group).isdisjoint(support)
        # every family keeps at least three feet down while a group swings
        assert len(support) == round(6 * family.duty_factor)
    assert landing_groups(TETRAPOD).supports[0] == (0, 1, 3, 4)


def _plane_points(slope_deg: float, sinkage_m: float, roughness: np.ndarray | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
    grade = math.tan(math.radians(slope_deg))
    land = np.array([[0.4, 0.3, 0.0], [0.05, -0.35, 0.0], [-0.3, 0.3, 0.0]])
    sup = np.array([[0.25, -0.3, 0.0], [-0.05, 0.35, 0.0], [-0.45, -0.3, 0.0]])
    land[:, 2] = grade * land[:, 0]
    sup[:, 2] = grade * sup[:, 0] - sinkage_m
    if roughness is not None:
        sup[:, 2] += roughness
    centre = sup.mean(axis=0)
    return land - centre, sup - centre


def test_the_stance_plane_recovers_slope_and_sinkage() -> None:
    land, sup = _plane_points(10.0, 0.02)
    sinkage, incline, slope, rough = stance_plane(land, sup, np.array([1.0, 0.0]), 3)
    assert sinkage == pytest.approx(0.02, abs=1e-12)
    assert incline == pytest.approx(10.0) and slope == pytest.approx(10.0)
    assert rough == pytest.approx(0.0, abs=1e-12)
    # walking the other way, the same plane is downhill
    assert stance_plane(land, sup, np.array([-1.0, 0.0]), 3)[2] == pytest.approx(-10.0)
    # the level reading (landing minus support heights) is off by the slope's rise
    assert np.mean(land[:, 2]) - 0.0 > 0.02 + 0.01
    # rough ground leaves a residual
    bumpy = _plane_points(0.0, 0.02, np.array([0.01, -0.01, 0.0]))
    assert stance_plane(*bumpy, np.array([1.0, 0.0]), 3)[3] > 1e-3


def test_four_feet_fix_no_plane() -> None:
    land, sup = _plane_points(5.0, 0.01)
    assert all(math.isnan(v) for v in stance_plane(land[:1], sup, np.array([1.0, 0.0]), 3))


def _walk(ground: object, steps: int, gait: GaitParams = ROCK_GAIT) -> SensedSignals:
    with Simulator(ground) as sim:  # type: ignore[arg-type]
        trace = sim.closed_loop(GaitSchedule(gait, sim.dt_s), max_steps=steps)
    assert trace.failure is None and trace.signals is not None
    return trace.signals  # type: ignore[return-value]


def _estimates(s: object, settings: EstimatorSettings | None) -> list:
    est = estimate_sinkage(s.joint_pos_rad, s.body_quat, s.foot_force_n,  # type: ignore[attr-defined]
                           s.dt_s, ROCK_GAIT.period_s, settings=settings)  # type: ignore[attr-defined]
    return [e for e in est if e.time_s > 2 * ROCK_GAIT.period_s]


@pytest.mark.parametrize("slope_deg", [-10.0, 10.0])
def test_a_rock_slope_is_no_longer_read_as_sinkage(slope_deg: float) -> None:
    ground = dataclasses.replace(resolve_terrain("rock"), surface=Surface(slope_deg=slope_deg))
    s = _walk(ground, 3000)
    level, aware = _estimates(s, None), _estimates(s, AWARE)
    assert len(aware) >= 6
    truth = np.array([oracle_sinkage_m(s, e) for e in aware])  # type: ignore[arg-type]
    level_error = np.mean([e.sinkage_m for e in level]) - truth.mean()
    aware_error = np.array([e.sinkage_m for e in aware]) - truth
    assert abs(level_error) > 0.01  # a 10 degree slope biases the level reading by ~2 cm
    assert abs(aware_error.mean()) < 1e-3  # the target
    assert all(e.slope_corrected for e in aware)
    assert np.median([e.slope_deg for e in aware]) == pytest.approx(slope_deg, abs=0.5)


def test_level_ground_reads_the_same_to_the_bit() -> None:
    s = _walk(resolve_terrain("clay"), 3000)
    level, aware = _estimates(s, None), _estimates(s, AWARE)
    assert [e.sinkage_m for e in level] == [e.sinkage_m for e in aware]
    assert not any(e.slope_corrected for e in aware)
    assert max(e.inclination_deg for e in aware) < 0.1
    assert EstimatorSettings().slope_correction is False


def test_a_tetrapod_lands_in_pairs_and_is_classified_over_three_landings() -> None:
    ground = resolve_terrain("dry-sand")
    gait = GaitParams(0.2, 0.06, 1.2)
    settings = AdaptiveSettings(CALIBRATED_THRESHOLDS)
    controller = AdaptiveController(GaitTable.uniform(gait, "one gait"), settings,
                                    family=TETRAPOD)
    course = Course(((ground, 100.0),), spec="dry-sand")
    with course_simulator(course, CourseSettings(max_time_s=6.0)) as sim:
        result = walk_controller(sim, course, controller, CourseSettings(max_time_s=6.0), "t")
    landings = [ln for d in result.decisions for ln in d.landings]
    late = [ln for ln in landings if ln.estimate.time_s > 2 * gait.period_s]
    assert len(late) >= 6
    for ln in late:
        group = next(g for g in TETRAPOD.support_groups if ln.estimate.landing_feet[0] in g)
        assert set(ln.estimate.landing_feet) <= set(group)
        assert set(ln.estimate.support_feet) <= set(landing_groups(TETRAPOD).supports[
            TETRAPOD.support_groups.index(group)])
    for k in range(2, len(landings)):
        assert landings[k].classified_m == max(ln.sinkage_m for ln in landings[k - 2:k + 1])
    errors = [r.estimated_sinkage_m - r.true_sinkage_m for r in result.landings
              if r.time_s > 2 * gait.period_s]
    assert abs(np.mean(errors)) < 1e-3
    assert controller.describe()["gait_family"] == "tetrapod"


def test_a_tripod_detector_still_classifies_two_landings() -> None:
    detector = GroundDetector(AdaptiveSettings(CALIBRATED_THRESHOLDS), 0.001)
    assert detector.family == TRIPOD and len(landing_groups(detector.family).groups) == 2
    assert detector.shape.slope_deg == 0.0 and detector.shape.roughness_m == 0.0


def _table_file(tmp_path: Path, extra: list[str]) -> Path:
    lines = []
    for cls in ("rock", "sand", "clay"):
        lines += [f"[{cls}]", "step_length_m = 0.2", "step_height_m = 0.05",
                  "step_frequency_hz = 1.0"]
    path = tmp_path / "t.toml"
    path.write_text("\n".join(lines + extra))
    return path


def test_a_table_with_slope_and_roughness_bins(tmp_path: Path) -> None:
    path = _table_file(tmp_path, [
        "[[bin]]", 'class = "rock"', "min_slope_deg = 5.0", "step_length_m = 0.15",
        "step_height_m = 0.05", "step_frequency_hz = 1.0",
        "[[bin]]", 'class = "rock"', "min_roughness_m = 0.002", "max_roughness_m = 0.5",
        "step_length_m = 0.2", "step_height_m = 0.08", "step_frequency_hz = 1.0"])
    table = gait_table_from_toml(path)
    assert table.gait_for("rock") == GaitParams(0.2, 0.05, 1.0)  # level and smooth
    assert table.gait_for("rock", 7.0) == GaitParams(0.15, 0.05, 1.0)
    assert table.gait_for("rock", -7.0) == GaitParams(0.2, 0.05, 1.0)  # downhill: no bin
    assert table.gait_for("rock", 0.0, 0.01) == GaitParams(0.2, 0.08, 1.0)
    assert table.gait_for("sand", 7.0) == GaitParams(0.2, 0.05, 1.0)
    assert table.as_dict()["bins"][0] == {"class": "rock", "min_slope_deg": 5.0,
                                          "step_length_m": 0.15, "step_height_m": 0.05,
                                          "step_frequency_hz": 1.0}
    assert "bins" not in TABLE1_GAITS.as_dict()


@pytest.mark.parametrize(("extra", "match"), [
    (["[[bin]]", 'class = "mud"', "step_length_m = 0.2", "step_height_m = 0.05",
      "step_frequency_hz = 1.0"], "unknown class 'mud'"),
    (["[[bin]]", 'class = "rock"', "slope = 3", "step_length_m = 0.2",
      "step_height_m = 0.05", "step_frequency_hz = 1.0"], "unknown key"),
    (["[[bin]]", 'class = "rock"', "min_slope_deg = 5", "max_slope_deg = 1",
      "step_length_m = 0.2", "step_height_m = 0.05", "step_frequency_hz = 1.0"], "below"),
    (["[[bin]]", 'class = "rock"', "step_length_m = 0.2"], "missing step_height_m"),
])
def test_a_bad_bin_is_one_line(tmp_path: Path, extra: list[str], match: str) -> None:
    with pytest.raises(ValueError, match=match) as info:
        gait_table_from_toml(_table_file(tmp_path, extra))
    assert "\n" not in str(info.value) and "bin 1" in str(info.value)


def test_the_adaptive_controller_walks_the_slope_bins_gait_uphill() -> None:
    climb = GaitParams(0.2, 0.03, 1.5)
    table = dataclasses.replace(TABLE1_GAITS, bins=(GaitBin("rock", climb, min_slope_deg=5.0),))
    ground = dataclasses.replace(resolve_terrain("rock"), surface=Surface(slope_deg=10.0))
    course = Course(((ground, 100.0),), spec="rock slope")
    settings = CourseSettings(max_time_s=6.0)
    detected = []
    for estimator in (EstimatorSettings(), AWARE):
        controller = AdaptiveController(table, AdaptiveSettings(CALIBRATED_THRESHOLDS,
                                                                estimator=estimator))
        with course_simulator(course, settings) as sim:
            result = walk_controller(sim, course, controller, settings, "adaptive")
        detected.append(result.decisions[-1].detected)
    # the level reading takes the climb's 2 cm rise for clay; slope-aware it is rock, uphill
    assert detected == ["clay", "rock"]
    walked = [d.gait for d in result.decisions if d.detected is not None]
    assert walked and walked[-1] == climb
