"""Where evaluations run: a local process pool (default) or a Ray cluster (optional extra).

An executor is bound to one terrain and one set of evaluator settings; ``evaluate(gaits)``
returns one record per gait, in order.  Gaits walk different lengths (protocol 2), so a batch
is dealt to the workers by walking time (``balanced_split``), not in contiguous halves.  Each
worker builds its own ``Evaluator`` once.  The simulation is deterministic and every rollout
independent, so the records do not depend on how the gaits are split over workers: 1 or N
workers, local or Ray, give the same bits.  A worker that dies (killed, out of memory) is
replaced and its share of the batch evaluated again.
"""

from __future__ import annotations

import multiprocessing
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol

from tgpso.gait.params import GaitParams
from tgpso.ground import GroundModel
from tgpso.tasks import Evaluator, EvaluatorSettings

Gait = tuple[float, float, float]
Record = dict[str, Any]
MAX_RETRIES = 3


class Executor(Protocol):
    workers: int

    def evaluate(self, gaits: Sequence[Gait]) -> list[Record]: ...

    def close(self) -> None: ...


def balanced_split(costs: Sequence[float], parts: int) -> list[list[int]]:
    """Indices of ``costs`` dealt to ``parts`` chunks, longest first to the least loaded
    (ties to the lower chunk), so that chunks of gaits walking different lengths finish
    together; no empty chunks.  Deterministic."""
    n = len(costs)
    parts = max(1, min(parts, n))
    chunks: list[list[int]] = [[] for _ in range(parts)]
    load = [0.0] * parts
    for i in sorted(range(n), key=lambda i: (-costs[i], i)):
        k = min(range(parts), key=lambda k: (load[k], k))
        chunks[k].append(i)
        load[k] += costs[i]
    return chunks


def evaluate_balanced(gaits: Sequence[Gait], settings: EvaluatorSettings, parts: int,
                      attempt: Callable[[dict[int, list[Gait]]], dict[int, list[Record] | None]],
                      ) -> list[Record]:
    """Evaluate ``gaits`` in ``parts`` chunks of about equal walking time, records in order."""
    protocol = settings.protocol
    costs = [protocol.walk_s_for(GaitParams.from_tuple(g)) for g in gaits]
    index = balanced_split(costs, parts)
    records = evaluate_with_retries([[gaits[i] for i in chunk] for chunk in index], attempt)
    order = [i for chunk in index for i in chunk]  # where each record's gait stood
    by_gait = dict(zip(order, records, strict=True))
    return [by_gait[i] for i in range(len(gaits))]


def evaluate_with_retries(
    chunks: list[list[Gait]],
    attempt: Callable[[dict[int, list[Gait]]], dict[int, list[Record] | None]],
) -> list[Record]:
    """Run ``attempt`` on the chunks still missing (None: its worker died) until all are in."""
    results: dict[int, list[Record]] = {}
    for _ in range(MAX_RETRIES + 1):
        todo = {i: c for i, c in enumerate(chunks) if i not in results}
        if not todo:
            break
        results.update({i: r for i, r in attempt(todo).items() if r is not None})
    if len(results) < len(chunks):
        raise RuntimeError(f"workers kept dying: gave up after {MAX_RETRIES} retries")
    return [rec for i in range(len(chunks)) for rec in results[i]]


# ---- the worker side (module level: it must pickle) -------------------------------------------
_EVALUATOR: Evaluator | None = None


def _init_worker(terrain: GroundModel, settings: EvaluatorSettings) -> None:
    global _EVALUATOR
    _EVALUATOR = Evaluator(terrain, settings, nthread=1)


def _evaluate_chunk(gaits: list[Gait]) -> list[Record]:
    if _EVALUATOR is None:
        raise RuntimeError("worker not initialised")
    return [r.to_dict() for r in _EVALUATOR.evaluate([GaitParams.from_tuple(g) for g in gaits])]


class InlineExecutor:
    """Evaluations in this process (no pool): for notebooks and scripts.  ``nthread`` rollout
    threads; the records equal those of any other executor."""

    def __init__(self, terrain: GroundModel, settings: EvaluatorSettings, nthread: int = 1):
        self.workers = 1
        self._evaluator = Evaluator(terrain, settings, nthread=nthread)

    def evaluate(self, gaits: Sequence[Gait]) -> list[Record]:
        return [r.to_dict() for r in
                self._evaluator.evaluate([GaitParams.from_tuple(g) for g in gaits])]

    def close(self) -> None:
        self._evaluator.close()


class LocalExecutor:
    """A pool of ``workers`` processes (spawned, so no MuJoCo state is forked)."""

    def __init__(self, terrain: GroundModel, settings: EvaluatorSettings, workers: int = 2):
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self._args = (terrain, settings)
        self._lock = threading.Lock()
        self._pool = self._new_pool()
        self.restarts = 0

    def _new_pool(self) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(
            max_workers=self.workers,
            mp_context=multiprocessing.get_context("spawn"),
            initializer=_init_worker,
            initargs=self._args,
        )

    def evaluate(self, gaits: Sequence[Gait]) -> list[Record]:
        return evaluate_balanced(list(gaits), self._args[1], self.workers, self._attempt)

    def _attempt(self, chunks: dict[int, list[Gait]]) -> dict[int, list[Record] | None]:
        pool = self._pool  # several runs may share this executor from their own threads
        done: dict[int, list[Record] | None] = {}
        try:
            futures = {i: pool.submit(_evaluate_chunk, c) for i, c in chunks.items()}
        except BrokenProcessPool:
            futures = {}
            done = dict.fromkeys(chunks)
        for i, fut in futures.items():
            try:
                done[i] = fut.result()
            except BrokenProcessPool:
                done[i] = None
        if any(r is None for r in done.values()):  # a worker died: replace the whole pool
            with self._lock:
                if self._pool is pool:  # once, whichever run noticed first
                    pool.shutdown(wait=False, cancel_futures=True)
                    self._pool = self._new_pool()
                    self.restarts += 1
        return done

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class RayExecutor:
    """Ray actors, one Evaluator each; ``address`` joins an existing cluster ("auto" or
    "ray://host:port"), None starts a local Ray instance."""

    def __init__(self, terrain: GroundModel, settings: EvaluatorSettings, workers: int = 2,
                 address: str | None = None):
        try:
            import ray
        except ImportError:
            raise ValueError("the ray executor needs Ray: pip install 'tgpso[ray]'") from None
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self._ray = ray
        if not ray.is_initialized():
            kwargs: dict[str, Any] = {"address": address} if address else {"num_cpus": workers}
            ray.init(include_dashboard=False, log_to_driver=False, **kwargs)
        self.workers = workers
        self._actor_cls = ray.remote(num_cpus=1, max_restarts=0)(_RayWorker)
        self._args = (terrain, settings)
        self._actors = [self._actor_cls.remote(*self._args) for _ in range(workers)]
        self.restarts = 0

    def evaluate(self, gaits: Sequence[Gait]) -> list[Record]:
        return evaluate_balanced(list(gaits), self._args[1], self.workers, self._attempt)

    def _attempt(self, chunks: dict[int, list[Gait]]) -> dict[int, list[Record] | None]:
        ray = self._ray
        refs = {i: self._actors[i].evaluate.remote(c)  # type: ignore[attr-defined]
                for i, c in chunks.items()}
        done: dict[int, list[Record] | None] = {}
        for i, ref in refs.items():
            try:
                done[i] = ray.get(ref)
            except ray.exceptions.RayActorError:  # the actor died: start a new one
                done[i] = None
                self._actors[i] = self._actor_cls.remote(*self._args)
                self.restarts += 1
        return done

    def close(self) -> None:
        for actor in self._actors:
            self._ray.kill(actor)  # type: ignore[arg-type]


class _RayWorker:
    def __init__(self, terrain: GroundModel, settings: EvaluatorSettings) -> None:
        _init_worker(terrain, settings)

    def evaluate(self, gaits: list[Gait]) -> list[Record]:
        return _evaluate_chunk(gaits)


def make_executor(kind: str, terrain: GroundModel, settings: EvaluatorSettings,
                  workers: int, address: str | None = None) -> Executor:
    if kind == "local":
        if address:
            raise ValueError("--address is for the ray executor")
        return LocalExecutor(terrain, settings, workers)
    if kind == "ray":
        return RayExecutor(terrain, settings, workers, address)
    raise ValueError(f"unknown executor {kind!r}; choose local or ray")
