"""`tgpso calibrate`: sinkage thresholds from the reference terrains, optionally with a survey
of the search box that the reward's normalisation constants are read from."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from tgpso.cli.common import UsageError, add_sim_options, dumps, evaluator_settings
from tgpso.cli.flags import at_least
from tgpso.cli.outputs import check_out_file
from tgpso.experiments.calibration import (
    calibrate_thresholds,
    classification_accuracy,
    suggested_constants,
    summarise_survey,
    survey_box,
)
from tgpso.provenance import versions
from tgpso.reward import DEFAULT_CONSTANTS
from tgpso.terrain.classify import PAPER_THRESHOLDS
from tgpso.terrain.thresholds import thresholds_to_dict, write_thresholds


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "calibrate", help="set sinkage thresholds from the reference terrains",
        description="Walk the fixed gait on a rock, a sand and a clay reference terrain and set "
        "the sinkage thresholds between their classes; optionally survey the search box for "
        "the reward's normalisation constants and the thresholds' accuracy.")
    p.add_argument("--out", type=Path, help="write the thresholds to this JSON file "
                   "(use it with --thresholds FILE)")
    p.add_argument("--survey", type=int, default=0, metavar="N",
                   help="also evaluate N Latin-hypercube gaits on each reference terrain and "
                        "report metric percentiles, suggested reward constants and the "
                        "thresholds' classification accuracy")
    p.add_argument("--seed", type=int, default=0, help="seed of the survey sample")
    p.add_argument("--references", default="rock,sand,clay", metavar="ROCK,SAND,CLAY",
                   help="the terrain standing for each class, in that order (default "
                        "rock,sand,clay; e.g. rock,dry-sand,wet-loam for soils)")
    p.add_argument("--workers", type=int, default=2, help="rollout threads (default 2)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_sim_options(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    at_least(args.survey, 0, "--survey")
    at_least(args.workers, 1, "--workers")
    at_least(args.seed, 0, "--seed")
    # .json: the only thresholds file --thresholds reads; its folder must exist (no mkdir)
    check_out_file(args.out, "--out", suffixes=(".json",), make_parents=False)
    settings = evaluator_settings(args)
    references = [t.strip() for t in args.references.split(",")]
    if len(references) != 3 or not all(references):
        raise UsageError(f"--references: expected three terrains ROCK,SAND,CLAY, got "
                         f"{args.references!r}")
    thresholds, refs = calibrate_thresholds(settings, nthread=args.workers,
                                            references=references)
    record: dict[str, Any] = {"thresholds": thresholds_to_dict(thresholds, refs),
                              "versions": versions()}
    if args.survey:
        survey = survey_box(args.survey, args.seed, settings, terrains=references,
                            nthread=args.workers)
        summary = summarise_survey(survey)
        record["survey"] = {"n_gaits": args.survey, "seed": args.seed, "terrains": summary}
        record["classification_accuracy"] = classification_accuracy(survey, thresholds)
        record["paper_literal_accuracy"] = classification_accuracy(survey, PAPER_THRESHOLDS)
        record["suggested_constants"] = suggested_constants(summary)
        record["frozen_constants"] = DEFAULT_CONSTANTS.__dict__
    if args.out:
        write_thresholds(args.out, thresholds, refs)
    if args.json:
        print(dumps(record))
        return 0
    print("reference sinkage (fixed gait): " + ", ".join(
        f"{k} {v * 1e3:.4f} mm" for k, v in refs.items()))
    print(f"thresholds: sand >= {thresholds.sand_m * 1e3:.4f} mm, "
          f"clay >= {thresholds.clay_m * 1e3:.4f} mm")
    if args.survey:
        acc = record["classification_accuracy"]
        print("classification accuracy over the survey: " + ", ".join(
            f"{k} {v:.1%}" for k, v in acc.items()))
        print("suggested constants: " + ", ".join(
            f"{k} {v:.4g}" for k, v in record["suggested_constants"].items()))
        print(f"frozen constants (version {DEFAULT_CONSTANTS.version}): sigma_max_m "
              f"{DEFAULT_CONSTANTS.sigma_max_m:g}, cot_min {DEFAULT_CONSTANTS.cot_min:g}, "
              f"cot_max {DEFAULT_CONSTANTS.cot_max:g}")
    if args.out:
        print(f"wrote {args.out}")
    return 0
