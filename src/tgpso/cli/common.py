"""Helpers shared by the sub-commands: input parsing with one-line errors, JSON output."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any


class UsageError(Exception):
    """Bad command-line input: reported as one line, exit status 2."""


def parse_floats(text: str, count: int, what: str) -> tuple[float, ...]:
    """Parse ``count`` comma-separated finite numbers, or raise UsageError naming ``what``."""
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != count:
        raise UsageError(f"{what}: expected {count} comma-separated numbers, got {text!r}")
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        raise UsageError(f"{what}: {text!r} is not {count} numbers") from None
    if not all(math.isfinite(v) for v in values):
        raise UsageError(f"{what}: values must be finite, got {text!r}")
    return values


def parse_gait(text: str, flag: str = "--gait") -> Any:
    """``L,H,f`` -> GaitParams inside the search box, or UsageError naming ``flag`` and the
    bound it crosses."""
    from tgpso.gait.params import GaitParams

    values = parse_floats(text, 3, f"{flag} L,H,f")
    try:
        return GaitParams.from_tuple(values)
    except ValueError as exc:
        raise UsageError(f"{flag}: {str(exc).removeprefix('gait: ')}") from None


def dumps(obj: Any) -> str:
    """JSON text of ``obj`` with NumPy values converted and non-finite floats as null."""
    from tgpso.results.files import to_jsonable

    return json.dumps(to_jsonable(obj), indent=2, sort_keys=False)


def terrain_arg(text: str) -> Any:
    """argparse type: a preset name or a .toml path -> GroundModel (one-line errors)."""
    from tgpso.ground import resolve_terrain

    try:
        return resolve_terrain(text)
    except (ValueError, OSError) as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_sim_options(p: argparse.ArgumentParser) -> None:
    """Options shared by every command that simulates."""
    g = p.add_argument_group("simulation")
    g.add_argument("--dt", type=float, default=0.001, metavar="S",
                   help="physics time step in seconds (default 0.001)")
    g.add_argument("--walk-s", type=float, default=None, metavar="S",
                   help="protocol 1: every gait walks S seconds (the protocol of results made "
                        "before version 2); default: each gait walks its ramp-in cycle plus "
                        "whole measured cycles lasting at least 3 s (protocol 2)")
    g.add_argument("--thresholds", default="true-table1", metavar="SET",
                   help="thresholds on the true stance sinkage: true-table1 (default; "
                        "calibrated on Table 1 rock / sand / clay), true-soil (on rock / "
                        "dry-sand / wet-loam), true-paper-m, true-paper-mm (the paper's "
                        "values read as metres / millimetres), or a JSON file written by "
                        "`tgpso calibrate`")
    g.add_argument("--weights-from", choices=("detected", "true"), default="detected",
                   help="reward weights of the detected terrain class (default) or of the "
                        "simulated terrain")
    g.add_argument("--swing-profile", choices=("body-cycloid", "ground-cycloid"),
                   default="body-cycloid", help="horizontal swing profile")
    g.add_argument("--sinkage-reference", choices=("surface", "touchdown", "touchdown_sample"),
                   default="surface",
                   help="sinkage measured from the undisturbed surface (default: the exact "
                        "first-contact height on elastic ground) or from the 1 kHz foot "
                        "sensor's touch-down samples (see docs/MODEL.md)")


def thresholds_from_arg(source: str, classifies: Any = None, extra: tuple[str, ...] = ()
                        ) -> Any:
    """Thresholds for ``--thresholds``: a registry set of the kind this command classifies
    (default the true stance sinkage; an old name warns on stderr, one line, and gives the
    same values) or a JSON file; one-line UsageError otherwise.  ``extra`` are the command's
    own words (they are named in the error, the caller handles them)."""
    from tgpso.terrain.threshold_sets import (
        Classifies,
        deprecated_alias,
        threshold_set,
    )
    from tgpso.terrain.thresholds import read_thresholds

    kind = Classifies.TRUE_SINKAGE if classifies is None else classifies
    new = deprecated_alias(source, kind)
    if new is not None:
        print(f"tgpso: warning: --thresholds {source} is deprecated; use {new} (the same "
              "values)", file=sys.stderr)
    if not source.endswith(".json"):
        try:
            return threshold_set(source, kind, also=extra).thresholds
        except ValueError as exc:
            raise UsageError(f"--thresholds: {exc} or a .json file") from None
    try:
        return read_thresholds(source)
    except OSError as exc:
        raise UsageError(f"--thresholds: cannot read {source}: {exc.strerror}") from None


def evaluator_settings(args: argparse.Namespace) -> Any:
    """EvaluatorSettings from the shared simulation options (ValueError -> exit 2)."""
    from tgpso.cli.flags import check_sim_flags

    check_sim_flags(args)
    from tgpso.metrics.summary import MetricsSettings
    from tgpso.model.scene import PhysicsSettings
    from tgpso.tasks import EvaluatorSettings
    from tgpso.tasks.protocol import Protocol

    return EvaluatorSettings(
        protocol=Protocol(walk_s=args.walk_s),
        metrics=MetricsSettings(sinkage_reference=args.sinkage_reference),
        physics=PhysicsSettings(timestep_s=args.dt),
        thresholds=thresholds_from_arg(args.thresholds),
        weights_from=args.weights_from,
        swing_profile=args.swing_profile,
    )


def add_executor_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("execution")
    g.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    g.add_argument("--executor", choices=("local", "ray"), default="local",
                   help="local process pool (default) or Ray")
    g.add_argument("--address", default=None,
                   help="Ray cluster to join (e.g. auto or ray://host:10001); default: local Ray")
    g.add_argument("--resume", action="store_true",
                   help="finish an interrupted run in --out (identical results)")
    g.add_argument("--quiet", action="store_true",
                   help="no progress display (by default a bar on a terminal, a line at "
                        "each quarter of the work otherwise; always on stderr)")


def check_workers(args: argparse.Namespace) -> None:
    if args.workers < 1:
        raise UsageError(f"--workers must be >= 1, got {args.workers}")
    if args.address and args.executor != "ray":
        raise UsageError("--address needs --executor ray")
