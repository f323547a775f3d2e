"""`tgpso optimize --terrain ...`: the run folder, the JSON answer, resume and refusals."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tgpso.cli import main

KEYS = ("terrain", "detected_terrain", "step_length_m", "step_height_m", "step_frequency_hz",
        "speed_mps", "com_z_std_m", "cot", "sinkage_m", "speed_score", "stability_score",
        "efficiency_score", "reward", "fitness", "failed", "violations")


def args(out: Path, *extra: str) -> list[str]:
    return ["optimize", "--terrain", "clay", "--algorithm", "gwo", "--particles", "4",
            "--iterations", "2", "--seed", "5", "--workers", "1", "--out", str(out), *extra]


def test_gait_optimisation_writes_its_folder_and_answers_in_json(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "run"
    assert main(args(out, "--json")) == 0
    answer = json.loads(capsys.readouterr().out)
    assert answer["algorithm"] == "gwo" and answer["terrain"] == "clay"
    assert answer["evaluations"] == 8 and len(answer["history"]) == 2
    for key in KEYS:
        assert key in answer["best"]
    for name in ("config.json", "evaluations.csv", "checkpoint.json", "result.json"):
        assert (out / name).exists()
    assert len((out / "evaluations.csv").read_text().splitlines()) == 9
    # the same command again reads the finished run back; another configuration is refused
    assert main(args(out, "--json")) == 0
    assert json.loads(capsys.readouterr().out) == answer
    assert main([*args(out)[:-2], "--seed", "6", "--out", str(out)]) == 2
    assert "different run configuration" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--algorithm", "sgd"], "unknown algorithm"),
        (["--workers", "0"], "--workers"),
        (["--budget", "10"], "not both"),
        (["--objective", "sphere"], "not both"),
        (["--address", "auto"], "--executor ray"),
    ],
)
def test_bad_gait_settings_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, extra: list[str], needle: str
) -> None:
    code = main([*args(tmp_path / "x"), *extra])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and len(err.strip().splitlines()) == 1


def test_out_is_required_for_a_gait(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["optimize", "--terrain", "rock"]) == 2
    assert "--out" in capsys.readouterr().err


def test_the_best_line_prints_a_null_cot_read_back_from_a_results_file() -> None:
    from tgpso.cli.optimize_gait import format_best

    best = {"step_length_m": 0.0, "step_height_m": 0.1, "step_frequency_hz": 1.0,
            "reward": 0.5, "speed_mps": 0.0, "cot": None, "com_z_std_m": 0.0012}
    line = format_best(best)
    assert "COT inf," in line and "sigma_z 1.20 mm" in line and "reward 0.5000" in line
    assert format_best({**best, "cot": 0.4183}).count("COT 0.418,") == 1
