"""`tgpso bench [--json]`: simulator throughput (raw MuJoCo vs the evaluator, 1 and 2 threads)."""

from __future__ import annotations

import argparse

from tgpso.cli.common import add_sim_options, dumps, evaluator_settings, terrain_arg
from tgpso.cli.flags import at_least
from tgpso.experiments.throughput import run_benchmark
from tgpso.provenance import versions


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench", help="measure simulator throughput",
        description="Measure simulation throughput: raw MuJoCo steps against the evaluator's, "
        "with 1 and 2 threads, and on a deformable soil.")
    p.add_argument("--terrain", type=terrain_arg, default="rock",
                   help="preset or .toml file to walk on (default rock)")
    p.add_argument("--soil", type=terrain_arg, default="dry-sand",
                   help="deformable soil for soil_eval_steps_per_s_1 (default dry-sand)")
    p.add_argument("--gaits", type=int, default=20, help="batch size (default 20)")
    p.add_argument("--repeats", type=int, default=3, help="best of N (default 3)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_sim_options(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    at_least(args.gaits, 1, "--gaits")
    at_least(args.repeats, 1, "--repeats")
    if args.soil.uses_rigid_contact:
        raise ValueError(f"bench: --soil {args.soil.name} is not a deformable soil")
    figures = run_benchmark(args.terrain, args.gaits, (1, 2), args.repeats,
                            evaluator_settings(args), soil=args.soil)
    if args.json:
        print(dumps({**figures, "versions": versions()}))
        return 0
    for key, value in figures.items():
        print(f"{key:<24} {value:.4g}" if isinstance(value, float) else f"{key:<24} {value}")
    return 0
