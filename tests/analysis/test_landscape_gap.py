"""The gap to a landscape's reference optimum: rows on synthetic data, gap.csv and the report's
section only when the results folder holds a landscape."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tgpso.analysis import export_dataset, write_report
from tgpso.analysis.dataset import load_dataset
from tgpso.analysis.statistics.gaps import GAP_COLUMNS, gap_rows, read_references


def write_landscape(results: Path, terrain: str, reward: float,
                    config: dict[str, object] | None = None) -> Path:
    folder = results / "landscape" / terrain
    folder.mkdir(parents=True)
    best = {"reward": reward, "step_length_m": 0.2, "step_height_m": 0.05,
            "step_frequency_hz": 1.1}
    (folder / "landscape.json").write_text(json.dumps(
        {"terrain": terrain, "axes": {}, "grid_shape": [2, 2, 2], "best": best,
         "best_grid": best, "config": config or {}}))
    return folder


@pytest.fixture
def compare(make_compare: Callable[..., Path]) -> Path:
    root = make_compare("gap", terrains=("rock", "sand"), seeds=(0, 1, 2, 3))
    export_dataset(root)
    return root


def test_gap_rows_follow_from_the_best_rewards(compare: Path) -> None:
    write_landscape(compare, "rock", 0.67)
    comparison = load_dataset(compare)
    references = read_references(compare, comparison)
    assert set(references) == {"rock"}  # sand has no landscape
    rows = gap_rows(comparison, references)
    assert [r["algorithm"] for r in rows] == list(comparison.algorithms)
    for row in rows:
        runs = comparison.group("rock", str(row["algorithm"]))
        gaps = 0.67 - np.array([run.best_reward for run in runs])
        assert row["gap_median"] == pytest.approx(np.median(gaps))
        assert row["gap_iqr"] == pytest.approx(np.percentile(gaps, 75) - np.percentile(gaps, 25))
        assert row["within_tolerance"] == int(np.sum(gaps <= 0.005 * 0.67))
        assert row["share_within"] == row["within_tolerance"] / 4
        assert row["settings_differ"] == "" and set(row) == set(GAP_COLUMNS)


def test_a_run_at_or_above_the_reference_is_within(compare: Path) -> None:
    comparison = load_dataset(compare)
    top = max(run.best_reward for run in comparison.runs.values())
    write_landscape(compare, "rock", top)
    rows = gap_rows(comparison, read_references(compare, comparison))
    assert all(r["gap_min"] >= 0 for r in rows) and any(r["gap_min"] == 0 for r in rows)
    assert sum(int(r["within_tolerance"]) for r in rows) >= 1  # type: ignore[call-overload]


def test_the_report_gains_a_section_and_gap_csv_only_with_a_landscape(
        compare: Path, tmp_path: Path) -> None:
    write_report(compare, tmp_path / "without", figures=False)
    assert not (tmp_path / "without" / "gap.csv").exists()
    assert "Gap to the reference optimum" not in (tmp_path / "without" / "report.md").read_text()
    write_landscape(compare, "sand", 0.9, config={"evaluator": {"dt": 1}})
    (compare / "compare.json").write_text(json.dumps(
        {**json.loads((compare / "compare.json").read_text()), "evaluator": {"dt": 2}}))
    written = write_report(compare, tmp_path / "with", figures=False)
    report = written["report"].read_text()
    assert "## Gap to the reference optimum" in report
    assert report.index("## Gap to") < report.index("## Figures")
    assert "| sand | 0.9000 (0.200, 0.050, 1.10) | TGPSO |" in report
    assert "Caution: the sand landscape's settings differ from this comparison's in " \
           "evaluator.dt" in report
    assert written["gap"].read_text().splitlines()[0].split(",") == list(GAP_COLUMNS)
    again = write_report(compare, tmp_path / "again", figures=False)
    assert again["report"].read_bytes() == written["report"].read_bytes()


def test_a_landscape_of_another_terrain_is_refused(compare: Path) -> None:
    folder = write_landscape(compare, "rock", 0.7)
    data = json.loads((folder / "landscape.json").read_text())
    (folder / "landscape.json").write_text(json.dumps({**data, "terrain": "sand"}))
    with pytest.raises(ValueError, match="filed under 'rock'"):
        read_references(compare, load_dataset(compare))
