"""The anytime rows and the report's "Anytime performance" section on synthetic comparisons:
what is written with and without a landscape, budgets left out, verdicts per budget, and the
unavailable interval of a single run."""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tgpso.analysis import export_dataset, write_report
from tgpso.analysis.dataset import load_dataset
from tgpso.analysis.statistics import anytime as at
from tgpso.analysis.statistics.anytime_rows import (
    budget_verdict_rows,
    ert_rows,
    fixed_budget_rows,
    iqm_rows,
    run_curve,
    study_budgets,
)
from tgpso.analysis.statistics.gaps import Reference
from tgpso.analysis.statistics.stats import stats_rows


def _landscape(results: Path, terrain: str, reward: float) -> None:
    folder = results / "landscape" / terrain
    folder.mkdir(parents=True)
    best = {"reward": reward, "step_length_m": 0.2, "step_height_m": 0.05,
            "step_frequency_hz": 1.1}
    (folder / "landscape.json").write_text(json.dumps(
        {"terrain": terrain, "axes": {}, "grid_shape": [2, 2, 2], "best": best,
         "best_grid": best, "config": {}}))


@pytest.fixture
def compare(make_compare: Callable[..., Path]) -> Path:
    root = make_compare("anytime", terrains=("rock", "sand"), seeds=(0, 1, 2, 3),
                        n_iter=24, per_iter=5)  # a budget of 120: 40 and 100 reached
    export_dataset(root)
    return root


def test_budgets_beyond_the_study_are_left_out(compare: Path) -> None:
    comparison = load_dataset(compare)
    assert study_budgets(comparison) == ((40, 100), (200, 600))
    rows = fixed_budget_rows(comparison, {})
    assert {r["budget"] for r in rows} == {40, 100}
    run = comparison.group("rock", "pso")[0]
    row = next(r for r in rows if r["terrain"] == "rock" and r["algorithm"] == "pso"
               and r["budget"] == 40)
    values = [at.at_budget(run_curve(r), 40) for r in comparison.group("rock", "pso")]
    assert row["reward_median"] == float(np.median(values))
    # a failed evaluation (the synthetic runs fail 5% of theirs, reward 0) is no improvement
    failed = run.columns["failed"]
    curve = run_curve(run)
    assert np.all(curve[1:][failed[1:]] == curve[:-1][failed[1:]])


def test_ert_and_iqm_follow_the_reference(compare: Path) -> None:
    comparison = load_dataset(compare)
    refs = {"rock": Reference("rock", 0.66, (0.2, 0.05, 1.1))}
    rows = ert_rows(comparison, refs)
    assert {r["terrain"] for r in rows} == {"rock"}
    assert {r["algorithm"] for r in rows} == {"pso", "tgpso"}  # no fixed gait
    for r in rows:
        curves = [run_curve(run) for run in comparison.group("rock", str(r["algorithm"]))]
        assert (r["ert_evaluations"], r["successes"]) == at.ert(
            curves, (1 - float(r["target_gap"])) * 0.66)  # type: ignore[arg-type]
    iqm = iqm_rows(comparison, refs)
    assert {(r["algorithm"], r["budget"]) for r in iqm} == {
        (a, b) for a in ("pso", "tgpso") for b in (40, 100)}
    for r in iqm:
        assert r["n_runs"] == 4 and r["resamples"] == at.IQM_RESAMPLES
        assert float(r["iqm_ci_low"]) <= float(r["iqm_relative_gap"]) <= float(  # type: ignore[arg-type]
            r["iqm_ci_high"])  # type: ignore[arg-type]


def test_verdicts_at_the_study_budget_are_the_final_verdicts(
        make_compare: Callable[..., Path]) -> None:
    root = make_compare("final", terrains=("rock",), seeds=(0, 1, 2, 3, 4, 5), n_iter=8)
    export_dataset(root)
    comparison = load_dataset(root)  # budget 40: the one fixed budget is the whole run
    per_budget = budget_verdict_rows(comparison)
    final = stats_rows(comparison)
    assert [r["budget"] for r in per_budget] == [40] * len(final)
    for mine, theirs in zip(per_budget, final, strict=True):
        assert mine["other"] == theirs["other"]
        assert mine["verdict"] == theirs["verdict"]
        assert mine["p_holm"] == pytest.approx(theirs["p_holm"])


def test_report_section_with_and_without_a_landscape(compare: Path, tmp_path: Path) -> None:
    bare = write_report(compare, tmp_path / "bare", figures=False)
    text = bare["report"].read_text()
    assert "## Anytime performance" in text
    assert "100 evaluations" in text and "200, 600 left out" in text
    assert "No reference optimum" in text and "ert" not in bare
    assert (tmp_path / "bare" / "ioh").is_dir()
    _landscape(compare, "rock", 0.66)
    full = write_report(compare, tmp_path / "full")
    text = full["report"].read_text()
    for heading in ("### Fixed target: expected running time (ERT)", "### ECDF",
                    "### IQM of the gap to the optimum", "### Verdicts at each budget"):
        assert heading in text
    assert {"ert", "ecdf", "iqm", "anytime_rock", "anytime_sand", "anytime_iqm",
            "anytime_ecdf"} <= set(full)
    with full["ert"].open() as handle:
        assert {r["terrain"] for r in csv.DictReader(handle)} == {"rock"}


def test_a_single_run_per_method_gives_unavailable_intervals(
        make_compare: Callable[..., Path], tmp_path: Path) -> None:
    root = make_compare("one", terrains=("rock",), seeds=(0,))
    export_dataset(root)
    _landscape(root, "rock", 0.66)
    written = write_report(root, tmp_path / "out", figures=False)
    text = written["report"].read_text()
    assert "[unavailable]" in text  # the statistics' and the IQM's intervals alike
    assert "[nan" not in text and "nan]" not in text


def test_a_study_shorter_than_every_budget_still_reports(
        make_compare: Callable[..., Path], tmp_path: Path) -> None:
    root = make_compare("short", terrains=("rock",), seeds=(0, 1), n_iter=2, per_iter=3)
    export_dataset(root)
    _landscape(root, "rock", 0.66)
    written = write_report(root, tmp_path / "out", figures=False)
    text = written["report"].read_text()
    assert "No fixed budget (40, 100, 200, 600 evaluations) is within this study's budget " \
           "of 6" in text
    assert "### Fixed target: expected running time (ERT)" in text  # targets need no budget
    assert "### Fixed budget" not in text and "### Verdicts at each budget" not in text


def test_only_the_fixed_gait_has_no_running_time(make_compare: Callable[..., Path],
                                                 tmp_path: Path) -> None:
    root = make_compare("fixed", terrains=("rock",), algorithms=("fixed",), seeds=(0, 1))
    export_dataset(root)
    _landscape(root, "rock", 0.66)
    written = write_report(root, tmp_path / "out")
    text = written["report"].read_text()
    assert "### Fixed budget" in text and "No reference optimum" not in text
    assert "### Fixed target" not in text and not any(k.startswith("anytime") for k in written)
