"""Tasks: what is measured and scored, above the simulator.

- ``protocol``: how long a gait walks and which part of it is measured;
- ``gait_task``: "evaluate one gait on one terrain" (window, metrics, constraints, terrain
  class, weights, reward) as a pure function of the signals; ``EvaluatorSettings``,
  ``Evaluation``;
- ``records``: the evaluation record and its columns, derived once (per gait family:
  ``record_columns``);
- ``evaluate``: ``Evaluator``, batches of gaits on one terrain through ``tgpso.sim``.
"""

from tgpso.tasks.evaluate import Evaluator
from tgpso.tasks.gait_task import Evaluation, EvaluatorSettings, score
from tgpso.tasks.protocol import Protocol
from tgpso.tasks.records import (
    EVALUATION_COLUMNS,
    HEADLINE_METRICS,
    evaluation_record,
    record_columns,
)

__all__ = [
    "EVALUATION_COLUMNS",
    "HEADLINE_METRICS",
    "Evaluation",
    "Evaluator",
    "EvaluatorSettings",
    "Protocol",
    "evaluation_record",
    "record_columns",
    "score",
]
