"""Results folders: their kind told from their files, their layout, their runs read back."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from tgpso.analysis.dataset import load_dataset
from tgpso.analysis.load import load_comparison
from tgpso.results.layout import (
    COMPARE,
    COURSE,
    LANDSCAPE,
    OPTIMIZE,
    REPRODUCE,
    CompareFolder,
    LandscapeFolder,
    ReproduceFolder,
    RunFolder,
    folder_kind,
    kind_phrase,
    require_kind,
)
from tgpso.results.runs import finished_runs, read_run

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "results"
GAITS = RESULTS / "course" / "gaits" / "table1"


@pytest.mark.parametrize(("folder", "kind"), [
    ("quick", REPRODUCE),
    ("quick/landscape/rock", LANDSCAPE),
    ("course/gaits/table1", COURSE),
    ("course/gaits/table1/rock", OPTIMIZE),
    ("course", None),  # run folders two levels down: no kind
    ("quick/figures", None),
])
def test_the_committed_folders_are_told_apart(folder: str, kind: str | None) -> None:
    assert folder_kind(RESULTS / folder) == kind


def test_a_folder_is_of_its_kind_while_it_is_written(tmp_path: Path) -> None:
    assert folder_kind(tmp_path) is None and folder_kind(tmp_path / "none") is None
    (tmp_path / "compare.json").write_text("{}")
    assert folder_kind(tmp_path) == COMPARE
    ReproduceFolder(tmp_path).cross_terrain.write_text("")
    assert folder_kind(tmp_path) == REPRODUCE
    run = RunFolder(tmp_path / "run")
    run.root.mkdir()
    run.config.write_text("{}")
    assert folder_kind(run.root) is None  # created, nothing written: optimize or landscape
    run.evaluations.write_text("")
    assert folder_kind(run.root) == OPTIMIZE
    land = LandscapeFolder(tmp_path / "land")
    land.root.mkdir()
    land.evaluations.write_bytes(b"")
    assert folder_kind(land.root) == LANDSCAPE


def test_another_kind_is_refused_in_one_line() -> None:
    with pytest.raises(ValueError) as info:
        require_kind(GAITS / "rock", (COMPARE, REPRODUCE), "report")
    assert str(info.value) == (f"{GAITS / 'rock'} is an optimize folder; report takes a "
                               "compare or reproduce folder")
    assert require_kind(GAITS, (COURSE, OPTIMIZE), "--gaits") == COURSE
    assert require_kind(RESULTS, (OPTIMIZE,), "--run") is None  # no kind: the caller says more
    assert kind_phrase(LANDSCAPE) == "a landscape folder"


@pytest.mark.parametrize("load", [load_comparison, load_dataset])
def test_the_analysis_names_the_kind_it_was_given(load: Callable[[Path], object]) -> None:
    with pytest.raises(ValueError, match="is a course folder; the analysis takes a compare or "
                                         "reproduce folder"):
        load(GAITS)


def test_the_layout_of_a_comparison() -> None:
    folder = CompareFolder(Path("out"))
    assert folder.run("rock", "pso", 3).result == Path("out/runs/rock/pso/seed3/result.json")
    assert folder.data_evaluations == Path("out/data/evaluations.csv.gz")
    assert folder.landscape("sand").summary == Path("out/landscape/sand/landscape.json")
    assert CompareFolder(RESULTS / "quick").has_data


def test_a_committed_run_reads_back() -> None:
    run = read_run(GAITS / "sand")
    result = json.loads((GAITS / "sand" / "result.json").read_text())
    assert (run.terrain, run.algorithm, run.seed, run.terrain_class) == ("sand", "tgpso", 0,
                                                                         "sand")
    assert run.reward == result["best"]["reward"] and run.best == result["best"]
    assert isinstance(run.evaluator, dict) and run.evaluator["protocol"]["version"] == 2


def test_finished_runs_of_each_kind(tmp_path: Path) -> None:
    assert [r.root.name for r in finished_runs(GAITS)] == ["clay", "rock", "sand"]
    assert finished_runs(GAITS / "rock") == [RunFolder(GAITS / "rock")]
    compare = CompareFolder(tmp_path)
    for terrain, seed in (("sand", 1), ("rock", 0), ("sand", 0)):
        shutil.copytree(GAITS / terrain, compare.run(terrain, "tgpso", seed).root)
    compare.run("clay", "tgpso", 0).root.mkdir(parents=True)  # unfinished: left out
    assert [r.root.relative_to(tmp_path).as_posix() for r in finished_runs(tmp_path)] == [
        "runs/rock/tgpso/seed0", "runs/sand/tgpso/seed0", "runs/sand/tgpso/seed1"]


def test_a_run_without_a_best_is_a_one_line_error(tmp_path: Path) -> None:
    run = RunFolder(tmp_path)
    run.config.write_text("{}")
    with pytest.raises(ValueError, match=r"result\.json: missing file"):
        read_run(tmp_path)
    run.result.write_text('{"best": null}')
    with pytest.raises(ValueError, match=r"result\.json: no 'best' evaluation"):
        read_run(tmp_path)
