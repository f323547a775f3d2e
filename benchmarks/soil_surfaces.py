"""Soil on a surface: the figures behind issue 22's soil part (docs/MODEL.md, Deformable soil).

On the dry-sand preset, at the fixed gait (L 0.18 m, H 0.07 m, f 1 Hz):
1. standing sinkage along the normal on +-10 degree slopes against level sand (after the
   protocol's settling; each foot's ``sinkage_m`` from the soil state), and what the weight's
   normal share alone predicts, level x cos(10 deg)^(1/n);
2. walking up and down 10 degrees against level: speed along the path, COT along the path,
   COT net of the climb, slip, mean pitch, outcome;
3. ``--seeds`` seeds (default 10) of the rough family at difficulty 0.5 on dry sand: MuJoCo
   warnings over the walk and outcomes;
4. the cost of a rollout per simulated second on a sand slope and on rough sand against level
   sand (the best of ``--repeats`` interleaved timings of each, one thread).

    python benchmarks/soil_surfaces.py [--seeds 10] [--repeats 5]
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

from tgpso.gait.params import GaitParams
from tgpso.ground import SOIL_PRESETS
from tgpso.ground.generator import family_surface
from tgpso.ground.soil_state import STATE_NAMES, STATE_WIDTH
from tgpso.ground.surface import Surface
from tgpso.sim.diagnostics import walk_warnings
from tgpso.tasks import Evaluator

GAIT = GaitParams(0.18, 0.07, 1.0)
SAND = SOIL_PRESETS["dry-sand"]
SINK = STATE_NAMES.index("sinkage_m")


def _slope(deg: float) -> object:
    return SAND if deg == 0.0 else replace(SAND, name=f"sand{deg:+g}",
                                           surface=Surface(slope_deg=deg))


def standing() -> None:
    print("standing sinkage along the normal (mm): mean over the feet, min - max")
    level = None
    for deg in (0.0, 10.0, -10.0):
        with Evaluator(_slope(deg)) as ev:  # type: ignore[arg-type]
            sim = ev.sim
            sink = sim.scene.ground_state(sim.initial_state[None])[0].reshape(
                -1, STATE_WIDTH)[:, SINK] * 1e3
        level = level if level is not None else float(sink.mean())
        expect = level * math.cos(math.radians(deg)) ** (1 / SAND.n)
        print(f"  {deg:+5.0f} deg  {sink.mean():6.2f}  ({sink.min():5.2f} - {sink.max():5.2f})"
              f"   level x cos^(1/n) {expect:6.2f}   ratio {sink.mean() / level:.3f}")


def walks() -> None:
    print("\nslope   path speed  speed/flat  COT path  COT net  slip   pitch deg  sinkage mm"
          "  outcome")
    flat = None
    for deg in (0.0, 10.0, -10.0):
        with Evaluator(_slope(deg)) as ev:  # type: ignore[arg-type]
            r = ev.evaluate_one(GAIT)
        inc, m = r.incline, r.metrics
        assert inc is not None and m is not None
        flat = flat or inc.path_speed_mps
        print(f"{deg:+5.0f}   {inc.path_speed_mps:10.4f}  {inc.path_speed_mps / flat:10.3f}"
              f"  {inc.cot_path:8.3f}  {inc.cot_net:7.3f}  {r.slip_ratio:5.3f}"
              f"  {inc.pitch_mean_deg:9.2f}  {m.sinkage_m * 1e3:10.2f}  {inc.outcome}")


def rough(seeds: int) -> None:
    warned, outcomes = 0, {}
    for seed in range(seeds):
        ground = replace(SAND, name=f"rough-sand-{seed}",
                         surface=family_surface("rough", 0.5, seed))
        with Evaluator(ground) as ev:
            control, _ = ev.control(GAIT)
            raised = walk_warnings(ev.sim.scene, control, ev.settings.protocol.settle_s)
            result = ev.evaluate_one(GAIT)
        warned += bool(raised)
        if raised:
            print(f"  seed {seed}: {raised}")
        outcomes[result.outcome] = outcomes.get(result.outcome, 0) + 1
    summary = ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items()))
    print(f"\nrough dry sand, difficulty 0.5, {seeds} seeds: warned {warned}/{seeds}; {summary}")


def cost(repeats: int) -> None:
    grounds = {"level sand": SAND, "sand +10 deg": _slope(10.0),
               "rough sand d 0.5": replace(SAND, surface=family_surface("rough", 0.5, 0))}
    evaluators = {k: Evaluator(g) for k, g in grounds.items()}  # type: ignore[arg-type]
    best = dict.fromkeys(grounds, math.inf)
    try:
        controls = {k: ev.control(GAIT)[0] for k, ev in evaluators.items()}
        for ev, c in zip(evaluators.values(), controls.values(), strict=True):
            ev.sim.open_loop_one(c)  # compiled and warm before the timing
        for _ in range(repeats):
            for k, ev in evaluators.items():
                start = time.perf_counter()
                ev.sim.open_loop_one(controls[k])
                best[k] = min(best[k], (time.perf_counter() - start)
                              / (controls[k].shape[0] * ev.dt_s))
    finally:
        for ev in evaluators.values():
            ev.close()
    level = best["level sand"]
    print(f"\ncost per simulated second (best of {repeats} interleaved, one thread)")
    for label, t in best.items():
        print(f"  {label:<17} {t * 1e3:6.1f} ms  {t / level:5.2f}x level sand")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    standing()
    walks()
    cost(args.repeats)
    rough(args.seeds)


if __name__ == "__main__":
    main()
