"""``--gait-family F[,F...]|all``: the gait families a search command searches (one option,
shared by optimize, compare, reproduce and landscape)."""

from __future__ import annotations

import argparse

from tgpso.cli.common import UsageError
from tgpso.experiments.family_search import parse_families
from tgpso.gait.families import FAMILY_NAMES

__all__ = ["add_family_option", "families_from_args"]


def add_family_option(p: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    p.add_argument("--gait-family", default="tripod", metavar="F[,F...]|all",
                   help=f"gait families to search: {', '.join(FAMILY_NAMES)}, a comma-separated "
                        "list or all (default tripod). With several, random search and tpe "
                        "search the family as a categorical dimension; every other method runs "
                        "once per family at an equal share of the budget and reports the best")


def families_from_args(args: argparse.Namespace) -> tuple[str, ...]:
    """The families ``--gait-family`` names, or a one-line UsageError."""
    try:
        return parse_families(args.gait_family)
    except ValueError as exc:
        raise UsageError(f"--gait-family: {str(exc).removeprefix('gait family: ')}") from None
