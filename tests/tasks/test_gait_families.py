"""Every gait family through the evaluator: the contract (stands, walks at L f, never falls, no
MuJoCo warning), more legs in stance -> more support and less load per foot, and the records."""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pytest

from tgpso.api import evaluate
from tgpso.cli import main
from tgpso.gait.families import DUTY_PARAMETER, FAMILIES, RIPPLE, TRIPOD, GaitFamily
from tgpso.gait.params import FIXED_GAIT, GaitParams
from tgpso.gait.trajectory import swing_mask
from tgpso.ground import resolve_terrain
from tgpso.metrics.stability import support_margin_m
from tgpso.metrics.window import window_slice
from tgpso.robot import DEFAULT_ROBOT
from tgpso.signals import Signals
from tgpso.sim.diagnostics import walk_warnings
from tgpso.tasks import EVALUATION_COLUMNS, Evaluation, Evaluator, record_columns

MID = GaitParams(0.15, 0.08, 1.0)
"""A gait in the middle of the box."""


@dataclass(frozen=True)
class Walk:
    evaluation: Evaluation
    signals: Signals
    warnings: dict[str, int]
    family: GaitFamily

    def window(self) -> slice:
        return window_slice(self.signals.time_s, self.evaluation.window_s)

    def scheduled_stance(self) -> np.ndarray:
        return ~swing_mask(MID, self.signals.time_s, self.family)[self.window()]


def _walk(ground: str, family: GaitFamily) -> Walk:
    with Evaluator(resolve_terrain(ground), family=family) as ev:
        control, error = ev.control(MID)
        trace = ev.sim.trace(ev.sim.open_loop_one(control), 0, error)
        warnings = walk_warnings(ev.sim.scene, control, ev.settings.protocol.settle_s)
        result = ev.evaluate_one(MID)
    assert trace.signals is not None
    return Walk(result, trace.signals, warnings, family)


@pytest.fixture(scope="module")
def rock() -> Iterator[dict[str, Walk]]:
    yield {name: _walk("rock", f) for name, f in FAMILIES.items()}


@pytest.fixture(scope="module")
def loam() -> Iterator[dict[str, Walk]]:
    yield {name: _walk("wet-loam", f) for name, f in FAMILIES.items()}


@pytest.mark.parametrize("name", list(FAMILIES))
def test_every_family_stands_and_walks_at_l_f_on_rock_without_a_warning(
        rock: dict[str, Walk], name: str) -> None:
    walk = rock[name]
    r = walk.evaluation
    assert not r.failed and r.metrics is not None
    assert r.outcome == "walked"  # neither fell nor got stuck
    assert r.metrics.min_body_clearance_m > 0.2
    assert r.metrics.speed_mps == pytest.approx(MID.ideal_speed_mps, rel=0.1)
    assert walk.warnings == {}
    # the feet stand about as long as the family says (force-detected stance)
    assert r.metrics.duty_factor == pytest.approx(walk.family.duty_factor, abs=0.06)


def test_more_legs_in_stance_give_more_support_and_less_load_per_foot_on_rock(
        rock: dict[str, Walk]) -> None:
    margin = {n: w.evaluation.metrics.support_margin for n, w in rock.items()  # type: ignore[union-attr]
              if w.evaluation.metrics is not None}
    assert margin["tetrapod"] > margin["tripod"] and margin["ripple"] > margin["tripod"]
    # the scheduled stance polygon holds the COM further in as the duty factor grows
    geometric = []
    load = []
    for w in rock.values():  # registry order: duty factor 1/2, 2/3, 3/4, 5/6
        s, sl = w.signals, w.window()
        stance = w.scheduled_stance()
        geometric.append(support_margin_m(s.foot_pos_m[sl][:, :, :2], stance,
                                          s.com_pos_m[sl][:, :2]).mean())
        load.append(s.foot_force_n[sl][stance].mean())
    assert np.all(np.diff(geometric) > 0)
    assert np.all(np.diff(load) < 0)
    # about the weight shared by the feet in stance: m g / (6 beta)
    share = [DEFAULT_ROBOT.weight_n / (6 * w.family.duty_factor) for w in rock.values()]
    np.testing.assert_allclose(load, share, rtol=0.05)


def test_on_wet_loam_the_tripod_loads_a_stance_foot_most_and_the_wave_least(
        loam: dict[str, Walk]) -> None:
    load = {n: w.signals.foot_force_n[w.window()][w.scheduled_stance()].mean()
            for n, w in loam.items()}
    assert load["tripod"] > max(load["tetrapod"], load["ripple"], load["wave"])
    assert load["wave"] < min(load["tetrapod"], load["ripple"])
    for w in loam.values():
        assert w.evaluation.outcome == "walked" and w.warnings == {}


def test_the_tripod_family_is_the_evaluator_of_before(rock_evaluator: Evaluator) -> None:
    with Evaluator(resolve_terrain("rock"), nthread=2, family=TRIPOD) as ev:
        explicit = ev.evaluate_one(FIXED_GAIT).to_dict()
    default = rock_evaluator.evaluate_one(FIXED_GAIT).to_dict()
    assert explicit == default and tuple(default) == EVALUATION_COLUMNS


def test_records_carry_the_family_and_its_named_parameters(rock: dict[str, Walk]) -> None:
    wave = rock["wave"].evaluation.to_dict()
    assert wave["gait_family"] == "wave" and DUTY_PARAMETER not in wave
    assert set(wave) == set(EVALUATION_COLUMNS) | {"gait_family"}
    assert tuple(wave) == record_columns(rock["wave"].family)
    assert record_columns(RIPPLE)[2:7] == ("gait_family", "step_length_m", "step_height_m",
                                           "step_frequency_hz", DUTY_PARAMETER)
    ripple = evaluate("rock", (0.15, 0.08, 1.0, 0.7), gait_family="ripple")
    record = ripple.to_dict()
    assert record["gait_family"] == "ripple" and record[DUTY_PARAMETER] == 0.7
    assert ripple.family == RIPPLE.with_duty_factor(0.7)
    assert math.isfinite(record["speed_mps"])


def test_api_and_cli_give_the_family_s_numbers(rock: dict[str, Walk],
                                               capsys: pytest.CaptureFixture[str]) -> None:
    via_api = evaluate("rock", MID, gait_family="tetrapod").to_dict()
    assert via_api == rock["tetrapod"].evaluation.to_dict()
    assert main(["evaluate", "--terrain", "rock", "--gait", "0.15,0.08,1.0", "--gait-family",
                 "tetrapod", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["gait_family"] == "tetrapod"
    assert record["speed_mps"] == via_api["speed_mps"]


def test_the_tripod_json_gains_only_the_family_field(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["evaluate", "--terrain", "rock", "--gait", "0.18,0.07,1", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["gait_family"] == "tripod" and DUTY_PARAMETER not in record


@pytest.mark.parametrize(("argv", "message"), [
    (["--gait-family", "pentapod"], "--gait-family: unknown 'pentapod'; expected one of"),
    (["--gait-family", "ripple", "--gait", "0.15,0.08,1,0.5"], "outside the allowed range"),
    (["--gait-family", "wave", "--gait", "0.15,0.08,1,0.8"], "expected 3 comma-separated"),
    (["--gait-family", "ripple", "--gait", "0.15,0.08,1,0.7,2"], "takes 3 or 4"),
])
def test_bad_families_and_parameters_are_one_line_errors(
        argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    base = ["evaluate", "--terrain", "rock", "--gait", "0.15,0.08,1"]
    code = main(base + argv)
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
