"""Is dt = 1 ms small enough?  The time-step convergence check on every reference ground.

For each terrain, the first ``--gaits`` walking gaits of a seeded Latin-hypercube sample of the
box are evaluated at 2 dt, dt, dt/2 and dt/4 (``tgpso convergence``, one Evaluator per step);
per metric the largest and median change per halving, the observed order and the Richardson
error at dt, with PASS/FAIL against ``ConvergenceTargets`` (COT 1 %, reward 0.001 absolute,
speed, sigma_z and sinkage 0.5 % per halving at the base step).  The soil grounds are scored
with the soil thresholds (as ``--thresholds true-soil``), the Table 1 grounds with the calibrated
ones.  Prints and writes docs/timestep-convergence.md (and, with --json, the whole record).

    python benchmarks/timestep_convergence.py [--gaits 60] [--seed 0] [--workers 2]
        [--terrains rock,sand,clay,dry-sand,wet-loam] [--dt 0.001]
        [--out docs/timestep-convergence.md] [--json docs/timestep-convergence.json]
    python benchmarks/timestep_convergence.py --from-json docs/timestep-convergence.json.gz
"""

from __future__ import annotations

import argparse
import gzip
import json
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from tgpso.cli.common import dumps
from tgpso.cli.convergence import HEADER, summary_rows
from tgpso.experiments.timestep_convergence import (
    ABSOLUTE_METRICS,
    ConvergenceTargets,
    change,
)
from tgpso.experiments.timestep_convergence_run import STEPS, ConvergenceConfig, run_convergence
from tgpso.ground import resolve_terrain
from tgpso.model.scene import PhysicsSettings
from tgpso.provenance import versions
from tgpso.results.files import write_atomic
from tgpso.tasks import EvaluatorSettings
from tgpso.terrain.thresholds import CALIBRATED_THRESHOLDS, SOIL_THRESHOLDS

TERRAINS = "rock,sand,clay,dry-sand,wet-loam"
TARGETED = tuple(ConvergenceTargets().as_dict())


def settings_for(terrain: str, dt_s: float) -> EvaluatorSettings:
    """Soil thresholds on a ground that computes its own forces, calibrated ones otherwise."""
    soil = not resolve_terrain(terrain).uses_rigid_contact
    return replace(EvaluatorSettings(thresholds=SOIL_THRESHOLDS if soil else
                                     CALIBRATED_THRESHOLDS),
                   physics=PhysicsSettings(timestep_s=dt_s))


def _table(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header),
            *("| " + " | ".join(r) + " |" for r in rows)]


def _verdict(value: bool | None) -> str:
    return {True: "PASS", False: "**FAIL**", None: "n/a"}[value]


def overview(records: dict[str, dict[str, Any]]) -> list[str]:
    rows = []
    for name, rec in records.items():
        sm, st = rec["summary"], rec["settings"]
        unstable = sm["unstable_2dt"]
        rows.append((
            name, st["evaluator"]["thresholds"]["source"].split(":")[0],
            f"{sm['n_used']} / {sm['n_selected']} ({st['candidates_evaluated']} screened)",
            ", ".join(f"{n} {why}" for why, n in sm["dropped"].items()) or "none",
            f"{unstable['n']}" if unstable["run"] else "not run",
            *(_verdict(sm["metrics"][m]["pass"]) for m in TARGETED),
            _verdict(sm["pass"]),
            f"{sm['sensitive']['n']}",
            _verdict(sm["sensitive"]["well_posed"]["pass"]),
        ))
    return _table(("terrain", "thresholds", "gaits kept / walking", "dropped",
                   "unstable at 2 dt", *TARGETED, "all", "sensitive gaits",
                   "all, well-posed gaits"), rows)


def over_target(record: dict[str, Any], skip_flips: bool = False) -> dict[str, int]:
    """Per target metric, how many kept gaits change by more than its target at dt -> dt/2
    (``skip_flips``: leaving out the gaits whose violated constraints differ there)."""
    limits = ConvergenceTargets().as_dict()
    counts = dict.fromkeys(limits, 0)
    for g in record["gaits"]:
        if g["dropped"] is not None or (skip_flips and g.get("constraint_flip")):
            continue
        a, b = g["values"]["dt"], g["values"]["dt/2"]
        for m, limit in limits.items():
            if change(a[m], b[m], m in ABSOLUTE_METRICS) > limit:
                counts[m] += 1
    return counts


def exceedances(records: dict[str, dict[str, Any]]) -> list[str]:
    rows = []
    for name, rec in records.items():
        flips = rec["summary"].get("constraint_flips")
        rows.append((name, str(rec["summary"]["n_used"]),
                     *(str(n) for n in over_target(rec).values()),
                     "n/a" if flips is None else str(flips),
                     "n/a" if flips is None else str(over_target(rec, True)["reward"])))
    return _table(("terrain", "gaits kept", *(f"{m} over target" for m in TARGETED),
                   "constraint flips (dt vs dt/2)", "reward over target, flips left out"), rows)


def section(name: str, record: dict[str, Any], wall_s: float | None) -> list[str]:
    sens = record["summary"]["sensitive"]
    well = sens["well_posed"]
    by = ", ".join(f"{m} in {n}" for m, n in sens["by_metric"].items()) or "none"
    return [f"### {name}", "", "All kept gaits:", "",
            *_table(HEADER, summary_rows(record["summary"])), "",
            f"Sensitive gaits: {sens['n']} (a {sens['perturbation']:g} relative change of L "
            f"moves, at the base step, by more than the target: {by}).  The "
            f"{well['n_used']} well-posed gaits:", "",
            *_table(HEADER, summary_rows(well)), "",
            *([f"Wall time {wall_s:.0f} s.", ""] if wall_s is not None else [])]


def report(records: dict[str, dict[str, Any]], args: argparse.Namespace,
           elapsed: dict[str, float | None]) -> str:
    v = next(iter(records.values()))["settings"]["versions"] if records else versions()
    dts = ", ".join(f"{k} = {args.dt * f * 1e3:g} ms" for k, f in STEPS.items())
    lines = [
        "# Time-step convergence", "",
        f"Made by `python benchmarks/timestep_convergence.py --gaits {args.gaits} --seed "
        f"{args.seed} --terrains {args.terrains} --dt {args.dt:g}` (tgpso {v['tgpso']}, "
        f"MuJoCo {v['mujoco']}, revision {v['git_revision']}; terrain presets "
        f"v{v['terrain_presets']}, soil presets v{v['soil_presets']}, reward constants "
        f"v{v['reward_constants']}).  Re-run one terrain with `tgpso convergence --terrain T "
        f"--gaits {args.gaits} --seed {args.seed}` (add `--thresholds true-soil` on a soil).", "",
        f"Steps compared: {dts}.  Gaits: the first {args.gaits} walking gaits (not failed, "
        "speed > 0.1 m/s at the base step) of a seeded Latin-hypercube sample of the box (the "
        "same candidates on every terrain).  A change per halving is |x(h/2) - x(h)| / |x(h/2)| "
        "(the reward: absolute); the order p = log2(|x(dt) - x(dt/2)| / |x(dt/2) - x(dt/4)|) "
        "and the Richardson error at dt (x(dt) - x*) / |x*| are over the gaits whose "
        "differences shrink monotonically.  A gait that fails at dt/2 or dt/4 is dropped (its "
        "reason counted); one that fails at 2 dt only leaves the 2 dt -> dt column.  Targets "
        "(largest dt -> dt/2 change over the gaits): COT 1 %, reward 0.001, speed, sigma_z "
        "and sinkage 0.5 %.  Every gait also walks a twin with its step length changed by "
        "1e-6 (relative) at the base step; a gait whose twin moves a target metric by more "
        "than its target is *sensitive*: its parameters do not determine that metric to the "
        "target's precision at any step, so the targets are also checked over the others.",
        "",
        "## Overview", "", *overview(records), "",
        "How many gaits miss each target (dt -> dt/2 change above it):", "",
        *exceedances(records), "",
        "## Per terrain (largest / median over the kept gaits)", "",
    ]
    for name, rec in records.items():
        lines += section(name, rec, elapsed[name])
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gaits", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--terrains", default=TERRAINS)
    ap.add_argument("--dt", type=float, default=PhysicsSettings().timestep_s,
                    help="base time step in seconds (default: the project default)")
    ap.add_argument("--workers", type=int, default=2, help="rollout threads")
    ap.add_argument("--out", type=Path, default=Path("docs/timestep-convergence.md"))
    ap.add_argument("--json", type=Path, default=None, help="also write the whole record")
    ap.add_argument("--from-json", type=Path, default=None, metavar="FILE",
                    help="rewrite the report from a record --json wrote (plain or .gz), "
                         "simulating nothing")
    args = ap.parse_args()
    records: dict[str, dict[str, Any]] = {}
    elapsed: dict[str, float | None] = {}
    if args.from_json is not None:
        opener = gzip.open if args.from_json.suffix == ".gz" else open
        with opener(args.from_json, "rt", encoding="utf-8") as fh:
            records = json.load(fh)["terrains"]
        first = next(iter(records.values()))["settings"]
        args.gaits, args.seed, args.dt = first["gaits"], first["seed"], first["base_dt_s"]
        args.terrains = ",".join(records)
        text = report(records, args, dict.fromkeys(records))
        write_atomic(args.out, text)
        print(text)
        return
    for name in args.terrains.split(","):
        start = time.perf_counter()
        config = ConvergenceConfig(args.gaits, args.seed, settings_for(name, args.dt))
        records[name] = run_convergence(resolve_terrain(name), config, nthread=args.workers)
        elapsed[name] = time.perf_counter() - start
        print(f"{name}: {elapsed[name]:.0f} s, all targets "
              f"{_verdict(records[name]['summary']['pass'])}", flush=True)
    text = report(records, args, elapsed)
    write_atomic(args.out, text)
    if args.json is not None:
        write_atomic(args.json, dumps({"terrains": records}) + "\n")
    print(text)


if __name__ == "__main__":
    main()
