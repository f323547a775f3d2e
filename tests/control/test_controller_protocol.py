"""The controller protocol: any controller walks a course and is scored from its log; it sees
the sensed traces only, unless it declares privileged ones on purpose."""

from __future__ import annotations

import json
from collections.abc import Iterator

import numpy as np
import pytest

from tgpso.cli.common import dumps
from tgpso.control import (
    TABLE1_GAITS,
    AdaptiveController,
    AdaptiveSettings,
    ControlContext,
    ControllerError,
    Decision,
    GaitSchedule,
    robot_thresholds,
)
from tgpso.control.oracle import ORACLE_CHANNELS
from tgpso.control.protocol import Controller, missing_members
from tgpso.gait.params import FIXED_GAIT, GaitParams
from tgpso.ground.courses import Course, parse_course
from tgpso.sim import Simulator
from tgpso.sim.sensed import SensedSoFar
from tgpso.tasks.course import CourseResult, CourseSettings, course_simulator, walk_controller
from tgpso.tasks.course_records import course_record

SETTINGS = CourseSettings(max_time_s=2.5)


@pytest.fixture(scope="module")
def course() -> Course:
    return parse_course("rock:0.4,clay:0.4")


@pytest.fixture(scope="module")
def sim(course: Course) -> Iterator[Simulator]:
    with course_simulator(course, SETTINGS) as s:
        yield s


class Fixed:
    """A gait choice every cycle; optionally reads one trace of the record each time."""

    def __init__(self, gait: GaitParams = FIXED_GAIT, reads: str | None = None) -> None:
        self.gait, self.reads = gait, reads
        self.log: list[Decision] = []

    def reset(self, context: ControlContext) -> None:
        self.log = []

    def decide(self, sensed: SensedSoFar, time_s: float) -> GaitParams:
        if self.reads is not None and sensed.latest is not None:
            getattr(sensed.latest, self.reads)
        self.log.append(Decision(time_s, None, float("nan"), self.gait))
        return self.gait


def _walk(sim: Simulator, course: Course, controller: object) -> CourseResult:
    return walk_controller(sim, course, controller, SETTINGS, "test")  # type: ignore[arg-type]


def _scored(r: CourseResult) -> dict:
    rec = course_record(r)
    return json.loads(dumps({k: rec[k] for k in ("time_s", "distance_m", "cot", "mean_reward",
                                                 "segments", "cycles", "landings")}))


def test_a_gait_choice_is_scored_as_the_built_in_schedule_of_it(sim: Simulator,
                                                               course: Course) -> None:
    mine, schedule = Fixed(), GaitSchedule(FIXED_GAIT)
    assert isinstance(mine, Controller) and isinstance(schedule, Controller)
    a, b = _walk(sim, course, mine), _walk(sim, course, schedule)
    assert len(a.cycles) >= 2 and len(a.decisions) == len(mine.log)
    assert _scored(a) == _scored(b)  # the task reads the log and the trace, nothing else
    assert a.description == {"controller": f"{__name__}:Fixed"}
    assert b.description["gait_table"]["gaits"]["clay"]["step_frequency_hz"] == 1.0


def test_reading_a_privileged_trace_fails_naming_it(sim: Simulator, course: Course) -> None:
    for name in ("ground_height_m", "foot_pos_m", "com_pos_m"):
        with pytest.raises(ControllerError, match=f"{name} is privileged") as info:
            _walk(sim, course, Fixed(reads=name))
        assert "Fixed: decide() at t = " in str(info.value)
    _walk(sim, course, Fixed(reads="foot_force_n"))  # a sensed one is there


def test_a_declared_privileged_trace_is_given(sim: Simulator, course: Course) -> None:
    oracle = Fixed(reads="ground_height_m")
    oracle.privileged_channels = {"ground_height_m"}  # type: ignore[attr-defined]
    assert _walk(sim, course, oracle).finished is False  # walked to the time limit


def test_the_oracle_reads_truth_only_through_its_declaration(sim: Simulator,
                                                             course: Course) -> None:
    robot = AdaptiveController(TABLE1_GAITS, AdaptiveSettings(robot_thresholds(False)))
    oracle = AdaptiveController(TABLE1_GAITS, AdaptiveSettings(robot_thresholds(False),
                                                               sensing="oracle"))
    assert robot.privileged_channels == frozenset()
    assert oracle.privileged_channels == ORACLE_CHANNELS
    assert _walk(sim, course, oracle).landings  # given the truth, it senses
    oracle.privileged_channels = frozenset()  # the same sensing without the grant
    with pytest.raises(ControllerError, match=r"(foot_pos_m|ground_height_m) is privileged"):
        _walk(sim, course, oracle)


def test_breaking_the_protocol_is_one_clear_error(sim: Simulator, course: Course) -> None:
    class Silent(Fixed):
        def decide(self, sensed: SensedSoFar, time_s: float) -> GaitParams:
            return self.gait

    with pytest.raises(ControllerError, match="logged 0 decisions; log exactly one"):
        _walk(sim, course, Silent())

    class Broken(Fixed):
        def decide(self, sensed: SensedSoFar, time_s: float) -> GaitParams:
            raise ZeroDivisionError("oops")

    with pytest.raises(ControllerError, match=r"Broken: decide\(\) at t = 0.000 s failed: "
                                              "ZeroDivisionError: oops"):
        _walk(sim, course, Broken())

    class Wrong(Fixed):
        def decide(self, sensed: SensedSoFar, time_s: float) -> np.ndarray:  # type: ignore[override]
            self.log.append(Decision(time_s, None, float("nan"), None))
            return np.zeros(18)

    with pytest.raises(ValueError, match="targets of shape"):
        _walk(sim, course, Wrong())


def test_a_description_that_fails_is_one_line(sim: Simulator, course: Course) -> None:
    class Vague(Fixed):
        def describe(self) -> dict:
            raise KeyError("speed")

    with pytest.raises(ValueError, match=r"Vague: describe\(\) failed: KeyError: 'speed'$"):
        _walk(sim, course, Vague())


def test_a_decision_names_a_class_or_none() -> None:
    assert Decision(0.0, "clay", 0.01, FIXED_GAIT).detected == "clay"
    with pytest.raises(ValueError, match="rock, sand, clay or None"):
        Decision(0.0, "mud", 0.01, FIXED_GAIT)
    assert missing_members(object()) == ["reset()", "decide()", "log"]
    assert missing_members(Fixed()) == []


def test_the_context_seeds_and_checks() -> None:
    a, b = ControlContext(0.001, seed=4).rng(), ControlContext(0.001, seed=4).rng()
    assert a.random() == b.random()
    with pytest.raises(ValueError, match="dt_s"):
        ControlContext(0.0)


def test_a_schedule_logs_each_cycle_and_switches_on_time(sim: Simulator, course: Course) -> None:
    fast = GaitParams(0.3, 0.03, 2.0)
    schedule = GaitSchedule(FIXED_GAIT, changes={2: fast})
    r = _walk(sim, course, schedule)
    assert schedule.gait_per_cycle[:2] == [FIXED_GAIT] * 2 and schedule.gait_per_cycle[2] == fast
    assert [c.step_frequency_hz for c in r.cycles[:3]] == [1.0, 1.0, 2.0]
    assert r.description["gait_schedule"]["changes"] == {"2": fast.as_tuple()}
    assert all(c.detected is None for c in r.cycles)  # it senses nothing without detection
