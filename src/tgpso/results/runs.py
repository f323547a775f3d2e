"""Finished optimisation runs read back: where a folder keeps them and what each says of itself.

``finished_runs`` finds the run folders of an optimize folder (itself), a compare or reproduce
folder (``runs/<terrain>/<algorithm>/seed<k>/``) or a folder of run folders (a course's gait
runs); ``read_run`` reads one: result.json's best evaluation and config.json's configuration.
Numbers stay as JSON gave them; what they mean (a gait, a ground) is the caller's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tgpso.results.files import read_json_object
from tgpso.results.layout import CompareFolder, CourseFolder, RunFolder

__all__ = ["TRIPOD_ONLY", "RunSummary", "finished_runs", "read_run", "recorded_families"]

TRIPOD_ONLY: tuple[str, ...] = ("tripod",)
"""What a run made before gait families were a decision searched: the tripod."""


def recorded_families(config: Mapping[str, Any]) -> tuple[str, ...]:
    """The gait families a run configuration (config.json's ``config``) records it searched:
    its ``gait_families``, the tripod when it records none (results made before); ValueError
    (one line) when the entry is not a list of names.  Whether a name is a family this code
    knows is the caller's to check (``experiments.family_search.check_known``)."""
    raw = config.get("gait_families")
    if raw is None:
        return TRIPOD_ONLY
    if not isinstance(raw, list) or not raw or not all(isinstance(n, str) for n in raw):
        raise ValueError(f"gait_families must be a non-empty list of names, got {raw!r}")
    return tuple(raw)


@dataclass(frozen=True)
class RunSummary:
    """One finished run as its folder recorded it."""

    folder: RunFolder
    terrain: str
    """The terrain's name ("" when not recorded)."""
    algorithm: str
    """The method ("" when not recorded)."""
    seed: int | None
    best: Mapping[str, Any]
    """result.json's best evaluation (gait L m / H m / f Hz, metrics, scores, reward, ...)."""
    config: Mapping[str, Any]
    """config.json's ``config``: the run's configuration ({} when absent)."""

    @property
    def reward(self) -> float | None:
        """The best evaluation's reward (None when it is not a finite number)."""
        value = self.best.get("reward")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return None
        return float(value) if math.isfinite(value) else None

    @property
    def terrain_params(self) -> Mapping[str, Any] | None:
        """The terrain's recorded parameters (``GroundModel.as_dict``), None if not recorded."""
        terrain = self.config.get("terrain")
        return terrain if isinstance(terrain, dict) else None

    @property
    def terrain_class(self) -> str | None:
        """The recorded terrain's class (rock, sand, clay), None if not recorded."""
        cls = (self.terrain_params or {}).get("terrain_class")
        return cls if isinstance(cls, str) else None

    @property
    def gait_families(self) -> tuple[str, ...]:
        """The families the run searched (the tripod for a run that records none)."""
        return recorded_families(self.config)

    @property
    def gait_family(self) -> str:
        """The family of the best evaluation (the tripod when its record names none)."""
        value = self.best.get("gait_family")
        return value if isinstance(value, str) and value else TRIPOD_ONLY[0]

    @property
    def evaluator(self) -> object | None:
        """The evaluator settings the run recorded (``EvaluatorSettings.to_dict``), if any."""
        return self.config.get("evaluator")


def read_run(folder: Path | RunFolder) -> RunSummary:
    """result.json and config.json of a finished run folder; ValueError (one line, naming the
    file) when either is missing or unreadable or the result has no best evaluation."""
    run = folder if isinstance(folder, RunFolder) else RunFolder(Path(folder))
    result = read_json_object(run.result)
    header = read_json_object(run.config)
    best = result.get("best")
    if not isinstance(best, dict):
        raise ValueError(f"{run.result}: no 'best' evaluation")
    raw = header.get("config")
    config: dict[str, Any] = raw if isinstance(raw, dict) else {}
    recorded = config.get("terrain")
    name = result.get("terrain") or header.get("terrain") or (
        recorded.get("name") if isinstance(recorded, dict) else None)
    seed = result.get("seed", header.get("seed"))
    return RunSummary(run, str(name or ""), str(result.get("algorithm") or ""),
                      seed if isinstance(seed, int) and not isinstance(seed, bool) else None,
                      best, config)


def finished_runs(folder: Path) -> list[RunFolder]:
    """The finished run folders in ``folder``: itself if it is a run folder, the runs of a
    compare or reproduce folder, else every run folder directly inside it; path order."""
    root = Path(folder)
    if RunFolder(root).finished:
        return [RunFolder(root)]
    compare = CompareFolder(root)
    if compare.runs.is_dir():
        return compare.finished_runs()
    return CourseFolder(root).finished_runs()
