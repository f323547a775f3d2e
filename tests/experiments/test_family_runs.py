"""Runs that search other gait families than the tripod: the same bytes with 1 or 2 workers
(batches that mix families included), a resume equal to an uninterrupted run, the
`--gait-family all` command end to end for a categorical and a split method, records reused
by family, and folders made before (no family: a tripod run) or by another version (an
unknown family: one line)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from tgpso.analysis.load import load_run
from tgpso.cli import main
from tgpso.control.gait_table import gait_table_from_results
from tgpso.experiments.config import RunConfig
from tgpso.experiments.executors import LocalExecutor
from tgpso.experiments.reuse import ReusingExecutor, known_records
from tgpso.experiments.runner import run_optimization
from tgpso.gait.families import FAMILY_NAMES, gait_family
from tgpso.ground import resolve_terrain
from tgpso.results.rows import read_rows
from tgpso.tasks import record_columns

FILES = ("evaluations.csv", "result.json", "config.json", "checkpoint.json")
ROCK = resolve_terrain("rock")
CONFIGS = {
    "categorical": RunConfig(terrain=ROCK, algorithm="random", seed=1, population=4, budget=8,
                             families=FAMILY_NAMES),
    "split": RunConfig(terrain=ROCK, algorithm="tgpso", seed=1, population=3, budget=7,
                       families=("ripple", "wave")),
}


def run(config: RunConfig, out: Path, workers: int, **kwargs: object) -> dict:
    ex = LocalExecutor(config.terrain, config.evaluator, workers)
    try:
        return run_optimization(config, out, ex, **kwargs)  # type: ignore[arg-type]
    finally:
        ex.close()


@pytest.fixture(scope="module")
def references(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("families")
    out = {}
    for name, config in CONFIGS.items():
        out[name] = root / name
        run(config, out[name], workers=2)
    return out


def same_files(a: Path, b: Path) -> None:
    for name in FILES:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


@pytest.mark.parametrize("kind", list(CONFIGS))
def test_one_worker_gives_the_same_bytes_as_two(kind: str, references: dict[str, Path],
                                                tmp_path: Path) -> None:
    run(CONFIGS[kind], tmp_path / "one", workers=1)
    same_files(references[kind], tmp_path / "one")


@pytest.mark.parametrize("kind", list(CONFIGS))
def test_a_resumed_run_equals_an_uninterrupted_one(kind: str, references: dict[str, Path],
                                                   tmp_path: Path) -> None:
    batches = []

    def stop_after_two(progress: object) -> None:
        batches.append(progress)
        if len(batches) == 3:  # the start, then two batches checkpointed
            raise KeyboardInterrupt

    out = tmp_path / "run"
    with pytest.raises(KeyboardInterrupt):
        run(CONFIGS[kind], out, workers=2, progress=stop_after_two)
    assert not (out / "result.json").exists()
    run(CONFIGS[kind], out, workers=2, resume=True)
    same_files(references[kind], out)


def test_the_rows_carry_each_gaits_family_and_declared_parameters(
        references: dict[str, Path]) -> None:
    rows = read_rows(references["categorical"] / "evaluations.csv")
    assert len({r["gait_family"] for r in rows}) >= 3  # one categorical search, mixed batches
    for row in rows:
        names = gait_family(row["gait_family"]).parameter_names
        assert all(row[n] is not None for n in names)
        assert ("gait_duty_factor" in names) == (row["gait_duty_factor"] is not None)
    result = json.loads((references["split"] / "result.json").read_text())
    assert result["family_search"] == "per-family split"
    assert result["family_budgets"] == [4, 3]
    split_rows = read_rows(references["split"] / "evaluations.csv")
    assert [r["gait_family"] for r in split_rows] == ["ripple"] * 4 + ["wave"] * 3
    best = min(split_rows, key=lambda r: (r["fitness"], r["eval_index"]))
    assert result["best_gait_family"] == best["gait_family"] == result["best"]["gait_family"]
    assert max(result["best_reward_by_family"].values()) == result["best"]["reward"]


def test_records_are_reused_by_family_and_every_parameter(references: dict[str, Path]) -> None:
    path = references["categorical"] / "evaluations.csv"
    known = known_records([path])

    class NoPool:
        workers = 1

        def evaluate(self, gaits: object, families: object = None) -> list:
            raise AssertionError("a known gait was simulated again")

    rows = read_rows(path)
    jobs = [(r["gait_family"], tuple(r[n] for n in gait_family(r["gait_family"])
                                     .parameter_names)) for r in rows]
    records = ReusingExecutor(NoPool(), known).evaluate([g for _, g in jobs],  # type: ignore[arg-type]
                                                        [f for f, _ in jobs])
    for (family, _), record, row in zip(jobs, records, rows, strict=True):
        assert set(record) == set(record_columns(gait_family(family)))
        assert all(record[k] == row[k] or record[k] != record[k] for k in record)  # NaN


def test_gait_family_all_end_to_end_for_a_categorical_and_a_split_method(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for algorithm, budget, how in (("tpe", "8", "categorical"), ("pso", "8", "per-family split")):
        out = tmp_path / algorithm
        code = main(["optimize", "--terrain", "rock", "--algorithm", algorithm,
                     "--gait-family", "all", "--particles", "2", "--budget", budget,
                     "--workers", "1", "--out", str(out), "--json"])
        assert code == 0
        report = json.loads(capsys.readouterr().out)
        assert report["family_search"] == how and report["gait_families"] == list(FAMILY_NAMES)
        assert report["best_gait_family"] == report["best"]["gait_family"]
        families = {r["gait_family"] for r in read_rows(out / "evaluations.csv")}
        assert families == set(FAMILY_NAMES) or algorithm == "tpe"
    code = main(["optimize", "--terrain", "rock", "--algorithm", "pso", "--gait-family", "all",
                 "--particles", "2", "--budget", "8", "--workers", "1", "--out",
                 str(tmp_path / "pso"), "--resume"])
    assert code == 0 and "optimum is a" in capsys.readouterr().out


@pytest.mark.parametrize("command", [
    ["optimize", "--terrain", "rock", "--out", "X"],
    ["compare", "--terrains", "rock", "--out", "X"],
    ["reproduce", "--quick", "--out", "X"],
    ["landscape", "--terrain", "rock", "--out", "X"],
])
def test_an_unknown_family_is_one_line_and_exit_2(command: list[str], tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    argv = [a if a != "X" else str(tmp_path / "out") for a in command]
    assert main([*argv, "--gait-family", "tripod,trot"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("tgpso: error: --gait-family: unknown 'trot'") and "\n" not in err
    assert not (tmp_path / "out").exists()


def test_a_split_below_the_population_is_one_line(capsys: pytest.CaptureFixture[str],
                                                  tmp_path: Path) -> None:
    assert main(["compare", "--terrains", "rock", "--algorithms", "pso", "--seeds", "1",
                 "--particles", "5", "--iterations", "2", "--gait-family", "all",
                 "--out", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err.strip()
    assert "below the population" in err and "\n" not in err


def test_a_folder_made_before_loads_as_tripod_and_an_unknown_family_is_refused(
        references: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    old = tmp_path / "old"  # a tripod run: its config names no family, as before the change
    assert main(["optimize", "--terrain", "rock", "--algorithm", "random", "--particles", "2",
                 "--budget", "2", "--workers", "1", "--out", str(old), "--quiet"]) == 0
    config = json.loads((old / "config.json").read_text())
    assert "gait_families" not in config["config"]
    loaded = load_run(old, "rock", "random", 0)
    assert loaded.gait_families == ("tripod",) and loaded.best_family == "tripod"
    with pytest.raises(ValueError, match="missing class sand, clay"):  # past the family check
        gait_table_from_results(old)
    capsys.readouterr()
    newer = tmp_path / "newer"
    shutil.copytree(references["split"], newer)
    config = json.loads((newer / "config.json").read_text())
    config["config"]["gait_families"] = ["ripple", "trot"]
    (newer / "config.json").write_text(json.dumps(config))
    assert main(["optimize", "--terrain", "rock", "--algorithm", "tgpso", "--seed", "1",
                 "--gait-family", "ripple,wave", "--particles", "3", "--budget", "7",
                 "--out", str(newer), "--resume"]) == 2
    err = capsys.readouterr().err.strip()
    assert "gait family 'trot' is not one this version of tgpso knows" in err
    assert "\n" not in err
    with pytest.raises(ValueError, match="'trot' is not one"):
        gait_table_from_results(newer)
    with pytest.raises(ValueError, match="holds tripod gaits"):
        gait_table_from_results(references["split"])


def test_a_landscape_of_a_three_parameter_family_and_the_ones_it_refuses(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "wave"
    assert main(["landscape", "--terrain", "rock", "--grid", "2,2,2", "--polish-starts", "0",
                 "--no-numerics", "--no-figures", "--gait-family", "wave", "--workers", "1",
                 "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["best"]["gait_family"] == "wave" and summary["evaluations"] == 8
    config = json.loads((out / "config.json").read_text())["config"]
    assert config["gait_families"] == ["wave"]
    for family, words in (("ripple", "the ripple gait has 4 parameters"),
                          ("tripod,wave", "one landscape per family")):
        assert main(["landscape", "--terrain", "rock", "--gait-family", family,
                     "--out", str(tmp_path / "x")]) == 2
        err = capsys.readouterr().err.strip()
        assert words in err and "\n" not in err


def test_a_comparison_of_families_keeps_them_in_its_data_and_tripod_data_is_as_before(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from tgpso.analysis.dataset import EVALUATION_DATA_COLUMNS, RUN_DATA_COLUMNS, load_dataset
    from tgpso.results.files import read_csv

    out = tmp_path / "cmp"
    assert main(["compare", "--terrains", "rock", "--algorithms", "fixed,random", "--seeds", "2",
                 "--particles", "2", "--iterations", "2", "--gait-family", "tripod,wave",
                 "--workers", "1", "--no-figures", "--quiet", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "rock/random/seed0: optimum " in printed and "(reward" in printed
    meta = json.loads((out / "compare.json").read_text())
    assert meta["gait_families"] == ["tripod", "wave"]
    assert meta["family_search_by_algorithm"] == {"random": "categorical"}
    header = read_csv(out / "data" / "runs.csv")[0]
    assert tuple(header) == (*RUN_DATA_COLUMNS, "best_gait_family")  # wave adds no parameter
    evaluations = read_csv(out / "data" / "evaluations.csv.gz")
    assert tuple(evaluations[0]) == (*EVALUATION_DATA_COLUMNS, "gait_family")
    assert {row[-1] for row in evaluations[1:]} <= {"tripod", "wave"}
    fixed = [row for row in evaluations[1:] if row[1] == "fixed"]
    assert fixed and all(row[-1] == "tripod" for row in fixed)  # the fixed gait: a tripod
    data = load_dataset(out)
    for run in data.runs.values():
        assert run.best_family in ("tripod", "wave")
        assert run.column("gait_family").shape == (run.n_evaluations,)
