"""The compact per-run data a results folder keeps, and the comparison read back from it.

A comparison's run folders (``runs/<terrain>/<algorithm>/seed<k>/``) hold every metric of every
evaluation, far too much to commit.  ``export_dataset`` writes what the report is computed from:

- ``data/evaluations.csv.gz``: every evaluation of every run (terrain, algorithm, seed,
  eval_index, iteration, gait L m / H m / f Hz, reward, fitness, failed), numbers to
  ``DIGITS`` significant digits (L to a micrometre, rewards to 1e-6; the report prints fewer);
- ``data/runs.csv``: one row per run: its evaluation count, stop reason, the iterations at
  which TGPSO's stagnation test fired and at which it re-seeded, and its best evaluation with
  every metric and score the report uses, at full precision.

A comparison that searched other gait families than the tripod adds, at the end of both
files, each evaluation's ``gait_family`` and the parameters beyond L, H, f its families declare
(``best_gait_family``, ... in runs.csv); a tripod comparison's files are as before.

Both are deterministic functions of the runs (gzip without timestamp or file name), so the same
runs give the same bytes.  ``load_dataset`` rebuilds the ``Comparison`` the analysis works on
from ``compare.json`` and these two files alone: the report is a function of them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.analysis.load import (
    FAMILY_COLUMN,
    GAIT_COLUMNS,
    Comparison,
    Run,
    load_comparison,
    read_compare_meta,
)
from tgpso.results.files import (
    csv_text,
    gzip_member,
    read_csv_dicts,
    write_atomic,
    write_bytes_atomic,
)
from tgpso.results.layout import COMPARE, DATA_DIR, REPRODUCE, CompareFolder, require_kind

__all__ = [
    "BEST_COLUMNS",
    "DATA_DIR",
    "DIGITS",
    "EVALUATION_DATA_COLUMNS",
    "RUN_DATA_COLUMNS",
    "dataset_paths",
    "export_dataset",
    "family_columns",
    "has_dataset",
    "load_dataset",
]

DIGITS = 7
"""Significant digits of the per-evaluation numbers in evaluations.csv.gz."""

EVALUATION_DATA_COLUMNS = ("terrain", "algorithm", "seed", "eval_index", "iteration",
                           *GAIT_COLUMNS, "reward", "fitness", "failed")
BEST_COLUMNS = ("eval_index", "iteration", *GAIT_COLUMNS, "speed_mps", "com_z_std_m", "cot",
                "sinkage_m", "support_margin", "force_balance_cv", "speed_score",
                "stability_score", "efficiency_score", "lambda_speed", "lambda_stability",
                "lambda_efficiency", "reward", "fitness", "failed", "detected_terrain")
"""Fields of each run's best evaluation kept in runs.csv (as ``best_<field>``)."""
RUN_DATA_COLUMNS = ("terrain", "algorithm", "seed", "evaluations", "stop_reason",
                    "stagnation_iterations", "reseed_iterations",
                    *(f"best_{c}" for c in BEST_COLUMNS))
_TEXT = frozenset({"terrain", "algorithm", "detected_terrain", "stop_reason", "failed"})
_EVENTS = ("stagnation_iterations", "reseed_iterations")


def dataset_paths(results_dir: Path) -> tuple[Path, Path]:
    """(evaluations.csv.gz, runs.csv) of a results folder."""
    folder = CompareFolder(Path(results_dir))
    return folder.data_evaluations, folder.data_runs


def has_dataset(results_dir: Path) -> bool:
    return CompareFolder(Path(results_dir)).has_data


def _short(value: Any) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return "" if math.isnan(value) else format(float(value), f".{DIGITS}g")
    return "" if value is None else str(value)


def _exact(value: Any) -> str:
    """Full precision (repr round-trips exactly) for the best evaluation's fields."""
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return _short(value)


def family_columns(runs: Sequence[Run]) -> tuple[str, ...]:
    """The columns a comparison of other families adds: () when every run searched the
    tripod alone, else ``gait_family`` and the parameters beyond L, H, f, in order."""
    if all(run.gait_families == ("tripod",) for run in runs):
        return ()
    extra: list[str] = []
    for run in runs:
        extra.extend(n for n in run.parameter_names if n not in GAIT_COLUMNS and n not in extra)
    return (FAMILY_COLUMN, *extra)


def _family_values(run: Run, extra: Sequence[str], i: int) -> list[str]:
    if not extra:
        return []
    family = run.columns.get(FAMILY_COLUMN)
    name = str(family[i]) if family is not None and str(family[i]) else "tripod"
    return [name, *(_short(float(run.column(c)[i])) for c in extra[1:])]


def _evaluation_rows(run: Run, extra: Sequence[str] = ()) -> list[list[str]]:
    keys = [run.terrain, run.algorithm, str(run.seed)]
    cols = [run.column(c) for c in ("eval_index", "iteration", *GAIT_COLUMNS, "reward",
                                    "fitness")]
    failed = run.columns["failed"]
    return [keys + [_short(int(cols[0][i])), _short(int(cols[1][i]))]
            + [_short(float(c[i])) for c in cols[2:]] + [_short(bool(failed[i]))]
            + _family_values(run, extra, i)
            for i in range(run.n_evaluations)]


def _run_row(run: Run, extra: Sequence[str] = ()) -> list[str]:
    events = [";".join(str(t) for t in run.events.get(name, ())) for name in _EVENTS]
    best = [_exact(run.best.get(c)) for c in BEST_COLUMNS]
    family = ([run.best_family, *(_exact(run.best.get(c)) for c in extra[1:])]
              if extra else [])
    return [run.terrain, run.algorithm, str(run.seed), str(run.n_evaluations), run.stop_reason,
            *events, *best, *family]


def export_dataset(compare_dir: Path) -> tuple[Path, Path]:
    """Write data/evaluations.csv.gz and data/runs.csv from the run folders of a comparison."""
    comparison = load_comparison(compare_dir)
    evaluations, runs = dataset_paths(compare_dir)
    ordered = [comparison.runs[(t, a, s)] for t in comparison.terrains
               for a in comparison.algorithms for s in comparison.seeds]
    extra = family_columns(ordered)
    text = csv_text((*EVALUATION_DATA_COLUMNS, *extra),
                    [row for run in ordered for row in _evaluation_rows(run, extra)])
    write_bytes_atomic(evaluations, gzip_member(text))
    write_atomic(runs, csv_text((*RUN_DATA_COLUMNS, *(f"best_{c}" for c in extra)),
                                [_run_row(run, extra) for run in ordered]))
    return evaluations, runs


def _number(path: Path, key: str, text: str) -> float:
    try:
        return math.nan if text == "" else float(text)
    except ValueError:
        raise ValueError(f"{path}: column {key!r} holds a non-number {text!r}") from None


def _value(path: Path, key: str, text: str) -> Any:
    if key == "failed":
        return text == "true"
    return text if key in _TEXT or key == FAMILY_COLUMN else _number(path, key, text)


def _columns(path: Path, rows: Sequence[Mapping[str, str]]) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    extra = [k for k in rows[0] if k not in EVALUATION_DATA_COLUMNS]
    for key in (*EVALUATION_DATA_COLUMNS[3:], *extra):
        if key == "failed":
            out[key] = np.asarray([r[key] == "true" for r in rows], dtype=bool)
        elif key == FAMILY_COLUMN:
            out[key] = np.asarray([r[key] for r in rows], dtype=str)
        else:
            out[key] = np.asarray([_number(path, key, r[key]) for r in rows], dtype=float)
    return out


def _read_evaluations(path: Path) -> dict[tuple[str, str, int], dict[str, np.ndarray]]:
    grouped: dict[tuple[str, str, int], list[dict[str, str]]] = {}
    for row in read_csv_dicts(path, EVALUATION_DATA_COLUMNS):
        key = (row["terrain"], row["algorithm"], int(_number(path, "seed", row["seed"])))
        grouped.setdefault(key, []).append(row)
    return {key: _columns(path, rows) for key, rows in grouped.items()}


def _events(path: Path, row: Mapping[str, str]) -> dict[str, tuple[int, ...]]:
    try:
        return {name: tuple(int(t) for t in row[name].split(";")) for name in _EVENTS
                if row[name]}
    except ValueError:
        raise ValueError(f"{path}: bad iteration list in run {row['terrain']}/"
                         f"{row['algorithm']}/seed{row['seed']}") from None


def load_dataset(results_dir: Path) -> Comparison:
    """The comparison of ``results_dir`` from compare.json and data/ alone (ValueError naming
    the path when something is missing or corrupt)."""
    results_dir = Path(results_dir)
    if not results_dir.is_dir():
        raise ValueError(f"{results_dir}: missing results folder")
    require_kind(results_dir, (COMPARE, REPRODUCE), "the analysis")
    meta, terrains, algorithms, seeds = read_compare_meta(results_dir)
    evaluations_path, runs_path = dataset_paths(results_dir)
    for path in (evaluations_path, runs_path):
        if not path.is_file():
            raise ValueError(f"{path}: missing file (this folder holds no per-run data; "
                             "it is written by tgpso reproduce/compare)")
    columns = _read_evaluations(evaluations_path)
    runs: dict[tuple[str, str, int], Run] = {}
    for row in read_csv_dicts(runs_path, RUN_DATA_COLUMNS):
        key = (row["terrain"], row["algorithm"], int(_number(runs_path, "seed", row["seed"])))
        if key not in columns:
            raise ValueError(f"{evaluations_path}: no evaluations of run {key}")
        extra = [c.removeprefix("best_") for c in row if c not in RUN_DATA_COLUMNS]
        best = {c: _value(runs_path, c, row[f"best_{c}"]) for c in (*BEST_COLUMNS, *extra)}
        runs[key] = Run(terrain=key[0], algorithm=key[1], seed=key[2], path=runs_path,
                        config={}, columns=columns[key], best=best, history=np.asarray([]),
                        stop_reason=row["stop_reason"], events=_events(runs_path, row),
                        parameter_names=(*GAIT_COLUMNS,
                                         *(c for c in extra if c != FAMILY_COLUMN)))
    missing = [k for k in ((t, a, s) for t in terrains for a in algorithms for s in seeds)
               if k not in runs]
    if missing:
        raise ValueError(f"{runs_path}: missing run(s) " + ", ".join(
            f"{t}/{a}/seed{s}" for t, a, s in missing[:3]) + (" ..." if len(missing) > 3 else ""))
    return Comparison(path=results_dir, meta=meta, terrains=terrains, algorithms=algorithms,
                      seeds=seeds, runs=runs)
