"""Read a finished comparison folder into NumPy arrays (the analysis never sees live objects).

Layout (written by the experiment runner)::

    COMPARE_DIR/compare.json                      terrains, algorithms, seeds, budget, ...
    COMPARE_DIR/runs/<terrain>/<algorithm>/seed<k>/config.json
                                                  .../evaluations.csv   one row per evaluation
                                                  .../result.json       best, history, evaluations

The layout is ``tgpso.results.layout.CompareFolder``'s and the files are read through
``tgpso.results``.  Every problem (missing file, bad JSON, missing column, unparsable number, a
run filed under the wrong folder, a folder of another kind) raises ``ValueError`` naming the
offending path.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.results.files import read_csv, read_json_object
from tgpso.results.layout import COMPARE, REPRODUCE, CompareFolder, RunFolder, require_kind
from tgpso.results.runs import TRIPOD_ONLY, recorded_families

__all__ = [
    "FAMILY_COLUMN",
    "GAIT_COLUMNS",
    "REQUIRED_COLUMNS",
    "Comparison",
    "Run",
    "load_comparison",
    "load_run",
    "read_compare_meta",
    "run_dir",
]

GAIT_COLUMNS = ("step_length_m", "step_height_m", "step_frequency_hz")
"""The decision variables every gait family has: stride L (m), step height H (m), step
frequency f (Hz); a run of other families records its parameters in result.json
(``gait_parameters``) and each evaluation's family (``FAMILY_COLUMN``)."""
FAMILY_COLUMN = "gait_family"

REQUIRED_COLUMNS = ("eval_index", "iteration", "index", *GAIT_COLUMNS, "reward", "fitness",
                    "failed")
"""Columns evaluations.csv must have; other columns are read when present."""

NUMERIC_COLUMNS = frozenset({
    "eval_index", "iteration", "index", *GAIT_COLUMNS, "speed_mps", "com_z_std_m", "cot",
    "sinkage_m", "support_margin", "force_balance_cv", "speed_score", "stability_score",
    "efficiency_score", "reward", "fitness",
})
"""Contract columns that must parse as numbers (blank -> NaN); unknown columns may be text."""

STRING_COLUMNS = frozenset({"reason", "violations", "detected_terrain", FAMILY_COLUMN})
_TRUE = frozenset({"true", "1", "yes"})
_FALSE = frozenset({"false", "0", "no", ""})


@dataclass(frozen=True, eq=False)
class Run:
    """One finished optimisation run: its evaluations (sorted by ``eval_index``) and result."""

    terrain: str
    algorithm: str
    seed: int
    path: Path
    config: Mapping[str, Any]
    columns: Mapping[str, np.ndarray]
    """evaluations.csv by column: floats (NaN where blank), ``failed`` as bool, text as str."""
    best: Mapping[str, Any]
    """result.json's best evaluation (numbers as float where they parse)."""
    history: np.ndarray
    """result.json's best fitness after each iteration (as recorded by the runner)."""
    stop_reason: str
    events: Mapping[str, tuple[int, ...]] = field(default_factory=dict)
    """result.json's events: TGPSO's ``stagnation_iterations`` and ``reseed_iterations``
    (0-based iterations after which the test fired / the swarm was re-seeded); empty for
    other methods."""
    gait_families: tuple[str, ...] = TRIPOD_ONLY
    """The gait families the run searched (config.json; the tripod when it records none)."""
    parameter_names: tuple[str, ...] = GAIT_COLUMNS
    """The gait parameters its rows hold (result.json's ``gait_parameters``; L, H, f)."""

    @property
    def best_family(self) -> str:
        """The gait family of the best evaluation (the tripod when its record names none)."""
        value = self.best.get(FAMILY_COLUMN)
        return value if isinstance(value, str) and value else TRIPOD_ONLY[0]

    @property
    def n_evaluations(self) -> int:
        """Number of evaluation rows."""
        return len(self.columns["eval_index"])

    @property
    def best_reward(self) -> float:
        """Reward of the run's best evaluation (dimensionless, higher is better)."""
        return self.best_value("reward")

    def best_value(self, key: str) -> float:
        """A numeric field of the best evaluation (NaN when absent or not a number)."""
        value = self.best.get(key)
        return float(value) if isinstance(value, (int, float)) else math.nan

    def column(self, name: str) -> np.ndarray:
        """One column of evaluations.csv; all-NaN floats when the runner did not write it."""
        if name in self.columns:
            return self.columns[name]
        return np.full(self.n_evaluations, np.nan)

    def best_so_far(self) -> np.ndarray:
        """Running minimum of fitness in evaluation order (entry k: best of the first k+1)."""
        fitness = self.columns["fitness"].astype(float)
        return np.fmin.accumulate(np.where(np.isnan(fitness), np.inf, fitness))

    def best_per_iteration(self) -> np.ndarray:
        """Best fitness after each iteration 0, 1, ... (running minimum at its last evaluation)."""
        iterations = self.columns["iteration"].astype(int)
        curve = self.best_so_far()
        last = [np.flatnonzero(iterations == it)[-1] for it in np.unique(iterations)]
        return curve[np.asarray(last, dtype=int)]


@dataclass(frozen=True, eq=False)
class Comparison:
    """A whole comparison grid: metadata from compare.json and every run, keyed by cell."""

    path: Path
    meta: Mapping[str, Any]
    terrains: tuple[str, ...]
    algorithms: tuple[str, ...]
    seeds: tuple[int, ...]
    runs: Mapping[tuple[str, str, int], Run]

    def group(self, terrain: str, algorithm: str) -> list[Run]:
        """The runs of one (terrain, algorithm) cell, in seed order."""
        return [self.runs[(terrain, algorithm, seed)] for seed in self.seeds]


def run_dir(compare_dir: Path, terrain: str, algorithm: str, seed: int) -> Path:
    """The folder of one run inside a comparison folder."""
    return CompareFolder(Path(compare_dir)).run(terrain, algorithm, seed).root


def _as_number(text: str) -> float:
    return math.nan if text.strip() == "" else float(text)


def _parse_bool(values: Sequence[str], path: Path) -> np.ndarray:
    out = np.zeros(len(values), dtype=bool)
    for row, value in enumerate(values):
        low = value.strip().lower()
        if low not in _TRUE and low not in _FALSE:
            raise ValueError(f"{path}: row {row + 1}: 'failed' must be true/false, got {value!r}")
        out[row] = low in _TRUE
    return out


def _parse_column(name: str, values: list[str], path: Path) -> np.ndarray:
    if name == "failed":
        return _parse_bool(values, path)
    if name in STRING_COLUMNS:
        return np.asarray(values, dtype=str)
    try:
        return np.asarray([_as_number(v) for v in values], dtype=float)
    except ValueError as exc:
        if name in NUMERIC_COLUMNS:
            raise ValueError(f"{path}: column {name!r} holds a non-number ({exc})") from exc
        return np.asarray(values, dtype=str)


def _read_evaluations(path: Path) -> dict[str, np.ndarray]:
    rows = read_csv(path)
    if len(rows) < 2:
        raise ValueError(f"{path}: no evaluation rows (need a header and at least one row)")
    header, body = rows[0], rows[1:]
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)}")
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}: line {number} has {len(row)} fields, header {len(header)}")
    columns = {name: _parse_column(name, [r[i] for r in body], path)
               for i, name in enumerate(header)}
    for name in ("eval_index", "iteration", "index"):
        values = columns[name]
        if np.any(~np.isfinite(values)) or np.any(values != np.round(values)):
            raise ValueError(f"{path}: column {name!r} must hold whole numbers in every row")
    order = np.argsort(columns["eval_index"], kind="stable")
    if len(np.unique(columns["eval_index"])) != len(order):
        raise ValueError(f"{path}: duplicate eval_index values")
    return {name: values[order] for name, values in columns.items()}


def _numeric_fields(record: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in record.items():
        if isinstance(value, str) and key not in STRING_COLUMNS:
            try:
                value = float(value)
            except ValueError:
                pass
        out[key] = value
    return out


def _check_config(config: Mapping[str, Any], path: Path, expected: Mapping[str, Any]) -> None:
    for key, want in expected.items():
        if key in config and config[key] != want:
            raise ValueError(f"{path}: {key} is {config[key]!r}, but the run is filed under "
                             f"{want!r}")


def load_run(path: Path, terrain: str, algorithm: str, seed: int) -> Run:
    """Read one run folder; ``ValueError`` naming the path if anything is missing or corrupt."""
    path = Path(path)
    if not path.is_dir():
        raise ValueError(f"{path}: missing run folder")
    folder = RunFolder(path)
    config = read_json_object(folder.config)
    _check_config(config, folder.config,
                  {"terrain": terrain, "algorithm": algorithm, "seed": seed})
    columns = _read_evaluations(folder.evaluations)
    result = read_json_object(folder.result)
    best = result.get("best")
    if not isinstance(best, dict) or not isinstance(best.get("reward"), (int, float)):
        raise ValueError(f"{folder.result}: 'best' must be an object with a numeric "
                         "'reward'")
    declared = result.get("evaluations")
    if isinstance(declared, int) and declared != len(columns["eval_index"]):
        raise ValueError(f"{path}: result.json says {declared} evaluations, evaluations.csv "
                         f"has {len(columns['eval_index'])} rows")
    try:
        history = np.asarray(result.get("history", []), dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{folder.result}: 'history' is not a list of numbers") from exc
    inner = config.get("config")
    try:
        families = recorded_families(inner if isinstance(inner, dict) else {})
    except ValueError as exc:
        raise ValueError(f"{folder.config}: {exc}") from None
    return Run(terrain=terrain, algorithm=algorithm, seed=seed, path=path, config=config,
               columns=columns, best=_numeric_fields(best), history=history,
               stop_reason=str(result.get("stop_reason", "")),
               events=_events(result.get("events"), folder.result), gait_families=families,
               parameter_names=_parameter_names(result.get("gait_parameters"), folder.result))


def _parameter_names(raw: object, path: Path) -> tuple[str, ...]:
    if raw is None:
        return GAIT_COLUMNS
    if not isinstance(raw, list) or not all(isinstance(n, str) for n in raw):
        raise ValueError(f"{path}: 'gait_parameters' must be a list of column names")
    return tuple(raw)


def _events(raw: object, path: Path) -> dict[str, tuple[int, ...]]:
    if raw is None:
        return {}
    if not isinstance(raw, dict) or not all(
            isinstance(v, list) and all(isinstance(t, int) for t in v) for v in raw.values()):
        raise ValueError(f"{path}: 'events' must map names to lists of iterations")
    return {str(k): tuple(v) for k, v in raw.items() if v}  # no entry: nothing happened


def _names(meta: Mapping[str, Any], key: str, path: Path) -> tuple[str, ...]:
    values = meta.get(key)
    if not isinstance(values, list) or not values or not all(isinstance(v, str) for v in values):
        raise ValueError(f"{path}: {key!r} must be a non-empty list of names")
    return tuple(values)


def _seeds(meta: Mapping[str, Any], path: Path) -> tuple[int, ...]:
    values = meta.get("seeds")
    if (not isinstance(values, list) or not values
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in values)):
        raise ValueError(f"{path}: 'seeds' must be a non-empty list of integers")
    if len(set(values)) != len(values):
        raise ValueError(f"{path}: 'seeds' has duplicates")
    return tuple(values)


def read_compare_meta(compare_dir: Path) -> tuple[dict[str, Any], tuple[str, ...],
                                                  tuple[str, ...], tuple[int, ...]]:
    """compare.json of a comparison folder: (meta, terrains, algorithms, seeds)."""
    meta_path = CompareFolder(Path(compare_dir)).meta
    meta = read_json_object(meta_path)
    return (meta, _names(meta, "terrains", meta_path), _names(meta, "algorithms", meta_path),
            _seeds(meta, meta_path))


def load_comparison(compare_dir: Path) -> Comparison:
    """Read compare.json and every run it lists (all terrains x algorithms x seeds)."""
    compare_dir = Path(compare_dir)
    if not compare_dir.is_dir():
        raise ValueError(f"{compare_dir}: missing comparison folder")
    require_kind(compare_dir, (COMPARE, REPRODUCE), "the analysis")
    meta, terrains, algorithms, seeds = read_compare_meta(compare_dir)
    runs = {(t, a, s): load_run(run_dir(compare_dir, t, a, s), t, a, s)
            for t in terrains for a in algorithms for s in seeds}
    return Comparison(path=compare_dir, meta=meta, terrains=terrains, algorithms=algorithms,
                      seeds=seeds, runs=runs)
