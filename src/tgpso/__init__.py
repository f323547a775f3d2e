"""tgpso: terrain-aware gait optimisation for a hexapod robot on MuJoCo.

The notebook API (imported lazily: ``import tgpso`` loads neither MuJoCo nor NumPy)::

    import tgpso
    r = tgpso.evaluate("sand", (0.18, 0.07, 1.0))        # an Evaluation
    r.reward.reward, r.metrics.speed_mps, r.to_dict()
    found = tgpso.optimize("rock", algorithm="tgpso", population=8, iterations=4, seed=0)
    found.best_gait, found.best_reward
    walk = tgpso.course("rock:2,dry-sand:2", MyController())  # any tgpso.control.Controller

Layers, from the bottom: ``robot``, ``signals`` (the sensor declaration), ``gait``, ``ground``,
``metrics``, ``terrain``, ``reward``, ``optim``; ``model`` (MJCF); ``sim`` (rollouts);
``tasks`` and ``control``; ``experiments``; ``analysis``; ``cli`` (docs/ARCHITECTURE.md).
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_LAZY = {
    "evaluate": "tgpso.api",
    "optimize": "tgpso.api",
    "course": "tgpso.api",
    "GaitSearch": "tgpso.api",
    "GaitParams": "tgpso.gait.params",
    "FIXED_GAIT": "tgpso.gait.params",
    "Evaluator": "tgpso.tasks.evaluate",
    "EvaluatorSettings": "tgpso.tasks.gait_task",
    "Evaluation": "tgpso.tasks.gait_task",
    "resolve_terrain": "tgpso.ground.files",
    "TERRAIN_PRESETS": "tgpso.ground.presets",
    "GroundLayout": "tgpso.ground.patches",
}

__all__ = ["__version__", *_LAZY]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'tgpso' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
