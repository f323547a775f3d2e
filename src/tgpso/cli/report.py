"""`tgpso report RESULTS_DIR --out DIR`: every table, figure and sentence of a results folder's
report, recomputed from its compact per-run data (compare.json, data/, cross_terrain.csv)."""

from __future__ import annotations

import argparse
from pathlib import Path

from tgpso.cli.common import UsageError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report", help="recompute a results folder's tables, figures and report",
        description="Recompute every table, figure and sentence of a compare or reproduce "
        "results folder's report from its data alone.")
    p.add_argument("results", type=Path, metavar="RESULTS_DIR",
                   help="a folder written by tgpso reproduce or compare (holding data/)")
    p.add_argument("--out", type=Path, default=None,
                   help="where to write the report (default: RESULTS_DIR itself)")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from tgpso.analysis import write_report
    from tgpso.optim import MissingDependencyError

    _refuse_unfinished(args.results)
    try:
        written = write_report(args.results, args.out)
    except MissingDependencyError as exc:
        raise UsageError(str(exc)) from None
    print(f"report: {written['report']}")
    return 0


def _refuse_unfinished(root: Path) -> None:
    """A comparison whose runs are not all finished has no data/ yet: say how far it got."""
    import json

    if (root / "data").is_dir() or not (root / "runs").is_dir():
        return
    try:
        meta = json.loads((root / "compare.json").read_text(encoding="utf-8"))
        total = len(meta["terrains"]) * len(meta["algorithms"]) * len(meta["seeds"])
    except (OSError, ValueError, KeyError, TypeError):
        return  # not a comparison we can count: the data loader's own error follows
    done = sum(1 for _ in (root / "runs").glob("*/*/seed*/result.json"))
    if done < total:
        raise UsageError(f"{root} is a comparison still running or interrupted ({done} of "
                         f"{total} runs finished; its data/ is written when all are): finish "
                         "it with the command that started it and --resume")
