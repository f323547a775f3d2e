"""Table 3 (every method's gait and reward per terrain) and Table 2 (TGPSO's optimum), as CSV rows.

A cell's reward is the median over seeds of each run's best reward; its gait is that of the
*median run*: the run whose best reward is closest to that median (ties -> lower seed), so the
gait shown is one that was really found, not a mix of medians of L, H and f.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from tgpso.analysis.load import GAIT_COLUMNS, Comparison, Run
from tgpso.analysis.paper import PAPER_TABLE2, PAPER_TABLE3
from tgpso.results.files import csv_text, write_atomic

__all__ = [
    "TABLE2_COLUMNS",
    "TABLE3_COLUMNS",
    "best_rewards",
    "format_value",
    "median_run",
    "table2_rows",
    "table3_rows",
    "write_csv",
]

TABLE3_COLUMNS = (
    "terrain", "algorithm", *GAIT_COLUMNS, "reward", "reward_iqr", "reward_q1", "reward_q3",
    "n_seeds", "median_seed", "median_run_reward", "median_run_fitness",
    *(f"paper_{c}" for c in GAIT_COLUMNS), "paper_reward", "reward_minus_paper",
)
"""table3.csv: gait in m, m, Hz of the median run; reward statistics over seeds; paper's cell."""

TABLE2_METRICS = ("speed_mps", "com_z_std_m", "cot")

_TABLE2_OURS = (*GAIT_COLUMNS, *TABLE2_METRICS, "reward", "stability_score", "speed_score",
                "efficiency_score", "sinkage_m")
_TABLE2_PAPER = (*GAIT_COLUMNS, *TABLE2_METRICS, "reward")

TABLE2_COLUMNS = (
    "terrain", "algorithm", "median_seed", "n_seeds", *_TABLE2_OURS,
    *(f"paper_{c}" for c in _TABLE2_PAPER),
)
"""table2.csv: the reference method's median run per terrain (speed m/s, COM std m, COT)."""


def best_rewards(runs: Sequence[Run]) -> np.ndarray:
    """Each run's best reward, in the order given (dimensionless, higher is better)."""
    return np.asarray([run.best_reward for run in runs], dtype=float)


def median_run(runs: Sequence[Run]) -> Run:
    """The run whose best reward is closest to the median over runs; ties -> lower seed."""
    if not runs:
        raise ValueError("median_run: no runs")
    rewards = best_rewards(runs)
    median = float(np.median(rewards))
    return min(zip(rewards, runs, strict=True),
               key=lambda pair: (abs(pair[0] - median), pair[1].seed))[1]


def _paper_cell(terrain: str, algorithm: str) -> dict[str, float | None]:
    cell = PAPER_TABLE3.get((terrain, algorithm))
    names = (*(f"paper_{c}" for c in GAIT_COLUMNS), "paper_reward")
    if cell is None:
        return dict.fromkeys(names)
    values = (cell.step_length_m, cell.step_height_m, cell.step_frequency_hz, cell.reward)
    return dict(zip(names, values, strict=True))


def table3_row(runs: Sequence[Run]) -> dict[str, object]:
    """One Table 3 row for the runs (all seeds) of one (terrain, algorithm) cell."""
    rewards = best_rewards(runs)
    q1, median, q3 = (float(q) for q in np.percentile(rewards, [25.0, 50.0, 75.0]))
    chosen = median_run(runs)
    row: dict[str, object] = {"terrain": chosen.terrain, "algorithm": chosen.algorithm}
    row.update({c: chosen.best_value(c) for c in GAIT_COLUMNS})
    row.update({"reward": median, "reward_iqr": q3 - q1, "reward_q1": q1, "reward_q3": q3,
                "n_seeds": len(runs), "median_seed": chosen.seed,
                "median_run_reward": chosen.best_reward,
                "median_run_fitness": chosen.best_value("fitness")})
    paper = _paper_cell(chosen.terrain, chosen.algorithm)
    row.update(paper)
    paper_reward = paper["paper_reward"]
    row["reward_minus_paper"] = None if paper_reward is None else median - paper_reward
    return row


def table3_rows(comparison: Comparison) -> list[dict[str, object]]:
    """Table 3: one row per terrain and algorithm, in compare.json order."""
    return [table3_row(comparison.group(t, a))
            for t in comparison.terrains for a in comparison.algorithms]


def table2_rows(comparison: Comparison, reference: str = "tgpso") -> list[dict[str, object]]:
    """Table 2: the reference method's median run per terrain; empty if it was not run."""
    if reference not in comparison.algorithms:
        return []
    rows = []
    for terrain in comparison.terrains:
        runs = comparison.group(terrain, reference)
        chosen = median_run(runs)
        row: dict[str, object] = {"terrain": terrain, "algorithm": reference,
                                  "median_seed": chosen.seed, "n_seeds": len(runs)}
        for key in _TABLE2_OURS:
            row[key] = chosen.best_value(key)
        paper = PAPER_TABLE2.get(terrain) if reference == "tgpso" else None
        for key in _TABLE2_PAPER:
            row[f"paper_{key}"] = None if paper is None else getattr(paper, key)
        rows.append(row)
    return rows


def format_value(value: object) -> str:
    """CSV text of a cell: blank for None/NaN, 10 significant digits for floats."""
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else format(value, ".10g")
    return str(value)


def write_csv(path: Path, columns: Sequence[str], rows: Sequence[Mapping[str, object]]) -> Path:
    """Write rows (dicts) as CSV with a header; missing keys are blank. Returns the path."""
    path = Path(path)
    write_atomic(path, csv_text(columns, [[format_value(row.get(c)) for c in columns]
                                          for row in rows], lineterminator="\r\n"))
    return path
