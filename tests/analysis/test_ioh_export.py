"""The IOHprofiler export (``ioh/``): read back by a reader of the format the ``ioh`` package's
Analyzer logger documents, checked against data/runs.csv, and compared with what ``ioh`` itself
writes for the same evaluations (when the dev extra is installed)."""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tgpso.analysis import export_dataset, write_report
from tgpso.analysis.dataset import load_dataset
from tgpso.analysis.ioh_export import IOH_DIR, write_ioh_data
from tgpso.analysis.load import GAIT_COLUMNS

QUICK = Path(__file__).resolve().parents[2] / "docs" / "results" / "quick"


def read_ioh(root: Path) -> dict[tuple[str, str], dict[str, object]]:
    """Every (algorithm, problem) of an IOHprofiler folder: its index file and, per run, the
    (evaluation, raw_y) rows of its .dat block."""
    out: dict[tuple[str, str], dict[str, object]] = {}
    for info_path in sorted(root.glob("*/IOHprofiler_f*_*.json")):
        info = json.loads(info_path.read_text())
        (scenario,) = info["scenarios"]
        blocks: list[list[tuple[int, float]]] = []
        for line in (info_path.parent / scenario["path"]).read_text().splitlines():
            if line == " ".join(info["attributes"]):
                blocks.append([])
            else:
                evals, y = line.split()
                blocks[-1].append((int(evals), float(y)))
        out[(info["algorithm"]["name"], info["function_name"])] = {
            "info": info, "scenario": scenario, "blocks": blocks}
    return out


def _runs_csv(folder: Path) -> dict[tuple[str, str], list[dict[str, str]]]:
    rows: dict[tuple[str, str], list[dict[str, str]]] = {}
    with (folder / "data" / "runs.csv").open() as handle:
        for row in csv.DictReader(handle):
            rows.setdefault((row["algorithm"], row["terrain"]), []).append(row)
    return rows


def _check_against_runs_csv(root: Path, folder: Path) -> int:
    data, runs = read_ioh(root), _runs_csv(folder)
    assert set(data) == set(runs)
    checked = 0
    for key, entry in data.items():
        info, scenario, blocks = entry["info"], entry["scenario"], entry["blocks"]
        assert info["maximization"] is True and info["attributes"] == ["evaluations", "raw_y"]
        listed = scenario["runs"]
        assert len(listed) == len(blocks) == len(runs[key])
        for run, block, row in zip(listed, blocks, runs[key], strict=True):
            assert run["evals"] == int(row["evaluations"])
            evals = [e for e, _ in block]
            assert evals == sorted(set(evals)) and 1 <= evals[0] and evals[-1] <= run["evals"]
            best_line = max(range(len(block)), key=lambda i: (block[i][1], -i))
            improving = [y for _, y in block[:best_line + 1]]
            assert improving == sorted(set(improving))  # improvements, then at most the end
            assert len(block) - best_line - 1 <= 1
            best = float(row["best_reward"])
            # evaluations.csv.gz keeps 7 significant digits, runs.csv the full number
            assert run["best"]["y"] == pytest.approx(best, rel=1e-6)
            assert block[best_line] == (run["best"]["evals"], run["best"]["y"])
            checked += 1
    return checked


def test_committed_quick_study_exports_every_run(tmp_path: Path) -> None:
    comparison = load_dataset(QUICK)
    root = write_ioh_data(comparison, tmp_path)
    assert root == tmp_path / IOH_DIR
    n = _check_against_runs_csv(root, QUICK)
    assert n == len(comparison.terrains) * len(comparison.algorithms) * len(comparison.seeds)


def test_failed_evaluations_are_never_logged(make_compare: Callable[..., Path],
                                             tmp_path: Path) -> None:
    root = make_compare("failing", terrains=("rock",), seeds=(0, 1, 2))
    export_dataset(root)
    comparison = load_dataset(root)
    data = read_ioh(write_ioh_data(comparison, tmp_path / "out"))
    assert _check_against_runs_csv(tmp_path / "out" / IOH_DIR, root) == 9
    for algorithm in ("pso", "tgpso"):
        for run, block in zip(comparison.group("rock", algorithm),
                              data[(algorithm, "rock")]["blocks"], strict=True):
            failed = set(np.flatnonzero(run.columns["failed"]) + 1)
            assert not failed & {e for e, _ in block}


def test_report_writes_the_folder_only_when_missing(make_compare: Callable[..., Path],
                                                    tmp_path: Path) -> None:
    root = make_compare("keep", terrains=("rock",), seeds=(0, 1))
    export_dataset(root)
    out = tmp_path / "out"
    assert "ioh" in write_report(root, out, figures=False)
    marker = out / IOH_DIR / "kept"
    marker.write_text("")
    assert "ioh" not in write_report(root, out, figures=False) and marker.is_file()


def test_the_same_files_as_ioh_writes(tmp_path: Path) -> None:
    ioh = pytest.importorskip("ioh")
    comparison = load_dataset(QUICK)
    ours = read_ioh(write_ioh_data(comparison, tmp_path / "ours"))
    for algorithm in ("tgpso", "fixed"):
        runs = comparison.group("rock", algorithm)
        values = iter([float(v) for run in runs for v in run.column("reward")])
        problem = ioh.wrap_problem(lambda x, values=values: next(values), name="rock",
                                   dimension=3,
                                   optimization_type=ioh.OptimizationType.MAX, lb=0, ub=2)
        logger = ioh.logger.Analyzer(root=str(tmp_path / "ioh"), folder_name=algorithm,
                                     algorithm_name=algorithm,
                                     triggers=[ioh.logger.trigger.ON_IMPROVEMENT])
        problem.attach_logger(logger)
        for run in runs:
            gaits = np.column_stack([run.column(c) for c in GAIT_COLUMNS])
            for gait in gaits:
                problem(gait)
            problem.reset()
        logger.close()
    theirs = read_ioh(tmp_path / "ioh")
    assert set(theirs) == {("tgpso", "rock"), ("fixed", "rock")}
    for key, entry in theirs.items():
        mine = ours[key]
        for field in ("version", "maximization", "attributes", "function_name"):
            assert mine["info"][field] == entry["info"][field], field
        assert set(mine["info"]) == set(entry["info"])
        assert mine["scenario"]["dimension"] == entry["scenario"]["dimension"]
        for a, b in zip(mine["scenario"]["runs"], entry["scenario"]["runs"], strict=True):
            assert (a["instance"], a["evals"], a["best"]["evals"]) == (
                b["instance"], b["evals"], b["best"]["evals"])
            assert a["best"]["y"] == pytest.approx(b["best"]["y"], abs=1e-9)
            assert a["best"]["x"] == pytest.approx(b["best"]["x"], abs=1e-9)
        assert len(mine["blocks"]) == len(entry["blocks"])
        for a_block, b_block in zip(mine["blocks"], entry["blocks"], strict=True):
            assert [e for e, _ in a_block] == [e for e, _ in b_block]
            assert [y for _, y in a_block] == pytest.approx([y for _, y in b_block], abs=1e-9)
