"""How long must a gait be measured?  The evidence behind evaluation protocol 2.

Each gait walks one long rollout (its ramp-in cycle and whole cycles lasting at least
``--reference-s``, default 12 s); because the joint targets depend on time only, every shorter
walk is a prefix of it, so each candidate protocol is scored on the same rollout:
- protocol 1 (every gait walks 6 s: 0.5 Hz measures 2 cycles, 2 Hz 11),
- protocol 2 with ``min_window_s`` = 2, 3, 4, 5 s (whole cycles, at least two),
against the long reference.  Printed per terrain: the median and 95th percentile of the
absolute reward error and the relative speed error over the walking gaits, and the mean
simulated walk per gait (the cost), for a Latin-hypercube sample of the search box and the
study's optima region (L 0.2-0.3 m, H 0.005-0.05 m, f 1.5-2 Hz).

    python benchmarks/window_length.py [--gaits 48] [--terrains rock,sand,clay,dry-sand]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from tgpso.gait.params import GaitParams
from tgpso.gait.sampling import sample_gaits
from tgpso.ground import resolve_terrain
from tgpso.tasks import Evaluator, EvaluatorSettings
from tgpso.tasks.gait_task import score
from tgpso.tasks.protocol import Protocol

CANDIDATES = {"protocol 1 (6 s)": Protocol(walk_s=6.0),
              **{f"protocol 2, >= {m:g} s": Protocol(min_window_s=m) for m in (2, 3, 4, 5)}}


def ridge_gaits(n: int, seed: int) -> list[GaitParams]:
    rng = np.random.default_rng(seed)
    lo, hi = np.array([0.2, 0.005, 1.5]), np.array([0.3, 0.05, 2.0])
    return [GaitParams.from_tuple(tuple(lo + (hi - lo) * rng.random(3))) for _ in range(n)]


def measure(terrain: str, gaits: list[GaitParams], reference_s: float) -> dict[str, list[float]]:
    ref = Protocol(min_window_s=reference_s)
    rows: dict[str, list[float]] = {name: [] for name in CANDIDATES}
    costs: dict[str, list[float]] = {name: [] for name in CANDIDATES}
    speed: dict[str, list[float]] = {name: [] for name in CANDIDATES}
    ground = resolve_terrain(terrain)
    with Evaluator(ground, EvaluatorSettings(protocol=ref)) as ev:
        for gait in gaits:
            ctrl, error = ev.control(gait)
            trace = ev.sim.trace(ev.sim.open_loop_one(ctrl), 0, error)
            base = score(gait, ground, trace.signals, trace.failure, ev.settings, ev.robot)
            if base.failed or base.metrics is None or base.metrics.speed_mps <= 0.01:
                continue
            for name, protocol in CANDIDATES.items():
                settings = EvaluatorSettings(protocol=protocol)
                got = score(gait, ground, trace.signals, trace.failure, settings, ev.robot)
                rows[name].append(abs(got.reward.reward - base.reward.reward))
                m = got.metrics.speed_mps if got.metrics else math.nan
                speed[name].append(abs(m / base.metrics.speed_mps - 1.0))
                costs[name].append(protocol.walk_s_for(gait))
    return {"reward": rows, "speed": speed, "walk": costs}  # type: ignore[dict-item]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gaits", type=int, default=48, help="gaits of each sample")
    ap.add_argument("--terrains", default="rock,sand,clay,dry-sand")
    ap.add_argument("--reference-s", type=float, default=12.0)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    samples = {"box": sample_gaits(args.gaits, seed=args.seed),
               "ridge": ridge_gaits(args.gaits, args.seed)}
    print("| terrain | sample | protocol | walking gaits | reward error median / p95 | "
          "speed error median / p95 | mean walk s |")
    print("|---|---|---|---|---|---|---|")
    for terrain in args.terrains.split(","):
        for sample, gaits in samples.items():
            got = measure(terrain, gaits, args.reference_s)
            for name in CANDIDATES:
                r = np.array(got["reward"][name])
                v = np.array(got["speed"][name])
                w = np.array(got["walk"][name])
                print(f"| {terrain} | {sample} | {name} | {r.size} | "
                      f"{np.median(r):.5f} / {np.percentile(r, 95):.5f} | "
                      f"{np.median(v):.4f} / {np.percentile(v, 95):.4f} | {w.mean():.2f} |",
                      flush=True)


if __name__ == "__main__":
    main()
