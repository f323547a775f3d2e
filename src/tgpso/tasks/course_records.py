"""Records of a course walk: columns derived once from the dataclasses, captions for video.

``course_record(result)`` is the JSON-ready dict of a walk (what ``tgpso course --json``
prints and ``tgpso.analysis.figures.course`` plots): the headline keys ``COURSE_HEADLINE``,
the course, the controller's own description (``describe()``), ``segments``
(``SEGMENT_COLUMNS``), ``cycles`` (``CYCLE_COLUMNS``) and ``landings`` (``LANDING_COLUMNS``),
each row built from its dataclass with exactly those keys.
``captions(result, fps)`` gives one ``Caption`` per video frame (time, detected class, gait).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from tgpso.tasks.course import CourseResult, CycleResult, LandingResult, SegmentResult

__all__ = ["COMPARISON_COLUMNS", "COURSE_HEADLINE", "CYCLE_COLUMNS", "LANDING_COLUMNS",
           "SEGMENT_COLUMNS", "Caption", "captions", "comparison_row", "course_record",
           "gaits_source"]

SEGMENT_COLUMNS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(SegmentResult))
CYCLE_COLUMNS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(CycleResult))
LANDING_COLUMNS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(LandingResult))
COURSE_HEADLINE: tuple[str, ...] = (
    "strategy", "time_s", "distance_m", "cot", "fell", "finished", "failure",
    "classification_accuracy", "mean_reward", "wall_s")
"""Scalar fields of ``CourseResult`` that lead the record, in order."""
COMPARISON_COLUMNS: tuple[str, ...] = (
    "strategy", "gaits", "finished", "fell", "time_s", "distance_m", "cot", "mean_reward",
    "classification_accuracy")


def _row(obj: object, columns: tuple[str, ...]) -> dict[str, Any]:
    row = dataclasses.asdict(obj)  # type: ignore[call-overload]
    if tuple(row) != columns:
        raise ValueError(f"course record: {type(obj).__name__} has keys {tuple(row)}, "
                         f"expected {columns}")
    return row


_OWN_KEYS = frozenset({*COURSE_HEADLINE, "course", "segments", "cycles", "landings",
                       "comparison", "versions", "seed"})
"""Keys of the record that are the task's: a controller's description may not take them."""


def course_record(result: CourseResult) -> dict[str, Any]:
    """The whole walk as a JSON-ready dict (NaN stays float; the CLI writes it as null): the
    headline, the course, the controller's description (the built-in ones: sensing,
    thresholds, debouncing, gait table), then the rows."""
    head = {k: getattr(result, k) for k in COURSE_HEADLINE}
    taken = sorted(_OWN_KEYS & set(result.description))
    if taken:
        raise ValueError(f"course record: the controller's describe() uses the record's own "
                         f"key {', '.join(taken)}")
    return {
        **head,
        "course": result.course.as_dict(),
        **result.description,
        "segments": [_row(s, SEGMENT_COLUMNS) for s in result.segments],
        "cycles": [_row(c, CYCLE_COLUMNS) for c in result.cycles],
        "landings": [_row(ln, LANDING_COLUMNS) for ln in result.landings],
    }


def gaits_source(result: CourseResult) -> str:
    """What a walk's gaits were: its gait table's source, or else its controller's name."""
    table = result.description.get("gait_table")
    if isinstance(table, dict) and isinstance(table.get("source"), str):
        return table["source"]
    for key in ("gait_schedule", "controller"):
        found = result.description.get(key)
        if isinstance(found, dict) and isinstance(found.get("source"), str):
            return found["source"]
        if isinstance(found, str):
            return found
    return result.strategy


def comparison_row(result: CourseResult) -> dict[str, Any]:
    """One line of the strategy comparison table."""
    return {"strategy": result.strategy, "gaits": gaits_source(result),
            "finished": result.finished, "fell": result.fell, "time_s": result.time_s,
            "distance_m": result.distance_m, "cot": result.cot,
            "mean_reward": result.mean_reward,
            "classification_accuracy": result.classification_accuracy}


@dataclass(frozen=True)
class Caption:
    """What one video frame shows under the walk."""

    time_s: float
    terrain: str
    """The patch under the robot (truth)."""
    detected: str | None
    step_length_m: float
    step_height_m: float
    step_frequency_hz: float

    @property
    def text(self) -> str:
        return (f"t {self.time_s:5.1f} s | ground {self.terrain} | detected "
                f"{self.detected or '-'} | gait L {self.step_length_m:.2f} m "
                f"H {self.step_height_m:.3f} m f {self.step_frequency_hz:.2f} Hz")


def captions(result: CourseResult, fps: float, dt_s: float) -> tuple[Caption, ...]:
    """One caption per frame at ``fps`` over the walk (physics step ``dt_s``, s)."""
    if not fps > 0:
        raise ValueError("captions: fps must be positive")
    if not result.cycles:
        return ()
    end_s = result.cycles[-1].stop_s
    starts = np.array([c.start_s for c in result.cycles])
    names = [g.name for g, _ in result.course.segments]
    out = []
    for k in range(math.floor(end_s * fps)):
        t = k / fps
        c = result.cycles[max(0, int(np.searchsorted(starts, t + 0.5 * dt_s, "right")) - 1)]
        out.append(Caption(t, names[c.patch], c.detected, c.step_length_m, c.step_height_m,
                           c.step_frequency_hz))
    return tuple(out)
