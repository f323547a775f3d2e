"""The report's Notes, computed from the results folder (compare.json, cross_terrain.csv) only,
so ``tgpso report`` rewrites them exactly as ``tgpso reproduce`` first wrote them.

- ``protocol_note``: seeds, budget and the evaluation protocol, from compare.json;
- ``cross_terrain_notes``: each terrain's optimum evaluated on every terrain, from
  cross_terrain.csv (written by ``tgpso reproduce``; absent for plain comparisons).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.results.files import read_csv

__all__ = ["CROSS_TERRAIN_FILE", "cross_terrain_notes", "protocol_note", "results_notes"]

CROSS_TERRAIN_FILE = "cross_terrain.csv"
_COMPARED = ("speed_mps", "com_z_std_m", "cot", "support_margin")


def _get(meta: Mapping[str, Any], *keys: str) -> Any:
    value: Any = meta
    for key in keys:
        value = value.get(key) if isinstance(value, Mapping) else None
    return value


def _walk_s(protocol: Mapping[str, Any], frequency_hz: float) -> float:
    cycles = max(protocol["min_window_cycles"],
                 math.ceil(protocol["min_window_s"] * frequency_hz - 1e-9))
    return (protocol["ramp_cycles"] + cycles) / frequency_hz + protocol.get("tail_s", 0.0)


def protocol_note(meta: Mapping[str, Any]) -> str:
    """The run protocol as recorded in compare.json."""
    seeds, budget = len(meta.get("seeds", [])), meta.get("budget")
    iters = meta.get("iterations_by_algorithm") or {}
    uneven = ", ".join(f"{a} {n}" for a, n in iters.items() if n != meta.get("iterations"))
    text = (f"**Protocol.** {seeds} seeds per method and terrain; {meta.get('particles')} "
            f"particles x {meta.get('iterations')} iterations = {budget} evaluations per run "
            "for every searching method (equal evaluation budgets"
            + (f"; iterations differ where a method spends more evaluations per iteration: "
               f"{uneven}" if uneven else "") + ").")
    protocol = _get(meta, "evaluator", "protocol") or {}
    timestep = _get(meta, "evaluator", "physics", "timestep_s")
    if protocol.get("version") == 2 and {"min_window_s", "settle_s"} <= set(protocol):
        text += (f" Evaluation protocol 2: after {protocol['settle_s']:g} s of standing each "
                 f"gait walks {protocol['ramp_cycles']} ramp-in cycle, then whole measured "
                 f"cycles lasting at least {protocol['min_window_s']:g} s and "
                 f"{protocol['min_window_cycles']} cycles and {protocol['tail_s']:g} s more "
                 "(stance at the window's end is read from what follows; a 2 Hz gait walks "
                 f"{_walk_s(protocol, 2.0):g} s, a 0.5 Hz gait {_walk_s(protocol, 0.5):g} s).")
    elif {"walk_s", "settle_s", "ramp_cycles"} <= set(protocol):
        text += (f" Each evaluation walks {protocol['walk_s']:g} s after "
                 f"{protocol['settle_s']:g} s of standing; the first "
                 f"{protocol['ramp_cycles']} cycle ramps in and the metrics use the whole "
                 "cycles after it.")
    if isinstance(timestep, (int, float)):
        text += f" MuJoCo at dt = {timestep * 1e3:g} ms."
    grounds = [f"{t.get('name')} {t['stiffness_n_per_m']:.3g}"
               for t in meta.get("terrain_params", []) if isinstance(t, Mapping)
               and isinstance(t.get("stiffness_n_per_m"), (int, float))]
    if grounds:
        text += " Ground stiffness kp (N/m): " + ", ".join(grounds) + "."
    return text


def _read_cross(path: Path) -> list[dict[str, Any]]:
    header, *body = read_csv(path) or [[]]
    rows = [dict(zip(header, row, strict=False)) for row in body]
    out = []
    for row in rows:
        parsed: dict[str, Any] = dict(row)
        for key in (*_COMPARED, "sinkage_m", "reward_true_weights"):
            try:
                parsed[key] = float(row[key]) if row.get(key) not in (None, "") else np.nan
            except ValueError:
                raise ValueError(f"{path}: column {key!r} holds a non-number") from None
        out.append(parsed)
    return out


_BARELY = 0.10
"""Below this (max-min)/mean spread of every compared metric the grounds 'barely differ'."""


def _ground_note(by: Mapping[tuple[str, str], Mapping[str, Any]],
                 terrains: Sequence[str]) -> list[str]:
    fixed = [by[("fixed", t)] for t in terrains if ("fixed", t) in by]
    spreads = []
    for key in _COMPARED:
        values = np.array([r[key] for r in fixed], dtype=float)
        if values.size > 1 and np.all(np.isfinite(values)) and np.mean(np.abs(values)) > 0:
            spreads.append((key, float(np.ptp(values) / np.mean(np.abs(values)))))
    if not spreads:
        return []
    text = ", ".join(f"{k} {v:.1%}" for k, v in spreads)
    sink = ", ".join(f"{r['evaluated_on']} {r['sinkage_m'] * 1e3:.3f} mm" for r in fixed)
    if max(v for _, v in spreads) < _BARELY:
        verdict = ("With the Table 1 contact parameters the grounds are nearly rigid, so the "
                   "terrain enters the reward mainly through its weights.")
    else:
        verdict = ("The grounds change how the robot walks at this gait (a spread of "
                   f"{_BARELY:.0%} or more), not only the weights its reward is scored with.")
    return ["**Same gait, different ground (SPEC section 8).** The fixed gait's metrics differ "
            f"across {', '.join(terrains)} by (max-min)/mean: {text}; its stance sinkage is "
            f"{sink}. {verdict}"]


def cross_terrain_notes(path: Path) -> list[str]:
    """Paragraphs from cross_terrain.csv (empty when the file is absent)."""
    if not path.is_file():
        return []
    rows = _read_cross(path)
    by = {(r["optimum_of"], r["evaluated_on"]): r for r in rows}
    terrains = sorted({r["evaluated_on"] for r in rows})
    notes = _ground_note(by, terrains)
    losses = []
    for t in terrains:
        own = by.get((t, t))
        for s in terrains:
            other = by.get((s, t))
            if s != t and own and other and own["reward_true_weights"] > 0:
                ratio = other["reward_true_weights"] / own["reward_true_weights"]
                losses.append(f"the {s} optimum scores {ratio:.1%} of the {t} optimum on {t}")
    if losses:
        notes.append("**Optima carried across terrains** (reward with the evaluated terrain's "
                     "own weights): " + "; ".join(losses) + ".")
    return notes


def results_notes(results_dir: Path, meta: Mapping[str, Any]) -> list[str]:
    """Every computed note of a results folder: the protocol, then the cross-terrain check."""
    return [protocol_note(meta), *cross_terrain_notes(Path(results_dir) / CROSS_TERRAIN_FILE)]
