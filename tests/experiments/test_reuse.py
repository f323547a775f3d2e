"""A comparison serves a gait that a finished run of the same seed has already evaluated from
that run's records: the files are the same bytes as when every gait is simulated."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest

import tgpso.experiments.compare as compare_module
from tgpso.experiments.compare import CompareConfig, run_comparison
from tgpso.experiments.reuse import ReusingExecutor, known_records
from tgpso.ground import resolve_terrain

ROCK = resolve_terrain("rock")


class _Plateau:
    """A stand-in pool: a reward of coarse steps in L, so TGPSO stagnates and re-seeds soon."""

    workers = 1

    def __init__(self) -> None:
        self.evaluated = 0

    def evaluate(self, gaits: Sequence[tuple[float, float, float]]) -> list[dict[str, Any]]:
        self.evaluated += len(gaits)
        out = []
        for length, height, frequency in gaits:
            reward = math.floor(length * 10.0) / 10.0 + 0.01 * frequency
            out.append({"step_length_m": length, "step_height_m": height,
                        "step_frequency_hz": frequency, "reward": reward,
                        "fitness": math.exp(-2.5 * reward), "terrain": "rock",
                        "failed": False, "violations": []})
        return out

    def close(self) -> None:
        pass


def _run_files(root: Path, algorithm: str) -> dict[str, bytes]:
    run = root / "runs" / "rock" / algorithm / "seed0"
    return {p.name: p.read_bytes() for p in sorted(run.iterdir()) if p.name != "timing.json"}


def test_the_ablation_reuses_tgpsos_gaits_until_the_first_reseed(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pools: list[_Plateau] = []

    def make(*args: object, **kwargs: object) -> _Plateau:
        pools.append(_Plateau())
        return pools[-1]

    monkeypatch.setattr(compare_module, "make_executor", make)
    both = CompareConfig(terrains=(ROCK,), algorithms=("tgpso", "tgpso-noreseed"), seeds=(0,),
                         population=5, iterations=14)
    alone = CompareConfig(terrains=(ROCK,), algorithms=("tgpso-noreseed",), seeds=(0,),
                          population=5, iterations=14)
    run_comparison(both, tmp_path / "both", workers=1)
    run_comparison(alone, tmp_path / "alone", workers=1)

    reference = json.loads((tmp_path / "both/runs/rock/tgpso/seed0/result.json").read_text())
    first = reference["events"]["reseed_iterations"][0]
    assert 0 < first < 13  # the ablation parts from TGPSO within the budget
    assert _run_files(tmp_path / "both", "tgpso-noreseed") == \
        _run_files(tmp_path / "alone", "tgpso-noreseed")
    def reused(root: str, algorithm: str) -> int:
        timing = tmp_path / root / "runs/rock" / algorithm / "seed0/timing.json"
        return int(json.loads(timing.read_text())["evaluations_reused"])

    ablation = reused("both", "tgpso-noreseed")
    assert 5 * (first + 1) <= ablation < 70  # every iteration up to the first re-seed
    # what was not reused was simulated (repeats within a run count as reused too)
    assert pools[0].evaluated == 140 - reused("both", "tgpso") - ablation
    assert pools[1].evaluated == 70 - reused("alone", "tgpso-noreseed")


def test_real_records_read_back_are_the_records_that_were_written(tmp_path: Path) -> None:
    """On the simulator: an ablation served entirely from TGPSO's records (no re-seed in
    3 iterations) writes the bytes it writes when it simulates every gait."""
    config = CompareConfig(terrains=(ROCK,), algorithms=("tgpso", "tgpso-noreseed"),
                           seeds=(0,), population=3, iterations=3)
    alone = CompareConfig(terrains=(ROCK,), algorithms=("tgpso-noreseed",), seeds=(0,),
                          population=3, iterations=3)
    run_comparison(config, tmp_path / "both", workers=1)
    run_comparison(alone, tmp_path / "alone", workers=1)
    assert _run_files(tmp_path / "both", "tgpso-noreseed") == \
        _run_files(tmp_path / "alone", "tgpso-noreseed")
    timing = json.loads((tmp_path / "both/runs/rock/tgpso-noreseed/seed0/timing.json")
                        .read_text())
    assert timing["evaluations_reused"] == 9


def test_repeats_within_a_run_are_simulated_once() -> None:
    pool = _Plateau()
    executor = ReusingExecutor(pool)
    gait = (0.3, 0.0, 2.0)
    first = executor.evaluate([gait, gait, (0.1, 0.05, 1.0)])
    again = executor.evaluate([gait])
    assert pool.evaluated == 2 and executor.reused == 2
    assert first[0] == first[1] == again[0]
    first[0]["reward"] = -1.0  # a caller's copy: the store keeps its own
    assert executor.evaluate([gait])[0]["reward"] != -1.0


def test_a_missing_file_holds_no_records(tmp_path: Path) -> None:
    assert known_records([tmp_path / "nowhere.csv"]) == {}
