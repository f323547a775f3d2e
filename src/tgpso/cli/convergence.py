"""`tgpso convergence --terrain T [--gaits N] [--seed S] [--dt S] [--workers W] [--json]
[--out FILE.json]`: how much the metrics of walking gaits move when the time step halves."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from tgpso.cli.common import add_sim_options, dumps, evaluator_settings, terrain_arg
from tgpso.cli.flags import at_least
from tgpso.cli.outputs import check_out_file
from tgpso.experiments.timestep_convergence import HALVINGS, METRICS
from tgpso.experiments.timestep_convergence_run import STEPS, ConvergenceConfig, run_convergence
from tgpso.model.scene import PhysicsSettings

__all__ = ["format_summary", "register", "summary_rows"]

HEADER = ("metric", *(f"{h} max / median" for h in HALVINGS), "order p median",
          "Richardson error at dt max / median", "target", "verdict")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "convergence", help="time-step convergence of the metrics of walking gaits",
        description="Walk a Latin-hypercube sample of walking gaits at dt, dt/2, dt/4 and 2 dt "
        "and report how much each metric changes per halving of the time step, against "
        "targets.")
    p.add_argument("--terrain", required=True, type=terrain_arg,
                   help="preset name (see `tgpso terrains`) or a terrain .toml file")
    p.add_argument("--gaits", type=int, default=20, metavar="N",
                   help="walking gaits of the Latin-hypercube sample (default 20)")
    p.add_argument("--seed", type=int, default=0, help="seed of the sample (default 0)")
    p.add_argument("--workers", type=int, default=2, help="rollout threads (default 2)")
    p.add_argument("--json", action="store_true",
                   help="print everything as one JSON object instead of the table")
    p.add_argument("--out", type=Path, metavar="FILE.json",
                   help="also write everything as JSON to this file")
    p.add_argument("--quiet", action="store_true", help="no progress display on stderr")
    add_sim_options(p)
    p.set_defaults(handler=run, dt=PhysicsSettings().timestep_s)


def run(args: argparse.Namespace) -> int:
    at_least(args.gaits, 1, "--gaits")
    at_least(args.seed, 0, "--seed")
    at_least(args.workers, 1, "--workers")
    check_out_file(args.out, "--out", make_parents=False)
    config = ConvergenceConfig(args.gaits, args.seed, evaluator_settings(args))
    from tgpso.cli.progress import overall_bar

    with overall_bar(None, "convergence", args.quiet or args.json) as bar:
        record = run_convergence(args.terrain, config, nthread=args.workers,
                                 progress=bar.update_to)
    if args.out is not None:
        from tgpso.results.files import write_atomic

        write_atomic(args.out, dumps(record) + "\n")
    if args.json:
        print(dumps(record))
    else:
        print(format_summary(record))
        if args.out is not None:
            print(f"wrote {args.out}")
    return 0  # a measurement: FAIL is a finding, not an error


def _cell(value: float, relative: bool) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    if math.isinf(value):
        return "inf"
    return f"{100 * value:.3g}%" if relative else f"{value:.3g}"


def _pair(stats: dict[str, Any], relative: bool) -> str:
    if not stats["n"]:
        return "n/a"
    return f"{_cell(stats['max'], relative)} / {_cell(stats['median'], relative)}"


def _richardson(s: dict[str, Any], relative: bool) -> str:
    fitted, total = s["richardson_error_at_dt"]["n"], sum(s["richardson_status"].values())
    text = _pair(s["richardson_error_at_dt"], relative)
    return text if fitted == total else f"{text} ({fitted} of {total} gaits)"


def summary_rows(summary: dict[str, Any]) -> list[tuple[str, ...]]:
    """One row of text cells per metric, in the order of ``HEADER``."""
    rows = []
    for metric in METRICS:
        s = summary["metrics"][metric]
        relative = s["change"] == "relative"
        p = s["order_p"]["median"]
        verdict = {True: "PASS", False: "FAIL", None: "n/a" if s["target"] else ""}[s["pass"]]
        rows.append((
            metric,
            *(_pair(s["halvings"][h], relative) for h in HALVINGS),
            "n/a" if p is None or math.isnan(p) else f"{p:.2f} (n={s['order_p']['n']})",
            _richardson(s, relative),
            "" if s["target"] is None else _cell(s["target"], relative),
            verdict,
        ))
    return rows


def _ms(dt: float | None) -> str:
    return "-" if dt is None else f"{dt * 1e3:g}"


def format_summary(record: dict[str, Any]) -> str:
    """The readable report of one check: what ran, what was dropped, the table, the verdict."""
    st, sm = record["settings"], record["summary"]
    steps = st["timesteps_s"]
    unstable = sm["unstable_2dt"]
    lines = [
        f"time-step convergence on {st['terrain']}: {sm['n_selected']} walking gaits of "
        f"{st['gaits']} asked (seed {st['seed']}, {st['candidates_evaluated']} candidates "
        f"screened at the base step, walking = not failed and speed > "
        f"{st['walking_speed_mps']:g} m/s)",
        f"base dt {_ms(st['base_dt_s'])} ms; compared at " + ", ".join(
            f"{k} = {_ms(steps[k])} ms" for k in STEPS if steps[k] is not None),
        f"kept {sm['n_used']} of {sm['n_selected']}; dropped: " + (", ".join(
            f"{n} {why}" for why, n in sm["dropped"].items()) or "none"),
        (f"unstable at 2 dt: {unstable['n']} of {sm['n_selected']}" + (
            " (" + ", ".join(f"{n} {why}" for why, n in unstable["reasons"].items()) + ")"
            if unstable["n"] else "")) if unstable["run"] else
        "2 dt not run: above the physics settings' largest step",
        "change per halving |x(h/2) - x(h)| / |x(h/2)| (reward: absolute), over the kept gaits:",
    ]
    rows = [HEADER, *summary_rows(sm)]
    widths = [max(len(r[i]) for r in rows) for i in range(len(HEADER))]
    lines += ["  " + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
              for r in rows]
    verdict = {True: "PASS", False: "FAIL", None: "n/a (no gait kept)"}[sm["pass"]]
    lines.append(f"targets at the base dt (largest dt -> dt/2 change), all kept gaits: {verdict}")
    lines.append(f"constraint flips: {sm['constraint_flips']} of {sm['n_used']} kept gaits violate "
                 "other constraints at dt than at dt/2 (each violation costs 0.5 reward)")
    sens = sm["sensitive"]
    well = sens["well_posed"]
    lines.append(
        f"sensitive gaits: {sens['n']} of {sm['n_selected']} (a {sens['perturbation']:g} "
        "relative change of L moves " + (", ".join(
            f"{m} in {n}" for m, n in sens["by_metric"].items()) or "no target metric")
        + " by more than its target at the base step)")
    def cell(m: str) -> str:
        s = well["metrics"][m]
        return f"{m} {_pair(s['halvings']['dt->dt/2'], s['change'] == 'relative')}"

    cells = ", ".join(cell(m) for m in METRICS if well["metrics"][m]["target"] is not None)
    well_verdict = {True: "PASS", False: "FAIL", None: "n/a (no gait)"}[well["pass"]]
    lines.append(f"over the {well['n_used']} well-posed gaits, dt -> dt/2 max / median: {cells}: "
                 f"{well_verdict}")
    return "\n".join(lines)
