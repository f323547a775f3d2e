"""`tgpso sensitivity`: the plausible ranges and the variants made from them, the band, failed
evaluations and configurations, one tiny run end to end, and bad input refused in one line."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import pytest

import tgpso.tasks
from tgpso.cli import main
from tgpso.ground import BekkerWong, resolve_terrain
from tgpso.landscape.sensitivity import (
    NOMINAL,
    PARAMETERS,
    RangeRule,
    band,
    make_variants,
    parse_parameters,
    plausible_range,
    soil_of,
)
from tgpso.landscape.sensitivity_run import (
    DEFAULT_STEPS,
    SensitivityConfig,
    run_configuration,
    run_sensitivity,
    simplex_axes,
)
from tgpso.robot import DEFAULT_ROBOT
from tgpso.tasks import EvaluatorSettings

LANDSCAPE = Path(__file__).resolve().parents[2] / "docs/results/soil/full/landscape/dry-sand"


def soil(name: str) -> BekkerWong:
    return soil_of(resolve_terrain(name))


# ---- ranges and variants ---------------------------------------------------------------------
@pytest.mark.parametrize(("name", "low", "high"), [
    ("dry-sand", 0.010, 0.025), ("wet-loam", 0.010, 0.025),  # Wong's sand range
    ("clayey-soil", 0.003, 0.012), ("lunar-soil", 0.009, 0.036),  # x/ 2 about the nominal
    ("mars-simulant", 0.005, 0.020)])
def test_janosi_k_ranges_follow_the_soil_type(name: str, low: float, high: float) -> None:
    r = plausible_range("K", soil(name), DEFAULT_ROBOT)
    assert r.field == "shear_modulus_m"
    assert (r.low, r.high) == pytest.approx((low, high))
    assert r.rule.source


def test_unloading_and_pad_ranges() -> None:
    ku = plausible_range("k_u", soil("wet-loam"), DEFAULT_ROBOT)
    assert (ku.low, ku.high) == pytest.approx((ku.nominal / 5, ku.nominal * 5))
    assert ku.nominal == soil("wet-loam").unloading_pa_per_m
    pad = plausible_range("pad", soil("wet-loam"), DEFAULT_ROBOT)
    assert pad.nominal == DEFAULT_ROBOT.leg.pad_radius_m
    assert (pad.low, pad.high) == pytest.approx((0.06, 0.10))


def test_a_range_rule_is_exactly_one_of_bounds_factor_fraction() -> None:
    with pytest.raises(ValueError):
        RangeRule("x")
    with pytest.raises(ValueError):
        RangeRule("x", bounds=(0.1, 0.2), factor=2.0)
    with pytest.raises(ValueError):
        RangeRule("x", bounds=(0.2, 0.1))
    with pytest.raises(ValueError):
        RangeRule("x", factor=1.0)
    assert RangeRule("x", fraction=0.5).range_for(2.0) == (1.0, 3.0)


def test_each_variant_changes_one_field_only() -> None:
    nominal = soil("wet-loam")
    variants = make_variants(nominal, DEFAULT_ROBOT)
    assert [v.label for v in variants] == [NOMINAL, "K low", "K high", "k_u low", "k_u high",
                                           "pad low", "pad high"]
    assert variants[0].soil == nominal and variants[0].robot == DEFAULT_ROBOT
    for v in variants[1:]:
        soil_diff = {k for k, x in dataclasses.asdict(v.soil).items()
                     if dataclasses.asdict(nominal)[k] != x}
        leg_diff = {k for k, x in dataclasses.asdict(v.robot.leg).items()
                    if dataclasses.asdict(DEFAULT_ROBOT.leg)[k] != x}
        if v.parameter == "pad":
            assert soil_diff == set() and leg_diff == {"pad_radius_m"}
            assert v.robot.leg.pad_radius_m == v.value
            assert dataclasses.replace(v.robot, leg=DEFAULT_ROBOT.leg) == DEFAULT_ROBOT
        else:
            field = {"K": "shear_modulus_m", "k_u": "unloading_pa_per_m"}[v.parameter]
            assert soil_diff == {field} and leg_diff == set() and v.robot == DEFAULT_ROBOT
            assert getattr(v.soil, field) == v.value
    assert [v.label for v in make_variants(nominal, DEFAULT_ROBOT, ("pad",))] == [
        NOMINAL, "pad low", "pad high"]


def test_a_range_end_at_the_nominal_is_the_nominal_configuration() -> None:
    variants = make_variants(soil("dry-sand"), DEFAULT_ROBOT, ("K",))  # K = 1 cm, the low end
    assert variants[1].key == variants[0].key and variants[2].key != variants[0].key


def test_parse_parameters() -> None:
    assert parse_parameters("pad, K") == ("K", "pad")
    assert parse_parameters(",".join(PARAMETERS)) == PARAMETERS
    for bad in ("", "K,x", "k"):
        with pytest.raises(ValueError, match="--parameters"):
            parse_parameters(bad)


def test_only_soils_have_a_sensitivity() -> None:
    with pytest.raises(ValueError, match=r"^sensitivity: rock is not a deformable soil$"):
        soil_of(resolve_terrain("rock"))


def test_the_simplex_steps_inward_at_a_bound() -> None:
    axes, index = simplex_axes((0.3, 0.0, 1.0), DEFAULT_STEPS)
    assert index == (1, 0, 0)
    assert [list(a) for a in axes] == [[pytest.approx(0.28), 0.3], [0.0, 0.02],
                                       [1.0, pytest.approx(1.1)]]


# ---- the band --------------------------------------------------------------------------------
def _entry(parameter: str, nominal_gait: float, reoptimised: float,
           error: str | None = None) -> dict[str, Any]:
    return {"parameter": parameter, "end": "low", "error": error,
            "nominal_gait": {"reward": nominal_gait}, "reoptimised": {"reward": reoptimised}}


def test_the_band_is_min_max_over_the_variants_beside_the_nominal() -> None:
    entries = [_entry(NOMINAL, 0.64, 0.65), _entry("K", 0.70, 0.75), _entry("K", 0.60, 0.66),
               _entry("k_u", 0.69, 0.70), _entry("k_u", 0.0, 0.0, error="worker failed"),
               _entry("pad", 0.5, math.nan)]
    b = band(entries)
    assert b["nominal"] == {"reoptimised_reward": 0.65, "nominal_gait_reward": 0.64}
    assert b["variants"] == 5 and b["failed_variants"] == 1
    assert b["reoptimised_reward"] == {"min": 0.66, "max": 0.75, "spread": pytest.approx(0.09),
                                       "count": 3}
    assert b["nominal_gait_reward"]["min"] == 0.5 and b["nominal_gait_reward"]["max"] == 0.70
    assert b["by_parameter"]["K"]["reoptimised_reward"]["min"] == 0.66
    assert b["by_parameter"]["k_u"]["reoptimised_reward"]["count"] == 1
    assert b["by_parameter"]["pad"]["reoptimised_reward"] is None
    assert band([_entry(NOMINAL, 0.5, 0.5)])["reoptimised_reward"] is None


# ---- failures are recorded, not raised -------------------------------------------------------
class _Broken:
    """An evaluator whose every evaluation raises."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        pass

    def __enter__(self) -> _Broken:
        return self

    def __exit__(self, *exc: object) -> None:
        pass

    def evaluate_one(self, gait: object) -> Any:
        raise RuntimeError("boom")


def test_a_failed_evaluation_is_a_failed_record(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(tgpso.tasks, "Evaluator", _Broken)
    out = run_configuration(soil("dry-sand"), DEFAULT_ROBOT, EvaluatorSettings(),
                            (0.2, 0.05, 1.0), 3, DEFAULT_STEPS)
    assert out["error"] is None and out["evaluations"] == 4
    assert out["nominal_gait"]["failed"] and "boom" in out["nominal_gait"]["reason"]
    assert out["nominal_gait"]["reward"] == 0.0 and out["reoptimised"]["failed"]
    assert all(t["failed"] for t in out["trail"])


def test_a_configuration_that_cannot_run_is_recorded(monkeypatch: pytest.MonkeyPatch) -> None:
    class NoEvaluator:
        def __init__(self, *args: object, **kwargs: object) -> None:
            raise RuntimeError("no scene")

    monkeypatch.setattr(tgpso.tasks, "Evaluator", NoEvaluator)
    out = run_configuration(soil("dry-sand"), DEFAULT_ROBOT, EvaluatorSettings(),
                            (0.2, 0.05, 1.0), 3, DEFAULT_STEPS)
    assert out["error"] == "RuntimeError: no scene" and out["evaluations"] == 0


# ---- end to end ------------------------------------------------------------------------------
@pytest.mark.skipif(not (LANDSCAPE / "landscape.json").is_file(), reason="no committed landscape")
def test_a_tiny_run_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sens"
    argv = ["sensitivity", "--terrain", "dry-sand", "--landscape", str(LANDSCAPE),
            "--thresholds", "soil", "--budget", "2", "--parameters", "K", "--out", str(out),
            "--json", "--quiet"]
    assert main(argv) == 0
    printed = json.loads(capsys.readouterr().out)
    stored = json.loads((out / "sensitivity.json").read_text())
    assert printed.pop("out") == str(out) and printed == stored
    best = json.loads((LANDSCAPE / "landscape.json").read_text())["best"]
    assert stored["nominal_gait"] == [best["step_length_m"], best["step_height_m"],
                                      best["step_frequency_hz"]]
    labels = [(v["parameter"], v["end"]) for v in stored["variants"]]
    assert labels == [(NOMINAL, NOMINAL), ("K", "low"), ("K", "high")]
    nominal, low, high = stored["variants"]
    assert low["same_as_nominal"] and low["reoptimised"] == nominal["reoptimised"]
    assert high["shear_modulus_m"] == 0.025 and not high["same_as_nominal"]
    assert stored["configurations"] == 2 and stored["evaluations"] <= 2 * 3
    for v in stored["variants"]:
        assert v["error"] is None and 1 <= v["evaluations"] <= 3
        assert v["reoptimised"]["reward"] >= v["nominal_gait"]["reward"]
        assert v["nominal_gait"]["gait"] == stored["nominal_gait"]
    b = stored["band"]
    rewards = [v["reoptimised"]["reward"] for v in stored["variants"][1:]]
    assert b["reoptimised_reward"]["min"] == min(rewards)
    assert b["reoptimised_reward"]["max"] == max(rewards)
    assert b["nominal"]["reoptimised_reward"] == nominal["reoptimised"]["reward"]
    readme = (out / "README.md").read_text()
    assert stored["command"] in readme and "| K high | 2.5 cm |" in readme
    assert stored["command"].startswith("tgpso sensitivity --terrain dry-sand --landscape ")
    assert "--thresholds soil" in stored["command"]


@pytest.mark.parametrize(("typed", "written"), [
    ("true-table1", None), ("calibrated", None), ("true-soil", "true-soil"),
    ("soil", "soil")])
def test_the_recorded_command_names_thresholds_as_typed_unless_default(
        typed: str, written: str | None) -> None:
    from tgpso.cli import build_parser
    from tgpso.cli.sensitivity import command_line

    args = build_parser().parse_args(["sensitivity", "--terrain", "dry-sand", "--gait",
                                      "0.1,0.05,1", "--thresholds", typed])
    words = command_line(args).split()
    assert (words[words.index("--thresholds") + 1] if "--thresholds" in words else None
            ) == written


def test_a_pool_gives_what_this_process_gives() -> None:
    config = SensitivityConfig(terrain=soil("wet-loam"), gait=(0.1, 0.05, 1.0), budget=0,
                               parameters=("pad",))
    inline = run_sensitivity(config, workers=1)
    pooled = run_sensitivity(config, workers=1, pool=True)
    assert json.dumps(inline, sort_keys=True) == json.dumps(pooled, sort_keys=True)
    assert inline["evaluations"] == 3


@pytest.mark.parametrize(("args", "message"), [
    (["--terrain", "rock", "--gait", "0.1,0.05,1"], "sensitivity: rock is not a deformable soil"),
    (["--terrain", "dry-sand", "--landscape", "no/such/folder"], "is not a folder"),
    (["--terrain", "dry-sand", "--landscape", "."], "not a readable landscape folder"),
    (["--terrain", "dry-sand", "--gait", "0.1,0.05,1", "--parameters", "K,x"], "--parameters"),
    (["--terrain", "dry-sand", "--gait", "0.5,0.05,1"], "outside the allowed range"),
    (["--terrain", "dry-sand", "--gait", "0.1,0.05,1", "--budget", "-1"], "--budget"),
])
def test_bad_input_is_one_line_and_exit_2(args: list[str], message: str,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sensitivity", *args, "--quiet"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in captured.err
