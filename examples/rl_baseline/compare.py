"""Walk the trained policy, the adaptive controller and every fixed table gait on the same
courses, scored alike by the course task; write the comparison.

    python examples/rl_baseline/compare.py

Courses (``COURSES``): two held out, one with ``wet-loam`` (a soil the policy never saw in
training; the built-in soil gait table's clay gait was optimised on it, so it is not held out
from the adaptive controller), one with ``clayey-soil`` (in neither the training pool nor any
gait table: held out from every strategy), and one with ``dry-sand`` (a training soil, for
reference).  On each, on one settled
simulator: ``rl-policy`` (``rl_policy.PolicyController`` from the committed policy),
``adaptive`` (the default gait table of the course's ground family and the robot-sensing
thresholds: ``tgpso course``'s default), and the rivals of ``tgpso course --compare``: the
paper's fixed gait and each class's table gait walked everywhere.  ``best_fixed`` names the
single gait with the highest mean reward among those that finished (any, if none did).

Writes ``comparison.json`` and ``comparison.csv`` to ``--out`` (default docs/results/rl/).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from rl_policy import RESULTS, PolicyController
from train import HELD_OUT, TRAIN_GROUNDS, revision

from tgpso.control.adaptive import AdaptiveController, AdaptiveSettings
from tgpso.control.protocol import error_line
from tgpso.control.thresholds import robot_thresholds
from tgpso.ground.courses import parse_course
from tgpso.tasks.course import CourseSettings, course_simulator, walk_controller
from tgpso.tasks.course_records import comparison_row
from tgpso.tasks.course_strategies import default_table, has_soil, walk_rivals

COURSES = ((f"rock:2,{HELD_OUT}:3,rock:2", "held-out"),
           ("rock:2,clayey-soil:3,rock:2", "held-out"),
           ("rock:2,dry-sand:3,rock:2", "training"))
if not set(TRAIN_GROUNDS).isdisjoint({HELD_OUT, "clayey-soil"}):
    raise AssertionError("a held-out soil is a training ground")
COLUMNS = ("course", "split", "strategy", "finished", "fell", "time_s", "distance_m", "cot",
           "mean_reward", "classification_accuracy", "wall_s")


def compare_on(spec: str, split: str, policy: PolicyController) -> list[dict[str, Any]]:
    """Every strategy's row on the course ``spec``."""
    course, settings = parse_course(spec), CourseSettings()
    table = default_table(course)
    adaptive = AdaptiveSettings(robot_thresholds(has_soil(course)))
    rows = []
    with course_simulator(course, settings) as sim:
        if sim.settle_failure:
            raise SystemExit(f"compare: the robot cannot stand on {spec}: {sim.settle_failure}")
        walks = []
        for name, controller in (("rl-policy", policy),
                                 ("adaptive", AdaptiveController(table, adaptive))):
            try:
                walks.append(walk_controller(sim, course, controller, settings, name))
            except ValueError as exc:  # a walk without signals: a recorded failure
                rows.append({"course": spec, "split": split, "strategy": name,
                             "finished": False, "fell": True, "failure": error_line(exc)})
        walks += walk_rivals(sim, course, table, adaptive, settings, "adaptive")
    for r in walks:
        row = comparison_row(r)
        rows.append({"course": spec, "split": split, **row, "failure": r.failure,
                     "wall_s": round(r.wall_s, 1)})
    return rows


def best_fixed(rows: list[dict[str, Any]]) -> str:
    """The single-gait rival with the highest mean reward among those that finished."""
    fixed = [r for r in rows if r["strategy"] == "fixed" or r["strategy"].endswith("-optimum")]
    pool = [r for r in fixed if r["finished"]] or fixed
    return str(max(pool, key=lambda r: r.get("mean_reward", float("-inf")))["strategy"])


def markdown_table(courses: list[dict[str, Any]]) -> str:
    """The README's table of ``comparison.json``'s courses (a failed walk's numbers: -)."""
    lines = ["| course | split | strategy | finished | fell | time (s) | COT | mean reward "
             "| detection accuracy |", "|---|---|---|---|---|---|---|---|---|"]
    for c in courses:
        for r in c["rows"]:
            name = r["strategy"] + (" (best fixed)" if r["strategy"] == c["best_fixed"] else "")
            nums = [f"{r[k]:{f}}" if k in r else "-" for k, f in
                    (("time_s", ".2f"), ("cot", ".3f"), ("mean_reward", ".4f"),
                     ("classification_accuracy", ".2f"))]
            lines.append(f"| `{c['course']}` | {c['split']} | {name} | "
                         f"{'yes' if r['finished'] else 'no'} | {'yes' if r['fell'] else 'no'} | "
                         + " | ".join(nums) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policy", type=Path, default=RESULTS,
                   help="folder of policy.zip and obs_normalization.json (train.py's --out)")
    p.add_argument("--out", type=Path, default=RESULTS)
    args = p.parse_args(argv)
    code_revision = revision()
    policy = PolicyController(args.policy / "policy.zip", args.policy / "obs_normalization.json")
    courses = []
    for spec, split in COURSES:
        rows = compare_on(spec, split, policy)
        courses.append({"course": spec, "split": split, "best_fixed": best_fixed(rows),
                        "rows": rows})
        for r in rows:
            print(f"{spec:28s} {r['strategy']:14s} finished {r['finished']!s:5s} "
                  f"fell {r['fell']!s:5s} time {r.get('time_s', float('nan')):7.2f} s "
                  f"COT {r.get('cot', float('nan')):6.3f} reward "
                  f"{r.get('mean_reward', float('nan')):.4f}")
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    (out / "comparison.json").write_text(json.dumps({
        "git_revision": code_revision, "policy": "policy.zip",
        "train_grounds": list(TRAIN_GROUNDS),
        "held_out": [HELD_OUT, "clayey-soil"], "best_fixed_rule": best_fixed.__doc__,
        "courses": courses},
        indent=1) + "\n")
    with (out / "comparison.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(r for c in courses for r in c["rows"])
    print(markdown_table(courses))
    print(f"-> {out / 'comparison.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
