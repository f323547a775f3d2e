"""`tgpso optimize`: one optimizer on a gait (``--terrain T ... --out DIR``, see
``optimize_gait``) or on a test function (``--objective F --dim D``).  Thin: parse, build,
call, print."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from tgpso.cli.common import UsageError, dumps, terrain_arg
from tgpso.cli.flags import at_least, from_flags
from tgpso.cli.optimize_gait import add_gait_args, run_gait
from tgpso.optim import (
    FUNCTIONS,
    MissingDependencyError,
    OptimizeResult,
    available_optimizers,
    get_function,
    make_optimizer,
    minimize,
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "optimize",
        help="optimise a gait on a terrain, or a test function",
        description="Search the gait box (L, H, f) on a terrain for the best reward "
        "(--terrain ... --out DIR), or minimise a benchmark function (--objective ... --dim D), "
        "at an exact evaluation budget.",
    )
    p.add_argument("--terrain", type=terrain_arg, default=None,
                   help="preset or .toml file: optimise a gait on it")
    target = p.add_argument_group("test function")
    target.add_argument("--objective", metavar="FUNCTION",
                        help=f"benchmark function: {', '.join(FUNCTIONS)}")
    target.add_argument("--dim", type=int, metavar="D",
                        help="dimension (required with --objective)")
    run = p.add_argument_group("optimizer")
    run.add_argument("--algorithm", metavar="NAME", default="tgpso",
                     help=f"{', '.join(available_optimizers())} (default tgpso)")
    run.add_argument("--budget", type=int, metavar="N", default=None,
                     help="objective evaluations, exactly (default 600)")
    run.add_argument("--population", type=int, metavar="P", default=None,
                     help="candidates per generation (default 20)")
    run.add_argument("--seed", type=int, metavar="S", default=0, help="random seed (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_gait_args(p)
    p.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    if args.objective is not None and args.terrain is not None:
        raise UsageError("give --terrain (a gait) or --objective (a test function), not both")
    if args.terrain is not None:
        return run_gait(args)
    if args.objective is None:
        raise UsageError("--terrain T (optimise a gait) or --objective FUNCTION is required")
    args.budget = 600 if args.budget is None else args.budget
    args.population = 20 if args.population is None else args.population
    return run_test_function(args)


def run_test_function(args: argparse.Namespace) -> int:
    """``--objective FUNCTION --dim D``: minimise a benchmark function and report it."""
    if args.dim is None:
        raise UsageError("--dim is required with --objective")
    at_least(args.dim, 1, "--dim")
    at_least(args.seed, 0, "--seed")
    function = get_function(args.objective)
    bounds = function.bounds(args.dim)
    try:
        optimizer = from_flags(make_optimizer, {"population": "--population",
                                                "budget": "--budget"},
                               base={"name": args.algorithm, "bounds": bounds,
                                     "rng": np.random.default_rng(args.seed)},
                               population=args.population, budget=args.budget)
    except MissingDependencyError as exc:
        raise UsageError(str(exc)) from None
    result = minimize(optimizer, function)
    report = _report(args, result, function.optimum_value(args.dim))
    print(dumps(report) if args.json else _text(report))
    return 0


def _report(args: argparse.Namespace, result: OptimizeResult, optimum: float) -> dict[str, Any]:
    return {
        "algorithm": result.algorithm,
        "objective": args.objective,
        "dim": args.dim,
        "seed": args.seed,
        "population": args.population,
        "budget": args.budget,
        "evaluations": result.evaluations,
        "iterations": result.iterations,
        "best_x": result.best_x,
        "best_value": result.best_value,
        "optimum_value": optimum,
        "error": result.best_value - optimum,
        "stop_reason": result.stop_reason,
        "history": result.history_iteration,
    }


def _text(r: dict[str, Any]) -> str:
    x = ", ".join(f"{v:.6g}" for v in r["best_x"])
    return (
        f"{r['algorithm']} on {r['objective']} ({r['dim']}-D), seed {r['seed']}: "
        f"{r['evaluations']} evaluations in {r['iterations']} iterations\n"
        f"best value {r['best_value']:.6g} (optimum {r['optimum_value']:.6g}, "
        f"error {r['error']:.3g})\n"
        f"best x     [{x}]\n"
        f"stopped    {r['stop_reason']}"
    )
