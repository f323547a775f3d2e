"""How far each method's runs end from the reference optimum of a landscape (``gap.csv``).

A results folder may hold ``landscape/<terrain>/landscape.json`` (written by
``tgpso landscape --out RESULTS/landscape/<terrain>``); its ``best`` is the terrain's reference
optimum (the best of a full grid and a local polish).  Per terrain and method:
gap = reference reward - each run's best reward (positive: below the optimum; a run can beat
the reference, a negative gap), its median and inter-quartile range over seeds, and the share
of seeds within ``GAP_TOLERANCE`` of it (gap <= 0.005 x the reference reward).

Only landscape.json is read (it is small and committed with the results).  Its configuration
is compared with compare.json's (evaluator settings, ground parameters): every setting that
differs is listed (``settings_differ``, and a caution in the report), since the optimum of
other settings is another problem's; results folders written by older versions differ at
least in renamed keys.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.analysis.landscape_load import read_summary
from tgpso.analysis.load import Comparison
from tgpso.results.layout import LANDSCAPE_DIR, CompareFolder

__all__ = ["GAP_COLUMNS", "GAP_FILE", "GAP_TOLERANCE", "LANDSCAPE_DIR", "Reference",
           "gap_rows", "read_references"]

GAP_FILE = "gap.csv"
GAP_TOLERANCE = 0.005
"""A run is 'at the optimum' when its gap is at most this fraction of the reference reward."""
GAP_COLUMNS = ("terrain", "algorithm", "reference_reward", "reference_step_length_m",
               "reference_step_height_m", "reference_step_frequency_hz", "n_seeds",
               "gap_median", "gap_q1", "gap_q3", "gap_iqr", "gap_min", "gap_max",
               "relative_gap_median", "within_tolerance", "share_within", "settings_differ")
"""gap.csv: gaps in reward units; within_tolerance = seeds with gap <= 0.005 x reference;
settings_differ = ';'-joined settings in which the landscape's configuration differs from
compare.json's (blank: none)."""


@dataclass(frozen=True)
class Reference:
    """A terrain's reference optimum: its reward and gait (L m, H m, f Hz)."""

    terrain: str
    reward: float
    gait: tuple[float, float, float]
    settings_differ: tuple[str, ...] = ()
    """Dotted names of the settings in which the landscape differs from the comparison."""


def _normal(value: Any) -> Any:
    return json.loads(json.dumps(value, sort_keys=True))


def _differ(a: Any, b: Any, prefix: str) -> list[str]:
    """Dotted names of the leaves in which two JSON values differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        return [name for key in sorted(set(a) | set(b))
                for name in _differ(a.get(key), b.get(key), f"{prefix}.{key}")]
    return [] if a == b else [prefix]


def _settings_differ(config: Mapping[str, Any], meta: Mapping[str, Any],
                     terrain_index: int) -> tuple[str, ...]:
    names = []
    if "evaluator" in meta:
        names += _differ(_normal(config.get("evaluator")), _normal(meta["evaluator"]),
                         "evaluator")
    params = meta.get("terrain_params")
    if isinstance(params, list) and terrain_index < len(params):
        names += _differ(_normal(config.get("terrain")), _normal(params[terrain_index]),
                         "terrain")
    return tuple(names)


def read_references(results_dir: Path, comparison: Comparison) -> dict[str, Reference]:
    """The reference optimum of every terrain of ``comparison`` that has a landscape folder."""
    out: dict[str, Reference] = {}
    for number, terrain in enumerate(comparison.terrains):
        folder = CompareFolder(Path(results_dir)).landscape(terrain)
        if not folder.summary.is_file():
            continue
        summary = read_summary(folder.root)
        path = folder.summary
        if summary.get("terrain") != terrain:
            raise ValueError(f"{path}: a landscape of {summary.get('terrain')!r}, filed under "
                             f"{terrain!r}")
        best = summary["best"]
        out[terrain] = Reference(terrain, float(best["reward"]),
                                 (float(best["step_length_m"]), float(best["step_height_m"]),
                                  float(best["step_frequency_hz"])),
                                 _settings_differ(summary.get("config") or {}, comparison.meta,
                                                  number))
    return out


def gap_rows(comparison: Comparison, references: Mapping[str, Reference],
             tolerance: float = GAP_TOLERANCE) -> list[dict[str, object]]:
    """One row per terrain with a reference and method, in compare.json order."""
    rows: list[dict[str, object]] = []
    for terrain in comparison.terrains:
        ref = references.get(terrain)
        if ref is None:
            continue
        for algorithm in comparison.algorithms:
            runs = comparison.group(terrain, algorithm)
            gaps = ref.reward - np.asarray([run.best_reward for run in runs], dtype=float)
            q1, median, q3 = (float(q) for q in np.percentile(gaps, [25.0, 50.0, 75.0]))
            within = int(np.sum(gaps <= tolerance * ref.reward))
            rows.append({
                "terrain": terrain, "algorithm": algorithm, "reference_reward": ref.reward,
                "reference_step_length_m": ref.gait[0], "reference_step_height_m": ref.gait[1],
                "reference_step_frequency_hz": ref.gait[2], "n_seeds": len(runs),
                "gap_median": median, "gap_q1": q1, "gap_q3": q3, "gap_iqr": q3 - q1,
                "gap_min": float(gaps.min()), "gap_max": float(gaps.max()),
                "relative_gap_median": median / ref.reward if ref.reward > 0 else None,
                "within_tolerance": within, "share_within": within / len(runs),
                "settings_differ": ";".join(ref.settings_differ)})
    return rows
