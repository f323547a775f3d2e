"""`tgpso sensitivity --terrain T (--landscape DIR | --gait L,H,f)`: how much a soil's optimum
moves with the parameters nobody measured (Janosi K, the unloading stiffness k_u, the foot pad
radius): each at the low and the high end of its plausible range, the nominal gait evaluated
there and re-optimised locally, and the band of the re-optimised reward."""

from __future__ import annotations

import argparse
import shlex
import time
from pathlib import Path
from typing import Any

from tgpso.cli.common import (
    UsageError,
    add_sim_options,
    dumps,
    evaluator_settings,
    parse_gait,
)
from tgpso.cli.outputs import check_out_folder
from tgpso.landscape.sensitivity import PARAMETERS, parse_parameters, soil_of, text_table
from tgpso.landscape.sensitivity_run import (
    DEFAULT_BUDGET,
    DEFAULT_STEPS,
    NominalOptimum,
    SensitivityConfig,
    finish_summary,
    nominal_from_landscape,
    run_sensitivity,
    write_sensitivity,
)
from tgpso.terrain.threshold_sets import Classifies, deprecated_alias

_SIM_DEFAULTS = {"dt": 0.001, "walk_s": None, "thresholds": "true-table1",
                 "weights_from": "detected", "swing_profile": "body-cycloid",
                 "sinkage_reference": "surface"}
"""add_sim_options' defaults: the command written to README.md names the others."""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "sensitivity", help="a soil optimum's band over its unmeasured parameters",
        description="Take a soil's nominal optimum (a landscape folder's best, or a given gait) "
        "and, for Janosi's K, the unloading-reloading stiffness k_u and the foot pad radius, "
        "each at the low and the high end of its plausible range, evaluate the nominal gait "
        "there and re-optimise it (bounded Nelder-Mead from it, an exact budget of "
        "simulations); report every variant and the band (min-max) of the re-optimised reward "
        "beside the nominal.")
    p.add_argument("--terrain", required=True, metavar="T",
                   help="a soil preset (see `tgpso terrains`) or a bekker-wong terrain .toml")
    start = p.add_mutually_exclusive_group(required=True)
    start.add_argument("--landscape", type=Path, metavar="DIR",
                       help="a finished `tgpso landscape` folder of T: start from its optimum "
                            "(made with the same simulation options)")
    start.add_argument("--gait", metavar="L,H,f", help="start from this gait instead")
    p.add_argument("--budget", type=int, default=DEFAULT_BUDGET, metavar="N",
                   help=f"simulations each variant's polish may spend, beside the nominal "
                        f"gait's one (default {DEFAULT_BUDGET}; 0: no polish)")
    p.add_argument("--parameters", default=",".join(PARAMETERS), metavar="LIST",
                   help=f"which to vary, a subset of {','.join(PARAMETERS)} (default: all)")
    p.add_argument("--workers", type=int, default=1,
                   help="worker processes, one variant each at a time (default 1; any number "
                        "gives the same results)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="write sensitivity.json and README.md there")
    p.add_argument("--json", action="store_true", help="print everything as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress display (stderr)")
    add_sim_options(p)
    p.set_defaults(handler=run)


def _soil(text: str) -> Any:
    from tgpso.ground import resolve_terrain

    try:
        terrain = resolve_terrain(text)
    except (ValueError, OSError) as exc:
        raise UsageError(f"--terrain: {exc}") from None
    return soil_of(terrain)


def command_line(args: argparse.Namespace) -> str:
    """The command that reproduces this run (simulation options only where not default)."""
    words = ["tgpso", "sensitivity", "--terrain", args.terrain]
    if args.landscape is not None:
        words += ["--landscape", str(args.landscape)]
    else:
        words += ["--gait", args.gait]
    words += ["--budget", str(args.budget)]
    if parse_parameters(args.parameters) != PARAMETERS:
        words += ["--parameters", ",".join(parse_parameters(args.parameters))]
    for name, default in _SIM_DEFAULTS.items():
        value = getattr(args, name)
        same = name == "thresholds" and deprecated_alias(value, Classifies.TRUE_SINKAGE) == default
        if value != default and not same:  # an old name is written as it was typed
            words += [f"--{name.replace('_', '-')}", str(value)]
    if args.out is not None:
        words += ["--out", str(args.out)]
    return shlex.join(words)


def run(args: argparse.Namespace) -> int:
    if args.workers < 1:
        raise UsageError(f"--workers must be >= 1, got {args.workers}")
    soil = _soil(args.terrain)
    settings = evaluator_settings(args)
    parameters = parse_parameters(args.parameters)
    if args.budget < 0:
        raise UsageError(f"--budget must be >= 0, got {args.budget}")
    check_out_folder(args.out, "--out")
    if args.landscape is not None:
        nominal = nominal_from_landscape(args.landscape, soil, settings)
    else:
        gait = parse_gait(args.gait).as_tuple()
        nominal = NominalOptimum(gait, DEFAULT_STEPS, {"given": list(gait)})  # type: ignore[arg-type]
    config = SensitivityConfig(terrain=soil, gait=nominal.gait, evaluator=settings,
                               budget=args.budget, parameters=parameters, steps=nominal.steps)
    from tgpso.cli.progress import overall_bar

    start = time.perf_counter()
    with overall_bar(None, "sensitivity", args.quiet or args.json) as bar:
        summary = run_sensitivity(config, workers=args.workers, progress=bar.update_to)
    summary = finish_summary(summary, nominal, command_line(args))
    if args.out is not None:
        write_sensitivity(args.out, summary)
    if args.json:
        print(dumps({**summary, "out": None if args.out is None else str(args.out)}))
    else:
        print(text_table(summary))
        where = f"; files in {args.out}" if args.out is not None else ""
        print(f"{summary['evaluations']} evaluations in {time.perf_counter() - start:.0f} s"
              f"{where}")
    return 0
