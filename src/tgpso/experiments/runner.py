"""One optimisation run: ask -> evaluate (executor) -> log rows -> tell -> checkpoint.

Files in the run folder (``tgpso.results.layout.RunFolder``):
- config.json       the configuration (what a resume must match) and the versions;
- evaluations.csv   one row per evaluation, appended and fsynced before the checkpoint;
- checkpoint.json   optimizer state + how many rows/bytes of evaluations.csv it covers,
                    replaced atomically after every batch;
- result.json       the best evaluation and the convergence history, written at the end;
- timing.json       wall-clock figures (the only file that differs between identical runs).
A run killed at any moment (SIGKILL included) resumes from its last checkpoint: rows written
after it are cut off and evaluated again, which gives the same bytes because both the
optimizer (its generator is in the checkpoint) and the simulation are deterministic.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.experiments.config import FIXED, RunConfig
from tgpso.experiments.executors import Executor
from tgpso.experiments.progress import Progress, ProgressFn
from tgpso.experiments.records import ROW_COLUMNS
from tgpso.gait.params import BOUNDS, FIXED_GAIT
from tgpso.optim import make_optimizer
from tgpso.provenance import versions
from tgpso.results.files import as_recorded, read_json, write_json
from tgpso.results.layout import RunFolder
from tgpso.results.resume import prepare_folder
from tgpso.results.rows import AppendLog, read_rows

CHECKPOINT_FORMAT = 1


class FixedGait:
    """The paper's fixed baseline as a one-evaluation 'optimizer' with the ask/tell API."""

    def __init__(self) -> None:
        self._done = False
        self.history_iteration: list[float] = []
        self.history_evaluation: list[float] = []
        self.iterations = 0

    def stop(self) -> str | None:
        return "fixed gait evaluated" if self._done else None

    def ask(self) -> np.ndarray:
        return np.array([FIXED_GAIT.as_tuple()])

    def tell(self, x: np.ndarray, f: np.ndarray) -> None:
        self._done = True
        self.history_iteration = [float(f[0])]
        self.history_evaluation = [float(f[0])]
        self.iterations = 1

    def state_dict(self) -> dict[str, Any]:
        return {"done": self._done, "history": self.history_iteration}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._done = bool(state["done"])
        self.history_iteration = list(state["history"])
        self.history_evaluation = list(state["history"])
        self.iterations = len(self.history_iteration)


def make_search(config: RunConfig) -> Any:
    if config.algorithm == FIXED:
        return FixedGait()
    rng = np.random.default_rng(np.random.SeedSequence(config.seed))
    return make_optimizer(config.algorithm, np.array(BOUNDS), population=config.population,
                          budget=config.budget, rng=rng)


def _normalised(config: RunConfig) -> Any:
    return as_recorded(config.to_dict())


def prepare_run_dir(paths: RunFolder, config: RunConfig, resume: bool) -> bool:
    """Create or check the folder; True if the run there is already finished."""
    summary = {"algorithm": config.algorithm, "terrain": config.terrain.name, "seed": config.seed,
               "budget": config.effective_budget, "population": config.population,
               "versions": versions()}
    return prepare_folder(paths.root, paths.config, paths.result, _normalised(config), "run",
                          summary, resume)


def evaluations_done(out_dir: Path, config: RunConfig) -> int:
    """Evaluations a run folder already holds, as a resume will count them: the whole budget
    once finished, the checkpointed ones of a partial run (rows after the checkpoint are
    evaluated again), 0 for a new run."""
    paths = RunFolder(Path(out_dir))
    if paths.result.exists():
        return config.effective_budget
    if paths.checkpoint.exists():
        return int(read_json(paths.checkpoint)["evaluations"])
    return 0


def run_optimization(config: RunConfig, out_dir: Path, executor: Executor, *,
                     resume: bool = False, progress: ProgressFn | None = None,
                     label: str = "") -> dict[str, Any]:
    """Run (or resume, or just read back) one optimisation; returns result.json's content.

    ``progress`` (if given) gets this run's ``Progress`` (``done`` of its budget, with
    ``label``) once at the start and after every batch; a finished run reports nothing."""
    paths = RunFolder(Path(out_dir))
    if prepare_run_dir(paths, config, resume):
        return read_json(paths.result)
    search = make_search(config)
    log = AppendLog(paths.evaluations, ROW_COLUMNS)
    evaluations = 0
    if paths.checkpoint.exists():
        ck = read_json(paths.checkpoint)
        search.load_state_dict(ck["optimizer"])
        evaluations = int(ck["evaluations"])
        log.truncate(int(ck["csv_bytes"]))
    else:
        log.truncate(len(log.path.read_bytes().split(b"\n", 1)[0]) + 1)
    best_reward = max((r["reward"] for r in read_rows(paths.evaluations)), default=-math.inf)
    start, start_evals = time.perf_counter(), evaluations
    budget = config.effective_budget
    if progress:
        progress(Progress(evaluations, budget, label, _shown(best_reward)))
    while search.stop() is None:
        x = search.ask()
        iteration = search.iterations
        records = executor.evaluate([(float(a), float(b), float(c)) for a, b, c in x])
        rows = [{"eval_index": evaluations + i, "iteration": iteration, "index": i, **rec}
                for i, rec in enumerate(records)]
        log.append(rows)
        search.tell(x, np.array([r["fitness"] for r in records], dtype=float))
        evaluations += len(rows)
        write_json(paths.checkpoint, {"format": CHECKPOINT_FORMAT, "evaluations": evaluations,
                                      "csv_bytes": log.size_bytes(),
                                      "optimizer": search.state_dict()})
        best_reward = max([best_reward, *(r["reward"] for r in records)])
        if progress:
            progress(Progress(evaluations, budget, label, _shown(best_reward)))
    result = _result(config, paths, search)
    write_json(paths.result, result)
    write_json(paths.timing, {"wall_s": time.perf_counter() - start,
                              "evaluations_this_session": evaluations - start_evals,
                              "evaluations_reused": int(getattr(executor, "reused", 0)),
                              "workers": executor.workers})
    return result


def _shown(best_reward: float) -> float:
    return best_reward if math.isfinite(best_reward) else math.nan


def _result(config: RunConfig, paths: RunFolder, search: Any) -> dict[str, Any]:
    rows = read_rows(paths.evaluations)
    best = min(rows, key=lambda r: (r["fitness"], r["eval_index"]))
    return {
        "algorithm": config.algorithm,
        "terrain": config.terrain.name,
        "seed": config.seed,
        "evaluations": len(rows),
        "best": best,
        "history": [float(v) for v in search.history_iteration],
        "history_evaluations": [float(v) for v in search.history_evaluation],
        "stop_reason": search.stop(),
        "events": dict(getattr(search, "events", {})),  # TGPSO: stagnation/re-seed iterations
    }
