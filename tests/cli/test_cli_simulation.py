"""The simulation commands end to end: output formats, files, and one-line errors (exit 2)."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import pytest

from tgpso.cli import main
from tgpso.model.scene import PHYSICS_VERSION
from tgpso.tasks import EvaluatorSettings

KEYS = ("terrain", "detected_terrain", "step_length_m", "step_height_m", "step_frequency_hz",
        "speed_mps", "com_z_std_m", "cot", "sinkage_m", "speed_score", "stability_score",
        "efficiency_score", "reward", "fitness", "failed", "violations")


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_evaluate_json_has_every_documented_key(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "evaluate", "--terrain", "sand", "--gait", "0.18,0.07,1", "--json")
    assert code == 0
    record = json.loads(out)
    for key in KEYS:
        assert key in record
    assert record["terrain"] == "sand" and record["detected_terrain"] == "sand"
    assert record["versions"]["mujoco"] == mujoco.__version__
    assert record["thresholds"]["source"].startswith("calibrated")
    # the settings it ran with, as every results file records them
    assert record["dt_s"] == 0.001 and record["physics_version"] == PHYSICS_VERSION
    assert record["protocol_version"] == 2 and record["weights_from"] == "detected"
    assert record["swing_profile"] == "body-cycloid"
    assert EvaluatorSettings.from_dict(record["evaluator"]) == EvaluatorSettings()


def test_evaluate_json_reports_the_time_step_it_ran_with(capsys: pytest.CaptureFixture[str]
                                                         ) -> None:
    code, out, _ = run(capsys, "evaluate", "--terrain", "rock", "--gait", "0.18,0.07,1",
                       "--json", "--dt", "0.0005")
    assert code == 0
    record = json.loads(out)
    assert record["dt_s"] == 0.0005 == record["evaluator"]["physics"]["timestep_s"]


def test_evaluate_table_is_readable(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "evaluate", "--terrain", "rock", "--gait", "0.18,0.07,1.0")
    assert code == 0
    assert "speed (m/s)" in out and "reward F" in out and "status" in out


def test_evaluate_accepts_a_user_terrain_file(capsys: pytest.CaptureFixture[str]) -> None:
    from tgpso.ground import example_terrain_path

    code, out, _ = run(capsys, "evaluate", "--terrain", str(example_terrain_path()),
                       "--gait", "0.1,0.05,1", "--json")
    assert code == 0 and not json.loads(out)["failed"]


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["evaluate", "--terrain", "lava", "--gait", "0.1,0.1,1"], "unknown terrain"),
        (["evaluate", "--terrain", "rock", "--gait", "0.1,0.1"], "expected 3"),
        (["evaluate", "--terrain", "rock", "--gait", "a,b,c"], "not 3 numbers"),
        (["evaluate", "--terrain", "rock", "--gait", "0.4,0.1,1"], "[0, 0.3]"),
        (["evaluate", "--terrain", "rock", "--gait", "0.1,0.1,3"], "[0.5, 2]"),
        (["evaluate", "--terrain", "rock", "--gait", "0.1,nan,1"], "finite"),
        (["evaluate", "--terrain", "rock", "--gait", "0.1,0.1,1", "--dt", "0"], "timestep"),
        (["evaluate", "--terrain", "rock", "--gait", "0.1,0.1,1", "--walk-s", "2"], "too short"),
        (["evaluate", "--terrain", "rock", "--gait", "0.1,0.1,1", "--thresholds", "x"], "one of"),
        (["evaluate", "--terrain", "rock", "--gait", "0.1,0.1,1", "--thresholds", "table1"],
         "use true-table1, true-soil"),
        (["evaluate", "--gait", "0.1,0.1,1"], "--terrain"),
        (["nonsense"], "invalid choice"),
    ],
)
def test_bad_input_exits_2_with_one_line(
    capsys: pytest.CaptureFixture[str], argv: list[str], needle: str
) -> None:
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in err


@pytest.mark.parametrize(
    "text",
    [
        "name = 'x'\nstiffness = 1e6\n",  # incomplete
        "name = 'x'\nstiffness = [1\n",  # broken TOML
        "name='x'\nstiffness='soft'\ndamping=1\nstatic_friction=0.5\ndynamic_friction=0.4\n"
        "density=1500\n",  # wrong type
    ],
)
def test_bad_terrain_files_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, text: str
) -> None:
    path = tmp_path / "t.toml"
    path.write_text(text)
    code, _, err = run(capsys, "evaluate", "--terrain", str(path), "--gait", "0.1,0.1,1")
    assert code == 2 and len(err.strip().splitlines()) == 1 and str(path) in err


def test_model_writes_a_scene_that_compiles(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out_file = tmp_path / "scene.xml"
    code, out, _ = run(capsys, "model", "--terrain", "clay", "--out", str(out_file))
    assert code == 0 and "wrote" in out
    model = mujoco.MjModel.from_xml_path(str(out_file))
    assert model.npair == 6 and model.nu == 18


def test_terrains_lists_every_preset(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "terrains", "--json")
    assert code == 0
    presets = json.loads(out)["presets"]
    assert set(presets) == {"rock", "rock-exact", "sand", "clay", "dry-sand", "wet-loam",
                            "clayey-soil", "mars-simulant", "lunar-soil"}
    assert {k: v["model"] for k, v in presets.items() if v["model"] != "bekker-wong"} == {
        k: "spring-damper" for k in ("rock", "rock-exact", "sand", "clay")}
    code, out, _ = run(capsys, "terrains")
    assert "dry-sand" in out and "bekker-wong" in out


def test_calibrate_writes_thresholds_that_evaluate_reads(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "thr.json"
    code, out, _ = run(capsys, "calibrate", "--out", str(path))
    assert code == 0 and "thresholds" in out
    code, out, _ = run(capsys, "evaluate", "--terrain", "clay", "--gait", "0.18,0.07,1",
                       "--thresholds", str(path), "--json")
    record = json.loads(out)
    assert code == 0 and record["detected_terrain"] == "clay"
    assert record["thresholds"]["source"].startswith("tgpso calibrate")


def test_bench_prints_the_figures(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "bench", "--gaits", "2", "--repeats", "1", "--json")
    figures = json.loads(out)
    assert code == 0
    for key in ("raw_steps_per_s", "eval_steps_per_s_1", "eval_steps_per_s_2", "batch2_wall_s",
                "raw_speedup_2_over_1"):
        assert figures[key] > 0


@pytest.mark.parametrize(("old", "new", "kind"), [
    ("calibrated", "true-table1", "true"), ("soil", "true-soil", "true"),
    ("paper", "true-paper-m", "true"), ("paper-mm", "true-paper-mm", "true"),
    ("table1", "estimate-table1", "estimate"), ("soil", "estimate-soil", "estimate")])
def test_an_old_threshold_name_warns_in_one_line_and_gives_the_same_values(
        capsys: pytest.CaptureFixture[str], old: str, new: str, kind: str) -> None:
    from tgpso.cli.common import thresholds_from_arg
    from tgpso.terrain.threshold_sets import Classifies

    assert thresholds_from_arg(new, Classifies(kind)) == thresholds_from_arg(old, Classifies(kind))
    out, err = capsys.readouterr()
    assert out == "" and err == (f"tgpso: warning: --thresholds {old} is deprecated; use {new} "
                                 "(the same values)\n")
