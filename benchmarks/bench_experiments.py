"""Experiment-level throughput (issue 3's benchmark), measured in one run:

- wall time of one 600-evaluation TGPSO run (20 particles x 30 iterations) on rock with the
  local executor, 1 and 2 workers (evaluations per second each);
- the simulation alone for the same 600 gaits (the Evaluator in batches of 20, 2 rollout
  threads, no optimizer, no files, no processes): the run's overhead is the difference
  (optimizer, logging, checkpointing, process pool and its start-up);
- the raw MuJoCo rate (C rollout loop, one thread) on 40 of the run's own gaits, measured in
  the same run, and the 2-worker wall time normalised to the issue's reference rate:
  wall x raw / 64 000 steps/s (the target, 25 s, was set at 64k steps/s per thread);
- the physics steps the run simulated, against protocol 1's 600 x 6000;
- optionally (--reproduce) the wall time of `tgpso reproduce --quick`.

    python benchmarks/bench_experiments.py [--reproduce] [--json]
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

from tgpso.experiments.config import RunConfig
from tgpso.experiments.executors import LocalExecutor
from tgpso.experiments.reproduce import reproduce
from tgpso.experiments.runner import run_optimization
from tgpso.gait.params import GaitParams
from tgpso.ground import resolve_terrain
from tgpso.results.rows import read_rows
from tgpso.tasks import Evaluator


def one_run(out: Path, workers: int) -> tuple[float, float]:
    """(wall s incl. pool start-up, wall s of the run itself)."""
    cfg = RunConfig.from_iterations(iterations=30, population=20, algorithm="tgpso", seed=0,
                                    terrain=resolve_terrain("rock"))
    t0 = time.perf_counter()
    ex = LocalExecutor(cfg.terrain, cfg.evaluator, workers)
    ex.evaluate([(0.1, 0.05, 1.0)] * workers)  # start the workers (spawn + scene + settle)
    t1 = time.perf_counter()
    try:
        run_optimization(cfg, out, ex)
    finally:
        ex.close()
    t2 = time.perf_counter()
    return t2 - t0, t2 - t1


def simulation_only(rows: list[dict]) -> float:
    gaits = [GaitParams(r["step_length_m"], r["step_height_m"], r["step_frequency_hz"])
             for r in rows]
    with Evaluator(resolve_terrain("rock"), nthread=2) as ev:
        t0 = time.perf_counter()
        for i in range(0, len(gaits), 20):
            ev.evaluate(gaits[i:i + 20])
        return time.perf_counter() - t0


REFERENCE_RAW_STEPS_PER_S = 64_000.0


def raw_rate(rows: list[dict], n: int = 40) -> tuple[float, int]:
    """(raw C-rollout steps/s on ``n`` of the run's gaits, steps of all the run's gaits)."""
    gaits = [GaitParams(r["step_length_m"], r["step_height_m"], r["step_frequency_hz"])
             for r in rows]
    with Evaluator(resolve_terrain("rock"), nthread=1) as ev:
        total = sum(ev.n_steps(g) for g in gaits)
        sample = gaits[:: max(1, len(gaits) // n)][:n]
        controls = [ev.control(g)[0] for g in sample]
        t0 = time.perf_counter()
        for c in controls:
            ev.sim.open_loop_one(c)
        return sum(len(c) for c in controls) / (time.perf_counter() - t0), total


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--reproduce", action="store_true", help="also time reproduce --quick")
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="tgpso-bench-"))
    out: dict[str, float] = {}
    try:
        for workers in (1, 2):
            total, run = one_run(tmp / f"w{workers}", workers)
            out[f"run600_wall_s_{workers}"] = total
            out[f"run600_wall_s_{workers}_excl_startup"] = run
            out[f"evals_per_s_{workers}"] = 600 / run
        rows = read_rows(tmp / "w2" / "evaluations.csv")
        raw, steps = raw_rate(rows)
        out["raw_steps_per_s"] = raw
        out["run600_steps"] = steps
        out["run600_steps_over_protocol1"] = steps / (600 * 6000)
        out["run600_wall_s_2_normalised"] = (out["run600_wall_s_2_excl_startup"] * raw
                                             / REFERENCE_RAW_STEPS_PER_S)
        sim = simulation_only(rows)
        out["simulation_only_s_2threads"] = sim
        out["overhead_fraction_2"] = out["run600_wall_s_2_excl_startup"] / sim - 1
        out["speedup_2_over_1"] = out["evals_per_s_2"] / out["evals_per_s_1"]
        if args.reproduce:
            t0 = time.perf_counter()
            reproduce(tmp / "reproduce", quick=True, workers=2)
            out["reproduce_quick_wall_s"] = time.perf_counter() - t0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        for k, v in out.items():
            print(f"{k:<34} {v:.4g}")


if __name__ == "__main__":
    main()
