"""Issue 20: the convergence check under candidate fixes, one table per variant.

    python benchmarks/convergence_variants.py --variants base,imp0.99 --terrains rock,sand,clay \
        [--gaits 60] [--seed 0] [--workers 2] [--outdir DIR]

Each variant is an ``EvaluatorSettings`` change (``VARIANTS``); each row is median / largest
dt -> dt/2 change (reward absolute) and how many gaits miss the target, the issue's table.
The records go to ``DIR/VARIANT_TERRAIN.json`` when --outdir is given.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

from tgpso.experiments.timestep_convergence import ABSOLUTE_METRICS, ConvergenceTargets, change
from tgpso.experiments.timestep_convergence_run import ConvergenceConfig, run_convergence
from tgpso.ground import resolve_terrain
from tgpso.ground.spring_damper import RigidContactSettings
from tgpso.tasks import EvaluatorSettings

TARGETS = ConvergenceTargets().as_dict()


def _physics(**kw: Any) -> Callable[[EvaluatorSettings], EvaluatorSettings]:
    return lambda s: replace(s, physics=replace(s.physics, **kw))


def _contact(**kw: Any) -> Callable[[EvaluatorSettings], EvaluatorSettings]:
    return lambda s: replace(s, physics=replace(s.physics, contact=RigidContactSettings(**kw)))


VARIANTS: dict[str, Callable[[EvaluatorSettings], EvaluatorSettings]] = {
    "base": lambda s: s,
    "imp0.5": _contact(impedance=0.5),
    "imp0.95": _contact(impedance=0.95),
    "imp0.99": _contact(impedance=0.99),
    "imp0.999": _contact(impedance=0.999),
    "solver200": _physics(iterations=200, tolerance=1e-12),
    "dt0.5ms": _physics(timestep_s=0.0005),
    "rk4": _physics(integrator="RK4"),
    "implicit": _physics(integrator="implicit"),
    "dt0.25ms": _physics(timestep_s=0.00025),
}


def table_row(record: dict[str, Any]) -> list[str]:
    """median / max (n over target) per target metric of the dt -> dt/2 change."""
    cells = []
    for m, target in TARGETS.items():
        values = sorted(change(e["values"]["dt"][m], e["values"]["dt/2"][m],
                               m in ABSOLUTE_METRICS)
                        for e in record["gaits"] if e["dropped"] is None)
        over = sum(v > target for v in values)
        med = values[len(values) // 2] if len(values) % 2 else 0.5 * (
            values[len(values) // 2 - 1] + values[len(values) // 2])
        fmt = (lambda v: f"{v:.2g}") if m in ABSOLUTE_METRICS else (lambda v: f"{100 * v:.2g}")
        cells.append(f"{fmt(med)} / {fmt(values[-1])} ({over})")
    return cells


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", default="base")
    ap.add_argument("--terrains", default="rock,sand,clay")
    ap.add_argument("--gaits", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--outdir", type=Path)
    args = ap.parse_args()
    print("| variant | ground | " + " | ".join(TARGETS) + " | s |")
    print("|---|---|" + "---|" * (len(TARGETS) + 1))
    for name in args.variants.split(","):
        for terrain in args.terrains.split(","):
            settings = VARIANTS[name](EvaluatorSettings())
            t0 = time.perf_counter()
            record = run_convergence(resolve_terrain(terrain),
                                     ConvergenceConfig(args.gaits, args.seed, settings),
                                     nthread=args.workers)
            wall = time.perf_counter() - t0
            if args.outdir is not None:
                args.outdir.mkdir(parents=True, exist_ok=True)
                (args.outdir / f"{name}_{terrain}.json").write_text(json.dumps(record))
            print(f"| {name} | {terrain} | " + " | ".join(table_row(record))
                  + f" | {wall:.0f} |", flush=True)


if __name__ == "__main__":
    main()
