"""Optimizer benchmark: error (best value - optimum) at an equal evaluation budget.

Prints markdown: median and IQR over seeds for every registered optimizer on several test
functions in 3-D and 10-D, TGPSO's win/tie/loss record against each, a few variants that
explain the results, and each optimizer's own overhead per 20 evaluations (one PSO iteration).

    PYTHONPATH=src python benchmarks/bench_optimizers.py            # full table (~15 min, 2 cores)
    PYTHONPATH=src python benchmarks/bench_optimizers.py --seeds 3 --functions sphere
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np
from scipy import stats

from tgpso.optim import FUNCTIONS, available_optimizers, get_function, make_optimizer

VARIANTS: dict[str, tuple[str, dict[str, Any], int | None]] = {
    # label: (registered name, options, population override)
    "tgpso no re-seed": ("tgpso", {"eps": 0.0}, None),
    "tgpso v_max=1": ("tgpso", {"v_max": 1.0}, None),
    "gwo unit frame": ("gwo", {"frame": "unit"}, None),
    "ngo unit frame": ("ngo", {"frame": "unit"}, None),
    "cma population 10": ("cma", {}, 10),  # ~ pycma's default 4 + 3 ln d in 10-D
    "tpe population 1": ("tpe", {}, 1),
}


Config = tuple[str, dict[str, Any], int]  # registered name, options, population
Job = tuple[str, Config, int, str, int, int]  # label, config, budget, function, dim, seed
Results = dict[tuple[str, str, int], np.ndarray]  # (label, function, dim) -> errors over seeds


def run_one(job: Job) -> float:
    """Error (best value - optimum) of one run."""
    _, (name, options, population), budget, fname, dim, seed = job
    f = get_function(fname)
    opt = make_optimizer(name, f.bounds(dim), population=population, budget=budget,
                         rng=np.random.default_rng(seed), **options)
    while opt.stop() is None:
        x = opt.ask()
        opt.tell(x, f(x))
    return opt.best_value - f.optimum_value(dim)


def run_all(configs: dict[str, Config], problems: Sequence[tuple[str, int]], seeds: int,
            budget: int, workers: int) -> Results:
    jobs = [(lab, cfg, budget, f, d, s) for lab, cfg in configs.items()
            for f, d in problems for s in range(seeds)]
    with ProcessPoolExecutor(workers) as ex:
        errors = list(ex.map(run_one, jobs, chunksize=4))
    results: dict[tuple[str, str, int], list[float]] = {}
    for job, e in zip(jobs, errors, strict=True):
        results.setdefault((job[0], job[3], job[4]), []).append(e)
    return {k: np.array(v) for k, v in results.items()}


def overhead_us(config: Config, budget: int, dim: int = 10, repeats: int = 3) -> float:
    """Median optimizer time (ask + tell, not the objective) per 20 evaluations, microseconds."""
    name, options, population = config
    f = get_function("sphere")
    times = []
    for seed in range(repeats):
        opt = make_optimizer(name, f.bounds(dim), population=population, budget=budget,
                             rng=np.random.default_rng(seed), **options)
        spent = 0.0
        while opt.stop() is None:
            t0 = time.perf_counter()
            x = opt.ask()
            spent += time.perf_counter() - t0
            y = f(x)
            t0 = time.perf_counter()
            opt.tell(x, y)
            spent += time.perf_counter() - t0
        times.append(spent / (budget / 20) * 1e6)
    return float(np.median(times))


def fmt(v: float) -> str:
    return f"{v:.3g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.1e}"


def cell(errors: np.ndarray) -> str:
    q1, med, q3 = np.percentile(errors, [25, 50, 75])
    return f"{fmt(med)} ({fmt(q3 - q1)})"


def table(results: dict[tuple[str, str, int], np.ndarray], labels: Sequence[str],
          problems: Sequence[tuple[str, int]]) -> list[str]:
    lines = ["| function | d | " + " | ".join(labels) + " |",
             "|---|---:|" + "---:|" * len(labels)]
    for fname, dim in problems:
        row = [cell(results[(lab, fname, dim)]) for lab in labels]
        best = min(np.median(results[(lab, fname, dim)]) for lab in labels)
        row = [f"**{c}**" if np.median(results[(lab, fname, dim)]) == best else c
               for c, lab in zip(row, labels, strict=True)]
        lines.append(f"| {fname} | {dim} | " + " | ".join(row) + " |")
    return lines


def record(results: dict[tuple[str, str, int], np.ndarray], labels: Sequence[str],
           problems: Sequence[tuple[str, int]], me: str = "tgpso", rank: bool = True) -> list[str]:
    """TGPSO's wins/ties/losses (two-sided Mann-Whitney, p < 0.05) and mean rank of medians."""
    lines = ["| | " + " | ".join(labels) + " |", "|---|" + "---:|" * len(labels)]
    wtl = []
    for lab in labels:
        w = t = loss = 0
        for f, d in problems:
            a, b = results[(me, f, d)], results[(lab, f, d)]
            p = 1.0 if lab == me else stats.mannwhitneyu(a, b).pvalue
            if p >= 0.05:
                t += 1
            elif np.median(a) < np.median(b):
                w += 1
            else:
                loss += 1
        wtl.append(f"{w}/{t}/{loss}")
    lines.append(f"| {me} win/tie/loss vs | " + " | ".join(wtl) + " |")
    if rank:
        ranks = np.array([stats.rankdata([np.median(results[(lab, f, d)]) for lab in labels])
                          for f, d in problems]).mean(axis=0)
        lines.append("| mean rank (1 = best) | " + " | ".join(f"{r:.2f}" for r in ranks) + " |")
    return lines


def report(res: Results, configs: dict[str, Config], main_labels: list[str],
           problems: Sequence[tuple[str, int]], args: argparse.Namespace) -> list[str]:
    out = [f"Error = best value - optimum after {args.budget} evaluations (population "
           f"{args.population}), median (IQR) over {args.seeds} seeds; bold = best median.", ""]
    out += [*table(res, main_labels, problems), ""]
    if "tgpso" in main_labels:
        out += [*record(res, main_labels, problems), ""]
    variants = [lab for lab in configs if lab not in main_labels]
    if variants:
        out += ["Variants (same protocol):", "", *table(res, variants, problems), ""]
        if "tgpso" in main_labels:
            out += [*record(res, variants, problems, rank=False), ""]
    out += ["Optimizer overhead per iteration of 20 evaluations (ask + tell, objective "
            "excluded), 10-D, median of 3 runs:", "", "| optimizer | microseconds |", "|---|---:|"]
    out += [f"| {lab} | {overhead_us(cfg, args.budget):.0f} |" for lab, cfg in configs.items()]
    return out


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--budget", type=int, default=600)
    p.add_argument("--population", type=int, default=20)
    p.add_argument("--dims", type=int, nargs="+", default=[3, 10])
    p.add_argument("--functions", nargs="+", default=list(FUNCTIONS))
    p.add_argument("--algorithms", nargs="+", default=list(available_optimizers()))
    p.add_argument("--no-variants", action="store_true")
    p.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    p.add_argument("--save", metavar="FILE", help="also write every run's error as JSON")
    args = p.parse_args(argv)
    configs: dict[str, Config] = {a: (a, {}, args.population) for a in args.algorithms}
    if not args.no_variants:
        configs |= {lab: (n, o, pop or args.population) for lab, (n, o, pop) in VARIANTS.items()
                    if n in args.algorithms}
    problems = [(f, d) for f in args.functions for d in args.dims]
    t0 = time.perf_counter()
    res = run_all(configs, problems, args.seeds, args.budget, args.workers)
    if args.save:
        rows = [{"label": k[0], "function": k[1], "dim": k[2], "errors": v.tolist()}
                for k, v in res.items()]
        with open(args.save, "w") as fh:
            json.dump({"budget": args.budget, "population": args.population, "runs": rows}, fh)
    out = report(res, configs, list(args.algorithms), problems, args)
    out.append(f"\n(wall time {time.perf_counter() - t0:.0f} s, {args.workers} workers, "
               f"numpy {np.__version__}, python {sys.version.split()[0]})")
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
