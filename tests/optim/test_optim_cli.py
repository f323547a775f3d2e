"""`tgpso optimize` on test functions: JSON answer, one-line errors with exit status 2."""

from __future__ import annotations

import json

import pytest

from tgpso.cli import main

BASE = ["optimize", "--objective", "sphere", "--dim", "3", "--budget", "100", "--seed", "1"]


def _run(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("algorithm", ["tgpso", "pso", "gwo", "ngo", "random"])
def test_json_answer(capsys: pytest.CaptureFixture[str], algorithm: str) -> None:
    code, out, err = _run(capsys, [*BASE, "--algorithm", algorithm, "--json"])
    assert code == 0 and err == ""
    r = json.loads(out)
    assert {"algorithm", "objective", "best_x", "best_value", "evaluations", "history"} <= set(r)
    assert r["algorithm"] == algorithm and r["objective"] == "sphere"
    assert r["evaluations"] == 100 and len(r["best_x"]) == 3
    assert len(r["history"]) == r["iterations"] and r["history"][-1] == r["best_value"]
    assert r["best_value"] == pytest.approx(sum(v * v for v in r["best_x"]))
    assert r == json.loads(_run(capsys, [*BASE, "--algorithm", algorithm, "--json"])[1])


def test_population_and_partial_last_generation(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, [*BASE, "--population", "30", "--json"])
    r = json.loads(out)
    assert code == 0 and r["evaluations"] == 100 and r["iterations"] == 4  # 30+30+30+10


def test_text_answer(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, [*BASE, "--algorithm", "gwo"])
    assert code == 0 and "best value" in out and "budget exhausted" in out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--objective", "nope"], "unknown test function"),
        (["--algorithm", "nope"], "unknown optimizer"),
        (["--dim", "0"], "--dim"),
        (["--dim", "-2"], "--dim"),
        (["--dim", "two"], "invalid int"),
        (["--budget", "10"], "budget (10) must be at least the population (20)"),
        (["--budget", "0", "--population", "1"], "budget"),
        (["--population", "0"], "population"),
        (["--seed", "-1"], "--seed"),
        (["--objective", "rosenbrock", "--dim", "1"], "rosenbrock"),
        (["--algorithm", "gwo", "--population", "2", "--budget", "10"], "population"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys: pytest.CaptureFixture[str], extra: list[str],
                                         message: str) -> None:
    code, out, err = _run(capsys, [*BASE, *extra])
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("tgpso: error:") and message in err
    assert "Traceback" not in err


def test_missing_objective_points_at_the_gait_path(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(capsys, ["optimize", "--dim", "3"])
    assert code == 2 and err.count("\n") == 1
    assert "--terrain T (optimise a gait) or --objective FUNCTION is required" in err


def test_missing_dim(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(capsys, ["optimize", "--objective", "sphere"])
    assert code == 2 and "--dim is required" in err
