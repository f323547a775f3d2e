"""Reading comparison folders: structure, parsing, and clear errors naming the bad path."""

from __future__ import annotations

import csv
import json
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tgpso.analysis import load_comparison
from tgpso.analysis.load import run_dir


def test_loads_every_cell_sorted_by_eval_index(shared_compare: Path) -> None:
    comp = load_comparison(shared_compare)
    assert comp.terrains == ("rock", "sand", "clay")
    assert comp.algorithms == ("fixed", "pso", "tgpso")
    assert comp.seeds == (0, 1, 2, 3, 4)
    assert len(comp.runs) == 3 * 3 * 5
    run = comp.runs[("sand", "tgpso", 3)]
    assert run.n_evaluations == 40
    assert np.array_equal(run.columns["eval_index"], np.arange(40))
    assert run.columns["failed"].dtype == bool
    assert run.columns["reason"].dtype.kind == "U"
    assert comp.meta["git_revision"] == "0123abc"
    assert comp.group("rock", "fixed")[0].n_evaluations == 1


def test_failed_rows_have_nan_metrics_and_best_so_far_is_running_min(
        make_compare: Callable[..., Path]) -> None:
    comp = load_comparison(make_compare(seeds=(0, 1)))
    runs = [r for r in comp.runs.values() if r.columns["failed"].any()]
    assert runs, "the synthetic generator should produce some failed evaluations"
    run = runs[0]
    failed = run.columns["failed"]
    assert np.all(np.isnan(run.column("speed_mps")[failed]))
    assert np.all(run.columns["fitness"][failed] == 1.0)
    curve = run.best_so_far()
    assert np.all(np.diff(curve) <= 0)
    assert curve[-1] == pytest.approx(run.best_value("fitness"))
    assert run.best_per_iteration() == pytest.approx(run.history)


def test_rows_out_of_order_are_sorted(make_compare: Callable[..., Path]) -> None:
    root = make_compare(terrains=("rock",), seeds=(0,))
    path = run_dir(root, "rock", "pso", 0) / "evaluations.csv"
    with path.open(newline="") as handle:
        rows = list(csv.reader(handle))
    with path.open("w", newline="") as handle:
        csv.writer(handle).writerows([rows[0], *reversed(rows[1:])])
    run = load_comparison(root).runs[("rock", "pso", 0)]
    assert np.array_equal(run.columns["eval_index"], np.arange(40))


def _corrupt(path: Path, how: str) -> None:
    if how == "delete":
        path.unlink()
    elif how == "garbage":
        path.write_text("{not json")
    elif how == "drop_column":
        with path.open(newline="") as handle:
            rows = list(csv.reader(handle))
        col = rows[0].index("fitness")
        path.write_text("\n".join(",".join(r[:col] + r[col + 1:]) for r in rows) + "\n")
    elif how == "text_in_number":
        text = path.read_text().splitlines()
        fields = text[1].split(",")
        fields[3] = "abc"
        text[1] = ",".join(fields)
        path.write_text("\n".join(text) + "\n")
    elif how == "truncate":
        lines = path.read_text().splitlines()
        path.write_text("\n".join(lines[:-3]) + "\n")


@pytest.mark.parametrize(("name", "how", "message"), [
    ("result.json", "delete", "missing file"),
    ("result.json", "garbage", "not readable JSON"),
    ("config.json", "garbage", "not readable JSON"),
    ("evaluations.csv", "delete", "missing file"),
    ("evaluations.csv", "drop_column", "missing column(s) fitness"),
    ("evaluations.csv", "text_in_number", "holds a non-number"),
    ("evaluations.csv", "truncate", "says 40 evaluations"),
])
def test_corrupt_run_files_raise_naming_the_path(make_compare: Callable[..., Path], name: str,
                                                 how: str, message: str) -> None:
    root = make_compare(terrains=("rock",), seeds=(0, 1))
    folder = run_dir(root, "rock", "tgpso", 1)
    _corrupt(folder / name, how)
    with pytest.raises(ValueError, match="seed1") as info:
        load_comparison(root)
    assert str(folder) in str(info.value)
    assert message in str(info.value)


def test_missing_run_folder_and_compare_json(make_compare: Callable[..., Path]) -> None:
    root = make_compare(terrains=("rock",), seeds=(0, 1))
    folder = run_dir(root, "rock", "pso", 0)
    for child in folder.iterdir():
        child.unlink()
    folder.rmdir()
    with pytest.raises(ValueError, match=re.escape(f"{folder}: missing run folder")):
        load_comparison(root)
    (root / "compare.json").unlink()
    with pytest.raises(ValueError, match=r"compare\.json: missing file"):
        load_comparison(root)
    with pytest.raises(ValueError, match="missing comparison folder"):
        load_comparison(root / "nowhere")


def test_misfiled_run_and_bad_seed_list(make_compare: Callable[..., Path]) -> None:
    root = make_compare(terrains=("rock",), seeds=(0, 1))
    config = run_dir(root, "rock", "pso", 1) / "config.json"
    config.write_text(json.dumps({"algorithm": "gwo", "terrain": "rock", "seed": 1}))
    with pytest.raises(ValueError, match="algorithm is 'gwo', but the run is filed under 'pso'"):
        load_comparison(root)
    meta = json.loads((root / "compare.json").read_text())
    meta["seeds"] = "0,1"
    (root / "compare.json").write_text(json.dumps(meta))
    with pytest.raises(ValueError, match="'seeds' must be a non-empty list of integers"):
        load_comparison(root)


def test_blank_iteration_is_rejected(make_compare: Callable[..., Path]) -> None:
    root = make_compare(terrains=("rock",), seeds=(0,))
    path = run_dir(root, "rock", "pso", 0) / "evaluations.csv"
    lines = path.read_text().splitlines()
    fields = lines[2].split(",")
    fields[1] = ""
    lines[2] = ",".join(fields)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match="'iteration' must hold whole numbers"):
        load_comparison(root)
