"""A comparison's runs as IOHprofiler data: the format of the ``ioh`` package's Analyzer logger,
which IOHanalyzer reads.

Layout (``ioh/`` inside the comparison folder), maximisation of the reward, one problem per
terrain (function id = its 1-based place in compare.json, dimension 3: L m, H m, f Hz), one
algorithm per method, one run per seed (in compare.json's seed order, all instance 1: the
seed varies the optimizer, not the problem)::

    ioh/<algorithm>/IOHprofiler_f<id>_<terrain>.json
        version, suite, function_id, function_name, maximization, algorithm {name, info},
        attributes ["evaluations", "raw_y"], scenarios [{dimension, path, runs [{instance,
        evals, best {evals, y, x}}]}]
    ioh/<algorithm>/data_f<id>_<terrain>/IOHprofiler_f<id>_DIM3.dat
        per run a header line "evaluations raw_y", then "<evaluation> <reward>" for the first
        evaluation and every one that improved on the best so far (the logger's
        ON_IMPROVEMENT trigger; evaluations counted from 1), and the run's last evaluation
        (the logger writes it when a run ends; its reward need not be the best)

A failed evaluation is no improvement (it is counted in ``evals`` but never logged, nor is a
failed last one); a run with no successful evaluation has no data lines and ``best`` null.
Rewards are written as ``data/evaluations.csv.gz`` holds them (7 significant digits).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.analysis.load import GAIT_COLUMNS, Comparison, Run
from tgpso.analysis.paper import display_name
from tgpso.results.files import write_atomic

__all__ = ["IOH_DIR", "IOH_FORMAT_VERSION", "dat_name", "info_name", "write_ioh_data"]

IOH_DIR = "ioh"
IOH_FORMAT_VERSION = "0.4.2"
"""The ``ioh`` release whose Analyzer logger writes this format (the tests compare with it)."""
DIMENSION = len(GAIT_COLUMNS)


def info_name(function_id: int, terrain: str) -> str:
    return f"IOHprofiler_f{function_id}_{terrain}.json"


def dat_name(function_id: int, terrain: str) -> str:
    return f"data_f{function_id}_{terrain}/IOHprofiler_f{function_id}_DIM{DIMENSION}.dat"


def _improvements(run: Run) -> tuple[list[str], dict[str, Any] | None]:
    """The run's data lines and its best (None without a successful evaluation)."""
    reward, failed = run.column("reward"), run.columns["failed"]
    lines, best, where = [], -np.inf, -1
    for index in range(run.n_evaluations):
        value = float(reward[index])
        if failed[index] or not np.isfinite(value) or value <= best:
            continue
        best, where = value, index
        lines.append(f"{index + 1} {value!r}")
    last = run.n_evaluations - 1
    if where != last and not failed[last] and np.isfinite(float(reward[last])):
        lines.append(f"{last + 1} {float(reward[last])!r}")  # the logger's line at the run's end
    if where < 0:
        return lines, None
    gait = [float(run.column(c)[where]) for c in GAIT_COLUMNS]
    return lines, {"evals": where + 1, "y": best, "x": gait}


def _info(comparison: Comparison, function_id: int, terrain: str, algorithm: str,
          runs: list[dict[str, Any]]) -> str:
    seeds = ",".join(str(s) for s in comparison.seeds)
    info = {"version": IOH_FORMAT_VERSION, "suite": "tgpso", "function_id": function_id,
            "function_name": terrain, "maximization": True,
            "algorithm": {"name": algorithm,
                          "info": f"{display_name(algorithm)}; runs are seeds {seeds}"},
            "attributes": ["evaluations", "raw_y"],
            "scenarios": [{"dimension": DIMENSION, "path": dat_name(function_id, terrain),
                           "runs": runs}]}
    return json.dumps(info, indent=1) + "\n"


def write_ioh_data(comparison: Comparison, folder: Path) -> Path:
    """Write ``folder/ioh/`` afresh from the comparison's runs; returns the ioh folder."""
    root = Path(folder) / IOH_DIR
    if root.is_dir():
        shutil.rmtree(root)
    for algorithm in comparison.algorithms:
        for function_id, terrain in enumerate(comparison.terrains, start=1):
            blocks, runs = [], []
            for run in comparison.group(terrain, algorithm):
                lines, best = _improvements(run)
                blocks.append("\n".join(["evaluations raw_y", *lines]) + "\n")
                runs.append({"instance": 1, "evals": run.n_evaluations, "best": best})
            write_atomic(root / algorithm / dat_name(function_id, terrain), "".join(blocks))
            write_atomic(root / algorithm / info_name(function_id, terrain),
                         _info(comparison, function_id, terrain, algorithm, runs))
    return root
