"""The evaluation record: one flat row per evaluated gait, its columns derived once.

``EVALUATION_COLUMNS`` follows from the dataclasses (``GaitParams``, ``Metrics``,
``RewardResult``) and the headline order below; ``evaluation_record`` builds a row with exactly
those keys (an unknown or missing key is an error), and results files, tables and the CLI all
read these names.

The gait columns are the named parameter vector of the gait family walked
(``GaitFamily.named_parameters``).  A tripod record is exactly the record of before (the
columns above, which every committed results file holds); a record of another family adds
``gait_family`` and any parameter the family declares beyond L, H, f (``record_columns``).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Protocol

from tgpso.gait.families import GAIT_PARAMETERS, TRIPOD, GaitFamily
from tgpso.gait.params import GaitParams
from tgpso.metrics.summary import Metrics
from tgpso.reward import RewardResult

__all__ = ["EVALUATION_COLUMNS", "FAMILY_COLUMN", "HEADLINE_METRICS", "Scored",
           "evaluation_record", "record_columns"]

_GAIT = tuple(p.name for p in GAIT_PARAMETERS)
FAMILY_COLUMN = "gait_family"
"""The family's name, in the records of families other than the tripod."""
HEADLINE_METRICS = ("speed_mps", "com_z_std_m", "cot", "sinkage_m")
"""Metrics that lead every row (NaN when the evaluation failed before measuring)."""
_DERIVED = ("slip_ratio",)
"""Of the gait and its metrics: slip_ratio = 1 - v / (L f) (NaN for L f = 0 or no metrics)."""
_HEADLINE_TERMS = ("speed_score", "stability_score", "efficiency_score", "reward", "fitness",
                   "failed", "reason", "violations")
_RENAMED = {"failure_reason": "reason"}
_HEADLINE = ("terrain", "detected_terrain", *_GAIT, *HEADLINE_METRICS, *_DERIVED,
             *_HEADLINE_TERMS, "window_start_s", "window_stop_s")
_METRICS = tuple(f.name for f in dataclasses.fields(Metrics) if f.name not in _HEADLINE)
_WEIGHTS = ("lambda_speed", "lambda_stability", "lambda_efficiency")
_TERMS = (*(f.name for f in dataclasses.fields(RewardResult)
            if _RENAMED.get(f.name, f.name) not in _HEADLINE and f.name != "weights"),
          *_WEIGHTS)
EVALUATION_COLUMNS: tuple[str, ...] = _HEADLINE + _METRICS + _TERMS
"""Columns of one (tripod) evaluation record in file order."""


def record_columns(family: GaitFamily = TRIPOD) -> tuple[str, ...]:
    """Columns of an evaluation record of ``family``: ``EVALUATION_COLUMNS`` for the tripod;
    otherwise ``gait_family`` and the family's parameters in place of the gait columns."""
    if family == TRIPOD:
        return EVALUATION_COLUMNS
    k = _HEADLINE.index(_GAIT[0])
    return (*_HEADLINE[:k], FAMILY_COLUMN, *family.parameter_names,
            *_HEADLINE[k + len(_GAIT):], *_METRICS, *_TERMS)


class Scored(Protocol):
    """What a record is made of (``tgpso.tasks.gait_task.Evaluation``)."""

    @property
    def gait(self) -> GaitParams: ...

    @property
    def terrain(self) -> str: ...

    @property
    def detected_terrain(self) -> str | None: ...

    @property
    def metrics(self) -> Metrics | None: ...

    @property
    def reward(self) -> RewardResult: ...

    @property
    def window_s(self) -> tuple[float, float]: ...

    @property
    def slip_ratio(self) -> float: ...

    @property
    def family(self) -> GaitFamily: ...


def evaluation_record(evaluation: Scored) -> dict[str, Any]:
    """The flat record of one evaluation, keys in ``EVALUATION_COLUMNS`` order.

    A failed evaluation that never measured has NaN headline metrics and None for the rest.
    """
    family = evaluation.family
    columns = record_columns(family)
    m = evaluation.metrics
    metrics: dict[str, Any] = (m.to_dict() if m is not None else
                               {k: (math.nan if k in HEADLINE_METRICS else None)
                                for k in (*HEADLINE_METRICS, *_METRICS)})
    terms = {_RENAMED.get(k, k): v for k, v in evaluation.reward.to_dict().items()}
    record = {
        "terrain": evaluation.terrain,
        "detected_terrain": evaluation.detected_terrain,
        **family.named_parameters(evaluation.gait),
        "slip_ratio": evaluation.slip_ratio,
        "window_start_s": evaluation.window_s[0],
        "window_stop_s": evaluation.window_s[1],
        **metrics,
        **terms,
    }
    if family != TRIPOD:
        record[FAMILY_COLUMN] = family.name
    if set(record) != set(columns):
        extra = sorted(set(record) - set(columns))
        missing = sorted(set(columns) - set(record))
        raise ValueError(f"evaluation record: unknown keys {extra}, missing {missing}")
    return {c: record[c] for c in columns}
