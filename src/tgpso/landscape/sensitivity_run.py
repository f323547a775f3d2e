"""`tgpso sensitivity`'s work: the nominal optimum of a soil (a landscape folder's ``best``, or
a given gait) evaluated and re-optimised under each variant of ``tgpso.landscape.sensitivity``.

Per distinct configuration (a variant equal to the nominal, e.g. a range end at the nominal
value, is computed once): one ``Evaluator`` on that soil and robot evaluates the nominal gait,
then ``polish.polish_from`` runs a bounded Nelder-Mead from it with an exact budget
of ``budget`` simulations (its initial simplex: the gait and one step of ``steps`` along each
axis, inward at a bound; a landscape's own grid spacing, or the default grid's).  So each
configuration costs at most 1 + ``budget`` simulations.

The configurations run one per task, in this process (1 worker) or on a spawned process pool;
every evaluation is deterministic and a task depends on nothing but its configuration, so the
results (and ``sensitivity.json``) do not depend on the number of workers.  A failed
evaluation is a failed record (reward 0, as everywhere); a configuration whose evaluator
cannot be built, or whose worker dies, is recorded with its ``error`` and left out of the band.
"""

from __future__ import annotations

import dataclasses
import json
import math
import multiprocessing
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.analysis.landscape_load import read_summary
from tgpso.analysis.sensitivity_band import SENSITIVITY_FILE
from tgpso.gait.params import BOUNDS, GaitParams
from tgpso.ground import BekkerWong
from tgpso.landscape.config import DEFAULT_GRID
from tgpso.landscape.polish import Gait, Index, polish_from
from tgpso.landscape.sensitivity import (
    NOMINAL,
    PARAMETERS,
    Variant,
    band,
    make_variants,
    markdown_table,
    plausible_ranges,
)
from tgpso.results.files import as_recorded, read_json, write_atomic, write_json
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry
from tgpso.tasks import EvaluatorSettings

__all__ = [
    "DEFAULT_BUDGET",
    "DEFAULT_STEPS",
    "FORMAT",
    "SENSITIVITY_FILE",
    "NominalOptimum",
    "SensitivityConfig",
    "finish_summary",
    "nominal_from_landscape",
    "run_configuration",
    "run_sensitivity",
    "simplex_axes",
    "write_sensitivity",
]

FORMAT = 1
README_FILE = "README.md"
DEFAULT_BUDGET = 40
"""Simulations each variant's polish may spend (beside the nominal gait's one)."""
DEFAULT_STEPS: Gait = tuple(  # type: ignore[assignment]
    (hi - lo) / (n - 1) for (lo, hi), n in zip(BOUNDS, DEFAULT_GRID, strict=True))
"""The initial simplex's edge along L, H, f: the default landscape grid's spacing (2 cm,
2 cm, 0.1 Hz)."""
Record = dict[str, Any]
ProgressFn = Callable[[int, int], None]


@dataclass(frozen=True)
class SensitivityConfig:
    """One sensitivity: the soil, the nominal gait, the settings and the polish budget."""

    terrain: BekkerWong
    gait: Gait
    evaluator: EvaluatorSettings = field(default_factory=EvaluatorSettings)
    budget: int = DEFAULT_BUDGET
    parameters: tuple[str, ...] = PARAMETERS
    steps: Gait = DEFAULT_STEPS
    robot: RobotGeometry = DEFAULT_ROBOT

    def __post_init__(self) -> None:
        if not isinstance(self.terrain, BekkerWong):
            raise ValueError(f"sensitivity: {self.terrain.name} is not a deformable soil")
        GaitParams.from_tuple(self.gait)  # inside the search box (ValueError otherwise)
        if isinstance(self.budget, bool) or not isinstance(self.budget, int) or self.budget < 0:
            raise ValueError(f"--budget must be a whole number >= 0, got {self.budget}")
        if not self.parameters or any(p not in PARAMETERS for p in self.parameters):
            raise ValueError(f"sensitivity: parameters must be a subset of {PARAMETERS}")
        if len(self.steps) != 3 or not all(math.isfinite(s) and s > 0 for s in self.steps):
            raise ValueError(f"sensitivity: simplex steps must be 3 positive numbers, got "
                             f"{self.steps}")


@dataclass(frozen=True)
class NominalOptimum:
    """Where a sensitivity starts: the gait, its simplex steps, and what its source said."""

    gait: Gait
    steps: Gait
    source: dict[str, Any]
    notes: tuple[str, ...] = ()


# ---- the nominal optimum of a landscape folder ----------------------------------------------
_CHOSEN: tuple[tuple[str, ...], ...] = (
    ("physics", "timestep_s"), ("protocol", "walk_s"), ("thresholds",), ("weights_from",),
    ("swing_profile",), ("metrics", "sinkage_reference"))
"""The evaluator settings a command line chooses: a landscape made with others is refused."""


def _at(tree: Any, path: Sequence[str]) -> Any:
    for key in path:
        if not isinstance(tree, Mapping) or key not in tree:
            return _MISSING
        tree = tree[key]
    return tree


_MISSING = object()


def _source(thresholds: Any) -> str:
    """Which thresholds a record stands for: its source's first word (soil, calibrated, ...)."""
    text = thresholds.get("source") if isinstance(thresholds, Mapping) else None
    return str(text).split(":")[0].split()[0] if isinstance(text, str) and text.strip() else "?"


def _plain(obj: Any) -> Any:
    return as_recorded(obj)


def nominal_from_landscape(folder: Path, terrain: BekkerWong,
                           settings: EvaluatorSettings) -> NominalOptimum:
    """The reference optimum of a finished landscape folder of ``terrain``, made with the
    same chosen settings (ValueError, one line, otherwise); notes where the soil's record or
    the versions differ from the landscape's."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"--landscape: {folder} is not a folder")
    try:
        summary = read_summary(folder)
        best, axes = summary["best"], summary["axes"]
        gait: Gait = (float(best["step_length_m"]), float(best["step_height_m"]),
                      float(best["step_frequency_hz"]))
        steps = tuple(float(axes[c][1]) - float(axes[c][0]) for c in
                      ("step_length_m", "step_height_m", "step_frequency_hz"))
    except (KeyError, IndexError, TypeError, ValueError) as exc:
        text = str(exc) if isinstance(exc, ValueError) else f"{type(exc).__name__} {exc}"
        raise ValueError(f"--landscape: {folder} is not a readable landscape folder ({text})"
                         ) from None
    if summary.get("terrain") != terrain.name:
        raise ValueError(f"--landscape: {folder} is a landscape of {summary.get('terrain')}, "
                         f"not of {terrain.name}")
    stored = summary.get("config")
    config: Mapping[str, Any] = stored if isinstance(stored, Mapping) else {}
    made, ours = config.get("evaluator", {}), _plain(dataclasses.asdict(settings))
    notes = []
    for path in _CHOSEN:
        theirs, mine = _at(made, path), _at(ours, path)
        if theirs is _MISSING or theirs == mine:
            continue
        if path == ("thresholds",):  # the same choice (its source's first word) may have
            theirs, mine = _source(theirs), _source(mine)  # been recalibrated since
            if theirs == mine:
                notes.append(f"the {theirs} thresholds changed since the landscape was made "
                             f"({_at(made, ('thresholds', 'source'))} -> "
                             f"{_at(ours, ('thresholds', 'source'))})")
                continue
        raise ValueError(f"--landscape: {folder} was made with {'.'.join(path)} "
                         f"{json.dumps(theirs)}, this run has {json.dumps(mine)}; pass the "
                         "landscape's simulation options (or --gait)")
    recorded_soil = config.get("terrain")
    recorded = recorded_soil if isinstance(recorded_soil, Mapping) else {}
    today = _plain(terrain.as_dict())
    keys = sorted(k for k in set(recorded) | set(today)
                  if k != "note" and recorded.get(k) != today.get(k)) if recorded else []
    if keys:
        notes.append(f"the soil's record differs from the landscape's in {', '.join(keys)}: "
                     "the nominal here is today's soil")
    versions: dict[str, Any] = {}
    if (folder / "config.json").is_file():
        try:
            versions = dict(read_json(folder / "config.json").get("versions") or {})
        except (OSError, ValueError, AttributeError):
            versions = {}
    source = {"landscape": str(folder), "recorded_reward": best.get("reward"),
              "recorded_cot": best.get("cot"), "recorded_phase": best.get("phase"),
              "landscape_versions": versions}
    return NominalOptimum(gait, steps, source, tuple(notes))  # type: ignore[arg-type]


# ---- one configuration ------------------------------------------------------------------------
def simplex_axes(gait: Gait, steps: Gait) -> tuple[list[np.ndarray], Index]:
    """Two-point axes and the gait's place on them, so that ``polish_from``'s initial simplex
    is the gait and one step along each axis (upward, downward at the box's upper edge)."""
    axes: list[np.ndarray] = []
    index: list[int] = []
    for x, step, (lo, hi) in zip(gait, steps, BOUNDS, strict=True):
        if x + step <= hi:
            axes.append(np.array([x, x + step]))
            index.append(0)
        else:
            axes.append(np.array([max(x - step, lo), x]))
            index.append(1)
    return axes, tuple(index)


def _gait_of(record: Mapping[str, Any]) -> list[float]:
    return [record["step_length_m"], record["step_height_m"], record["step_frequency_hz"]]


def run_configuration(soil: BekkerWong, robot: RobotGeometry, settings: EvaluatorSettings,
                      gait: Gait, budget: int, steps: Gait) -> dict[str, Any]:
    """The nominal gait and a polish from it on one soil and robot (module level: it runs in
    worker processes).  Never raises: a failure is returned as ``error``."""
    from tgpso.tasks import Evaluator
    from tgpso.tasks.gait_task import score

    records: dict[Gait, Record] = {}
    trail: list[dict[str, Any]] = []
    try:
        with Evaluator(soil, settings, robot, nthread=1) as ev:
            def evaluate(g: Gait) -> float:
                params = GaitParams.from_tuple(g)
                try:
                    record = ev.evaluate_one(params).to_dict()
                except Exception as exc:  # a bug in one evaluation fails it, not the run
                    record = score(params, soil, None, f"{type(exc).__name__}: {exc}",
                                   settings, robot).to_dict()
                records[g] = record
                trail.append({"gait": list(g), "reward": record["reward"],
                              "failed": bool(record["failed"])})
                return float(record["reward"])

            known = {gait: evaluate(gait)}
            axes, index = simplex_axes(gait, steps)
            result = polish_from(0, index, axes, np.zeros((2, 2, 2)), known, budget,
                                 lambda g, _start: evaluate(g))
    except Exception as exc:
        return {"error": f"{type(exc).__name__}: {exc}", "evaluations": len(trail),
                "trail": trail}
    polish = result.to_dict()
    del polish["start"], polish["start_index"]
    return {"error": None, "evaluations": len(trail), "polish": polish, "trail": trail,
            "nominal_gait": {"gait": list(gait), **records[gait]},
            "reoptimised": {"gait": list(result.best_gait), **records[result.best_gait]}}


Task = tuple[BekkerWong, RobotGeometry, EvaluatorSettings, Gait, int, Gait]


def _run_tasks(tasks: Sequence[Task], workers: int, pool: bool,
               report: Callable[[int, dict[str, Any]], None]) -> list[dict[str, Any]]:
    results: list[dict[str, Any] | None] = [None] * len(tasks)
    if not pool:
        for i, task in enumerate(tasks):
            results[i] = run_configuration(*task)
            report(i, results[i])  # type: ignore[arg-type]
        return results  # type: ignore[return-value]
    with ProcessPoolExecutor(max_workers=max(1, min(workers, len(tasks))),
                             mp_context=multiprocessing.get_context("spawn")) as ex:
        futures: dict[Future[dict[str, Any]], int] = {
            ex.submit(run_configuration, *task): i for i, task in enumerate(tasks)}
        try:
            for fut in as_completed(futures):
                i = futures[fut]
                try:
                    results[i] = fut.result()
                except Exception as exc:  # the worker died (killed, out of memory)
                    results[i] = {"error": f"worker failed: {type(exc).__name__}: {exc}",
                                  "evaluations": 0, "trail": []}
                report(i, results[i])  # type: ignore[arg-type]
        except BaseException:
            ex.shutdown(wait=False, cancel_futures=True)
            raise
    return results  # type: ignore[return-value]


def _soil_fields(variant: Variant) -> dict[str, Any]:
    return {"shear_modulus_m": variant.soil.shear_modulus_m,
            "unloading_pa_per_m": variant.soil.unloading_pa_per_m,
            "pad_radius_m": variant.robot.leg.pad_radius_m}


def run_sensitivity(config: SensitivityConfig, *, workers: int = 1, pool: bool | None = None,
                    progress: ProgressFn | None = None) -> dict[str, Any]:
    """Evaluate and re-optimise the nominal gait under every variant; returns the summary
    (``sensitivity.json`` without ``command``, ``gait_source`` and ``notes``, which the caller
    adds).  ``pool``: run on a process pool (default: when ``workers`` > 1)."""
    from tgpso.provenance import versions

    if workers < 1:
        raise ValueError(f"--workers must be >= 1, got {workers}")
    variants = make_variants(config.terrain, config.robot, config.parameters)
    keys = list(dict.fromkeys(v.key for v in variants))
    tasks: list[Task] = [(soil, robot, config.evaluator, config.gait, config.budget,
                          config.steps) for soil, robot in keys]
    per_task = 1 + config.budget
    state = {"done": 0, "total": per_task * len(tasks)}
    if progress:
        progress(0, state["total"])

    def report(_i: int, result: dict[str, Any]) -> None:
        spent = int(result.get("evaluations", 0))
        state["done"] += spent
        state["total"] -= per_task - spent
        if progress:
            progress(state["done"], state["total"])

    results = _run_tasks(tasks, workers, workers > 1 if pool is None else pool, report)
    by_key = dict(zip(keys, results, strict=True))
    nominal_key = variants[0].key
    entries = [{"parameter": v.parameter, "end": v.end, "value": v.value,
                "same_as_nominal": v.parameter != NOMINAL and v.key == nominal_key,
                **_soil_fields(v), **by_key[v.key]} for v in variants]
    return {
        "format": FORMAT, "terrain": config.terrain.name, "soil": config.terrain.as_dict(),
        "nominal_gait": list(config.gait), "budget": config.budget,
        "parameters": list(config.parameters), "simplex_steps": list(config.steps),
        "ranges": [r.to_dict() for r in plausible_ranges(config.terrain, config.robot,
                                                         config.parameters)],
        "variants": entries, "band": band(entries),
        "configurations": len(tasks), "evaluations": sum(int(r["evaluations"]) for r in results),
        "evaluator": dataclasses.asdict(config.evaluator), "versions": versions(),
    }


def write_sensitivity(out_dir: Path, summary: Mapping[str, Any]) -> list[Path]:
    """``sensitivity.json`` and ``README.md`` (a markdown table with the command) in
    ``out_dir``; returns their paths."""
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out: {out} exists and is not a folder")
    json_path, readme = out / SENSITIVITY_FILE, out / README_FILE
    write_json(json_path, summary)
    write_atomic(readme, markdown_table(summary))
    return [json_path, readme]


def finish_summary(summary: Mapping[str, Any], nominal: NominalOptimum,
                   command: str) -> dict[str, Any]:
    """``summary`` with where its gait came from, the notes on it, and the command."""
    from tgpso.provenance import versions

    notes = list(nominal.notes)
    recorded = nominal.source.get("recorded_reward")
    first = summary["variants"][0]
    now = None if first.get("error") else first["nominal_gait"].get("reward")
    if isinstance(recorded, (int, float)) and isinstance(now, (int, float)) and now != recorded:
        then = nominal.source.get("landscape_versions") or {}
        current = versions()
        changed = [f"{k} {then[k]} -> {current[k]}" for k in
                   ("tgpso", "terrain_presets", "soil_presets", "reward_constants", "mujoco")
                   if k in then and k in current and str(then[k]) != str(current[k])]
        notes.append(f"the nominal gait's reward is {now:.4f} now, {recorded:.4f} in the "
                     f"landscape ({', '.join(changed) or 'same recorded versions'}): the band "
                     "is beside today's nominal, not the landscape's number")
    return {**summary, "gait_source": nominal.source, "notes": notes, "command": command}
