"""Read a landscape folder (written by ``tgpso landscape``) into arrays.

Layout::

    DIR/config.json          what a resume must match, and the versions
    DIR/evaluations.csv.gz   one row per evaluation: phase (grid | polish), eval_index,
                             iL, iH, iF (grid indices; blank for polish), start (the polish
                             start it belongs to; blank for grid), then every column of an
                             evaluation record (gait L m, H m, f Hz, metrics, scores, reward,
                             fitness, failed, ...); floats exact (repr)
    DIR/landscape.json       axes, grid_shape, evaluations, best, best_grid, polish_gain,
                             polish, local_maxima, numerics, config
    DIR/timing.json          wall-clock figures (the only file that differs between runs)

``pandas.read_csv("DIR/evaluations.csv.gz")`` reads the data file in one line; without pandas
``load_landscape(DIR).grid("reward")`` gives the (nL, nH, nF) array.  Every problem raises
``ValueError`` naming the offending path.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.results.files import read_csv, read_json_object
from tgpso.results.layout import EVALUATIONS_FILE, LANDSCAPE_FILE

__all__ = [
    "AXIS_COLUMNS",
    "EVALUATIONS_FILE",
    "GRID",
    "INDEX_COLUMNS",
    "LANDSCAPE_FILE",
    "PLACE_COLUMNS",
    "POLISH",
    "Landscape",
    "load_landscape",
    "read_summary",
]

GRID, POLISH = "grid", "polish"
"""The phases of a landscape: the full grid, then the local polish from its best points."""
AXIS_COLUMNS = ("step_length_m", "step_height_m", "step_frequency_hz")
INDEX_COLUMNS = ("iL", "iH", "iF")
"""A grid row's indices along L, H and f (0-based, C order: f runs fastest)."""
PLACE_COLUMNS = ("phase", "eval_index", *INDEX_COLUMNS, "start")
"""The columns before the evaluation record's in evaluations.csv.gz."""
_TEXT = frozenset({"phase", "terrain", "detected_terrain", "reason", "violations",
                   "constants_version"})


def read_summary(folder: Path) -> dict[str, Any]:
    """landscape.json of a landscape folder."""
    path = Path(folder) / LANDSCAPE_FILE
    if not path.is_file():
        raise ValueError(f"{path}: missing file (not a finished tgpso landscape folder)")
    data = read_json_object(path)
    for key in ("axes", "grid_shape", "best", "best_grid"):
        if key not in data:
            raise ValueError(f"{path}: missing {key!r}")
    return data


@dataclass(frozen=True, eq=False)
class Landscape:
    """A finished landscape: its summary (landscape.json) and every evaluation by column."""

    path: Path
    summary: Mapping[str, Any]
    axes: tuple[np.ndarray, ...]
    """Grid values of L (m), H (m) and f (Hz)."""
    columns: Mapping[str, np.ndarray]
    """evaluations.csv.gz by column: floats (NaN where blank), ``failed`` bool, text str."""

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(a) for a in self.axes)

    def grid(self, name: str) -> np.ndarray:
        """Column ``name`` of the grid rows as an array of ``shape`` (NaN where missing)."""
        out = np.full(self.shape, np.nan)
        rows = self.columns["phase"] == GRID
        index = tuple(self.columns[c][rows].astype(int) for c in INDEX_COLUMNS)
        out[index] = self.columns[name][rows].astype(float)
        return out

    def best_gait(self) -> tuple[float, float, float]:
        """(L m, H m, f Hz) of the reference optimum."""
        best = self.summary["best"]
        return (float(best["step_length_m"]), float(best["step_height_m"]),
                float(best["step_frequency_hz"]))


def _number(text: str) -> float:
    return math.nan if text == "" else float(text)


def _column(name: str, values: list[str]) -> np.ndarray:
    if name == "failed":
        return np.asarray([v == "true" for v in values], dtype=bool)
    if name not in _TEXT:
        try:
            return np.asarray([_number(v) for v in values], dtype=float)
        except ValueError:
            pass
    return np.asarray(values, dtype=str)


def _read_rows(path: Path) -> dict[str, np.ndarray]:
    rows = read_csv(path)
    if len(rows) < 2:
        raise ValueError(f"{path}: no evaluation rows")
    header, body = rows[0], rows[1:]
    missing = [c for c in (*PLACE_COLUMNS, *AXIS_COLUMNS, "reward", "failed") if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)}")
    if any(len(r) != len(header) for r in body):
        raise ValueError(f"{path}: a row has another number of fields than the header")
    return {name: _column(name, [r[i] for r in body]) for i, name in enumerate(header)}


def load_landscape(folder: Path) -> Landscape:
    """landscape.json and evaluations.csv.gz of a finished landscape folder."""
    folder = Path(folder)
    summary = read_summary(folder)
    path = folder / LANDSCAPE_FILE
    try:
        axes = tuple(np.asarray(summary["axes"][c], dtype=float) for c in AXIS_COLUMNS)
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{path}: 'axes' must map {', '.join(AXIS_COLUMNS)} to numbers") from None
    columns = _read_rows(folder / EVALUATIONS_FILE)
    grid_rows = int(np.sum(columns["phase"] == GRID))
    if grid_rows != math.prod(len(a) for a in axes):
        raise ValueError(f"{folder / EVALUATIONS_FILE}: {grid_rows} grid rows for a "
                         f"{'x'.join(str(len(a)) for a in axes)} grid")
    return Landscape(path=folder, summary=summary, axes=axes, columns=columns)
