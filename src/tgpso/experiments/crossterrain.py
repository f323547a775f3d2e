"""Do the terrains differ?  Evaluate each terrain's optimum on every terrain, and the fixed gait
everywhere, and say in numbers what SPEC section 8 predicts: with Table 1 stiffnesses the
grounds barely differ at one gait, so any terrain-specific optimum comes from the weights.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from tgpso.gait.params import FIXED_GAIT, GaitParams
from tgpso.ground import GroundModel
from tgpso.results.files import read_csv_dicts, write_atomic
from tgpso.results.rows import format_row, header_line
from tgpso.tasks import Evaluator, EvaluatorSettings

CROSS_COLUMNS = ("optimum_of", "evaluated_on", "detected_terrain", "step_length_m",
                 "step_height_m", "step_frequency_hz", "speed_mps", "com_z_std_m", "cot",
                 "sinkage_m", "reward", "reward_true_weights")
_COMPARED = ("speed_mps", "com_z_std_m", "cot", "support_margin")


def optima_from_table2(path: Path) -> dict[str, GaitParams]:
    """Each terrain's optimum gait from a table2.csv written by the analysis."""
    return {row["terrain"]: GaitParams(float(row["step_length_m"]), float(row["step_height_m"]),
                                       float(row["step_frequency_hz"]))
            for row in read_csv_dicts(path)}


def cross_evaluations(n_optima: int, n_terrains: int) -> int:
    """Evaluations ``cross_evaluate`` makes: the optima and the fixed gait on every terrain,
    once with each of the two weightings."""
    return 2 * (n_optima + 1) * n_terrains


def cross_evaluate(optima: dict[str, GaitParams], terrains: Sequence[GroundModel],
                   settings: EvaluatorSettings, nthread: int = 2,
                   progress: Callable[[int, int], None] | None = None) -> list[dict[str, Any]]:
    """Every optimum (and the fixed gait) on every terrain: reward with the detected terrain's
    weights, and with the evaluated terrain's own weights (to separate ground from weights).

    ``progress(done, total)`` (if given) is called with the evaluations made so far, at the
    start and after each batch."""
    gaits = {**optima, "fixed": FIXED_GAIT}
    true_settings = replace(settings, weights_from="true")
    total, done = cross_evaluations(len(optima), len(terrains)), 0
    report = progress or (lambda done, total: None)
    report(done, total)
    rows = []
    for terrain in terrains:
        with Evaluator(terrain, settings, nthread=nthread) as ev:
            detected = ev.evaluate(list(gaits.values()))
        report(done := done + len(gaits), total)
        with Evaluator(terrain, true_settings, nthread=nthread) as ev:
            true = ev.evaluate(list(gaits.values()))
        report(done := done + len(gaits), total)
        for name, a, b in zip(gaits, detected, true, strict=True):
            rec = a.to_dict()
            rows.append({"optimum_of": name, "evaluated_on": terrain.name,
                         **{k: rec[k] for k in CROSS_COLUMNS[2:-1]},
                         "reward_true_weights": b.reward.reward,
                         **{k: rec.get(k) for k in _COMPARED}})
    return rows


def write_cross_terrain(path: Path, rows: Sequence[dict[str, Any]]) -> Path:
    write_atomic(path, header_line(CROSS_COLUMNS) + "".join(
        format_row({k: r[k] for k in CROSS_COLUMNS}, CROSS_COLUMNS) for r in rows))
    return path
