"""Table 3 / Table 2: median-run selection, IQR, paper columns, CSV output."""

from __future__ import annotations

import csv
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tgpso.analysis import load_comparison, median_run, table2_rows, table3_rows
from tgpso.analysis.load import Run
from tgpso.analysis.statistics.tables import TABLE3_COLUMNS, format_value, write_csv


def test_median_run_odd_is_the_median(run_factory: Callable[..., Run]) -> None:
    runs = [run_factory(s, r) for s, r in enumerate([0.60, 0.70, 0.65, 0.50, 0.66])]
    assert median_run(runs).seed == 2


def test_median_run_even_picks_closest_then_lower_seed(run_factory: Callable[..., Run]) -> None:
    # median 0.64: 0.63 (seed 1) is 0.01 away, 0.66 (seed 3) 0.02 away
    runs = [run_factory(s, r) for s, r in enumerate([0.50, 0.63, 0.70, 0.65])]
    assert median_run(runs).seed == 1
    # median 0.65 exactly between 0.64 (seed 2) and 0.66 (seed 0): tie -> lower seed
    runs = [run_factory(s, r) for s, r in enumerate([0.66, 0.70, 0.64, 0.60])]
    assert median_run(runs).seed == 0
    with pytest.raises(ValueError, match="no runs"):
        median_run([])


def test_table3_reward_iqr_and_gait_of_median_run(shared_compare: Path) -> None:
    comp = load_comparison(shared_compare)
    rows = table3_rows(comp)
    assert len(rows) == 9
    assert set(TABLE3_COLUMNS) <= set(rows[0])
    row = next(r for r in rows if r["terrain"] == "clay" and r["algorithm"] == "tgpso")
    rewards = np.asarray([r.best_reward for r in comp.group("clay", "tgpso")])
    q1, q3 = np.percentile(rewards, [25, 75])
    assert row["reward"] == pytest.approx(np.median(rewards))
    assert row["reward_iqr"] == pytest.approx(q3 - q1)
    assert row["n_seeds"] == 5
    chosen = comp.runs[("clay", "tgpso", row["median_seed"])]
    assert chosen.best_reward == pytest.approx(np.median(rewards))  # odd n: the median itself
    assert row["step_length_m"] == chosen.best_value("step_length_m")
    assert row["step_frequency_hz"] == chosen.best_value("step_frequency_hz")
    assert row["paper_step_length_m"] == 0.117 and row["paper_reward"] == 0.71
    assert row["reward_minus_paper"] == pytest.approx(row["reward"] - 0.71)
    fixed = next(r for r in rows if r["terrain"] == "rock" and r["algorithm"] == "fixed")
    assert fixed["reward_iqr"] == 0.0
    assert (fixed["step_length_m"], fixed["step_height_m"]) == (0.18, 0.07)


def test_table2_and_unknown_cells(make_compare: Callable[..., Path]) -> None:
    comp = load_comparison(make_compare(terrains=("rock", "mud"), algorithms=("cma", "tgpso"),
                                        seeds=(0, 1, 2)))
    rows = table2_rows(comp)
    assert [r["terrain"] for r in rows] == ["rock", "mud"]
    assert rows[0]["paper_speed_mps"] == 0.21 and rows[0]["paper_com_z_std_m"] == 0.4e-3
    assert rows[1]["paper_cot"] is None
    assert rows[0]["speed_mps"] == comp.runs[("rock", "tgpso", rows[0]["median_seed"])] \
        .best_value("speed_mps")
    cma = next(r for r in table3_rows(comp) if r["algorithm"] == "cma")
    assert cma["paper_reward"] is None and cma["reward_minus_paper"] is None
    assert table2_rows(comp, reference="pso") == []


def test_write_csv_round_trip(tmp_path: Path) -> None:
    path = write_csv(tmp_path / "t.csv", ("a", "b", "c"),
                     [{"a": 0.1 + 0.2, "b": None, "c": "x"}, {"a": float("nan"), "b": 3}])
    with path.open(newline="") as handle:
        rows = list(csv.reader(handle))
    assert rows == [["a", "b", "c"], ["0.3", "", "x"], ["", "3", ""]]
    assert format_value(1.23456789012345) == "1.23456789"
