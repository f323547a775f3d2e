"""The course task: a short mixed course walked, sensed, switched and scored, reproducibly."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from tgpso.control import SOIL_GAITS, AdaptiveSettings, GaitTable, robot_thresholds
from tgpso.gait.params import FIXED_GAIT
from tgpso.ground.courses import Course, parse_course
from tgpso.sim import Simulator
from tgpso.tasks.course import CourseResult, CourseSettings, course_simulator, walk_course
from tgpso.tasks.course_records import (
    SEGMENT_COLUMNS,
    captions,
    comparison_row,
    course_record,
)

SETTINGS = CourseSettings(max_time_s=30.0)


@pytest.fixture(scope="module")
def course() -> Course:
    return parse_course("rock:1.5,dry-sand:2")


@pytest.fixture(scope="module")
def sim(course: Course) -> Iterator[Simulator]:
    with course_simulator(course, SETTINGS) as s:
        yield s


@pytest.fixture(scope="module")
def adaptive(sim: Simulator, course: Course) -> CourseResult:
    return walk_course(sim, course, SOIL_GAITS, AdaptiveSettings(robot_thresholds(True)),
                       SETTINGS, "adaptive")


def test_the_robot_senses_the_soil_and_switches_gait(adaptive: CourseResult) -> None:
    r = adaptive
    assert r.finished and not r.fell and r.failure is None
    assert r.distance_m == pytest.approx(3.5, abs=0.05)
    rock, sand = r.segments
    assert rock.detected == "rock" and sand.detected == "sand"
    assert sand.detection_latency_cycles is not None and sand.detection_latency_cycles <= 2
    gaits = [(c.step_length_m, c.step_height_m, c.step_frequency_hz) for c in r.cycles]
    sand_gait = SOIL_GAITS.gait_for("sand").as_tuple()
    first = gaits.index(sand_gait)
    assert set(gaits[:first]) == {SOIL_GAITS.gait_for("rock").as_tuple()}
    assert r.cycles[first].detected == "sand"  # switched at the boundary after the detection
    assert 0.7 <= r.classification_accuracy <= 1.0
    # the estimator's error on dry sand: a few per cent of its ~2.5 cm sinkage
    assert abs(sand.estimator_error_m) < 0.1 * sand.mean_sinkage_m


def test_same_inputs_same_bits(sim: Simulator, course: Course, adaptive: CourseResult) -> None:
    again = walk_course(sim, course, SOIL_GAITS, AdaptiveSettings(robot_thresholds(True)),
                        SETTINGS, "adaptive")
    a, b = course_record(adaptive), course_record(again)
    a.pop("wall_s"), b.pop("wall_s")
    assert a == b


def test_the_record_has_the_issue_keys(adaptive: CourseResult) -> None:
    rec = course_record(adaptive)
    for key in ("time_s", "distance_m", "cot", "fell", "classification_accuracy", "segments"):
        assert key in rec
    for key in ("terrain", "detected", "detection_latency_cycles", "mean_reward", "cot",
                "mean_sinkage_m", "estimated_sinkage_m"):
        assert key in rec["segments"][0]
    assert tuple(rec["segments"][0]) == SEGMENT_COLUMNS
    assert rec["sensing"] == "robot" and "encoders" in rec["sensing_note"]
    assert comparison_row(adaptive)["strategy"] == "adaptive"


def test_captions_follow_the_walk(adaptive: CourseResult, sim: Simulator) -> None:
    caps = captions(adaptive, 10.0, sim.dt_s)
    assert len(caps) == int(adaptive.cycles[-1].stop_s * 10)
    assert caps[0].terrain == "rock" and caps[-1].detected == "sand"
    assert "detected sand" in caps[-1].text


def test_a_fixed_gait_still_senses_but_never_switches(sim: Simulator, course: Course) -> None:
    r = walk_course(sim, course, GaitTable.uniform(FIXED_GAIT, "fixed"),
                    AdaptiveSettings(robot_thresholds(True)), SETTINGS, "fixed")
    assert {(c.step_length_m, c.step_height_m, c.step_frequency_hz)
            for c in r.cycles} == {FIXED_GAIT.as_tuple()}
    assert np.isfinite(r.mean_reward)


def test_the_oracle_is_labelled_and_classifies_the_truth(sim: Simulator,
                                                         course: Course) -> None:
    r = walk_course(sim, course, SOIL_GAITS,
                    AdaptiveSettings(robot_thresholds(True), sensing="oracle"), SETTINGS, "x")
    assert course_record(r)["sensing"] == "oracle"
    assert [s.detected for s in r.segments] == ["rock", "sand"]


def test_the_api_walks_a_controller_instance() -> None:
    import tgpso
    from tgpso.control.plugin import load_controller

    example = Path(__file__).resolve().parents[2] / "examples/controllers/slow_on_soft.py"
    mine = load_controller(f"{example}:SlowOnSoft")
    r = tgpso.course("rock:0.5,dry-sand:0.5", mine, settings=CourseSettings(max_time_s=8.0))
    assert r.strategy == "SlowOnSoft" and r.finished
    assert len(r.decisions) == len(mine.log) == len(r.cycles)  # scored from its own log
    assert r.cycles[-1].detected == "sand" and r.cycles[-1].step_height_m == 0.1
    default = tgpso.course("rock:0.5", settings=CourseSettings(max_time_s=3.0))
    assert default.strategy == "adaptive" and "gait_table" in default.description


def test_the_usage_snippet_for_a_controller_runs() -> None:
    import re
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[2]
    usage = (root / "docs" / "USAGE.md").read_text()
    section = usage.split("## Writing a controller", 1)[1].split("\n## ", 1)[0]
    (code,) = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    done = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True,
                          text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.startswith("True ") and "'sand'" in done.stdout
