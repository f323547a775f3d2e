"""Executors: order preserved, split-independent, a dead worker is replaced, and workers that
cannot finish are one line of error (exit status 1), not a traceback."""

from __future__ import annotations

import os
import signal
import socket
import threading
import time
from pathlib import Path

import pytest

from tgpso.cli import main
from tgpso.experiments.executors import (
    MAX_RETRIES,
    ExecutorError,
    LocalExecutor,
    balanced_split,
    evaluate_with_retries,
)
from tgpso.ground import resolve_terrain
from tgpso.tasks import EvaluatorSettings

GAITS = [(0.05 + 0.01 * i, 0.05, 0.8 + 0.05 * i) for i in range(6)]


def test_a_batch_is_dealt_by_walking_time_and_covers_everything() -> None:
    costs = [6.05, 3.55, 3.55, 3.55, 3.55, 3.9, 4.1]
    for parts in (1, 2, 3, 7, 10):
        chunks = balanced_split(costs, parts)
        assert sorted(i for c in chunks for i in c) == list(range(7)) and all(chunks)
    loads = [sum(costs[i] for i in c) for c in balanced_split(costs, 2)]
    assert max(loads) - min(loads) <= max(costs) and max(loads) < 0.55 * sum(costs)


def test_a_killed_worker_is_replaced_and_the_batch_completes() -> None:
    terrain, settings = resolve_terrain("rock"), EvaluatorSettings()
    ex = LocalExecutor(terrain, settings, workers=2)
    try:
        expected = ex.evaluate(GAITS)  # also warms the workers up
        pids = list(ex._pool._processes)  # the test needs a worker to kill

        def kill_one() -> None:
            time.sleep(0.15)
            os.kill(pids[0], signal.SIGKILL)

        killer = threading.Thread(target=kill_one)
        killer.start()
        got = ex.evaluate(GAITS)
        killer.join()
        assert ex.restarts >= 1
        assert got == expected
    finally:
        ex.close()


def test_ray_executor_gives_the_same_records_as_the_local_pool() -> None:
    pytest.importorskip("ray")
    from tgpso.experiments.executors import RayExecutor

    terrain, settings = resolve_terrain("rock"), EvaluatorSettings()
    local = LocalExecutor(terrain, settings, workers=2)
    try:
        expected = local.evaluate(GAITS[:4])
    finally:
        local.close()
    ray_ex = RayExecutor(terrain, settings, workers=2)
    try:
        assert ray_ex.evaluate(GAITS[:4]) == expected
    finally:
        ray_ex.close()


def test_chunks_whose_workers_keep_dying_are_retried_then_raise() -> None:
    asked: list[list[int]] = []

    def attempt(todo: dict[int, list]) -> dict[int, list | None]:
        asked.append(sorted(todo))
        return {i: ([{"chunk": i}] if i == 0 else None) for i in todo}

    with pytest.raises(ExecutorError, match=f"gave up after {MAX_RETRIES} retries"):
        evaluate_with_retries([[GAITS[0]], [GAITS[1]]], attempt)
    assert asked == [[0, 1]] + [[1]] * MAX_RETRIES  # only the lost chunk is sent again


def test_an_executor_error_is_one_line_and_exit_status_1(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        tmp_path: Path) -> None:
    def lost(*args: object, **kwargs: object) -> None:
        raise ExecutorError("ray: no evaluation finished in 5 s")

    monkeypatch.setattr("tgpso.cli.compare.run_comparison", lost)
    status = main(["compare", "--terrains", "rock", "--algorithms", "pso", "--seeds", "1",
                   "--out", str(tmp_path), "--quiet"])
    err = capsys.readouterr().err
    assert status == 1
    assert err == "tgpso: error: ray: no evaluation finished in 5 s\n"


def test_a_cluster_address_where_nothing_answers_is_an_error_at_once() -> None:
    from tgpso.experiments.executors import _check_reachable

    with socket.socket() as s:  # a port that was free a moment ago: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    start = time.monotonic()
    with pytest.raises(ExecutorError, match=f"cannot reach the Ray cluster at 127.0.0.1:{port}"):
        _check_reachable(f"127.0.0.1:{port}")
    assert time.monotonic() - start < 5
    _check_reachable("auto")  # left to Ray
