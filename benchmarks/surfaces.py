"""Rigid ground with a surface: the figures behind issue 22's targets (docs/MODEL.md, Surfaces).

At the fixed gait (L 0.18 m, H 0.07 m, f 1 Hz) on the rock preset:
1. on +-10 degree slopes, the COM's rise against the path length x sin(10 deg) (target 5 %);
2. speed along the path and COT (and COT net of the potential energy) uphill and downhill at
   5, 10 and 15 degrees against flat;
3. ``--seeds`` seeds (default 100) of every generator family at difficulty 0.5: each builds,
   settles and walks without a MuJoCo warning; the deepest foot penetration at standing load
   over them (target < 5 mm);
4. the cost of a rough-rock rollout per simulated second against a flat one (target <= 1.5x;
   the best of ``--repeats`` timings of each, one thread).

    python benchmarks/surfaces.py [--seeds 100] [--repeats 5]
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

from tgpso.gait.params import GaitParams
from tgpso.ground import TERRAIN_PRESETS
from tgpso.ground.generator import FAMILIES, family_surface
from tgpso.ground.surface import Surface
from tgpso.sim.diagnostics import foot_penetration_m, walk_warnings
from tgpso.tasks import Evaluator

GAIT = GaitParams(0.18, 0.07, 1.0)
ROCK = TERRAIN_PRESETS["rock"]


def slopes() -> None:
    print("slope   path speed  speed/flat   COT   COT net  rise/(s sin)   pitch deg  outcome")
    flat_speed = None
    for deg in (0.0, 5.0, -5.0, 10.0, -10.0, 15.0, -15.0):
        with Evaluator(replace(ROCK, surface=Surface(slope_deg=deg))) as ev:
            r = ev.evaluate_one(GAIT)
        inc = r.incline
        assert inc is not None and r.metrics is not None
        flat_speed = flat_speed or inc.path_speed_mps
        rise = inc.potential_energy_j / (ev.robot.total_mass_kg * 9.81)
        expected = inc.path_distance_m * math.sin(math.radians(deg))
        ratio = f"{rise / expected:12.4f}" if deg else f"{'-':>12}"
        print(f"{deg:+5.0f}   {inc.path_speed_mps:10.4f}  {inc.path_speed_mps / flat_speed:10.3f}"
              f"  {inc.cot_path:5.3f}  {inc.cot_net:7.3f}  {ratio}   {inc.pitch_mean_deg:9.2f}"
              f"  {inc.outcome}")


def generated(seeds: int) -> None:
    print(f"\n{seeds} seeds per family at difficulty 0.5: MuJoCo warnings, outcomes, deepest "
          "foot penetration standing")
    for family in FAMILIES:
        warned, outcomes, deepest = 0, {}, 0.0
        for seed in range(seeds):
            ground = replace(ROCK, name=f"{family}-{seed}",
                             surface=family_surface(family, 0.5, seed))
            with Evaluator(ground) as ev:
                control, _ = ev.control(GAIT)
                raised = walk_warnings(ev.sim.scene, control, ev.settings.protocol.settle_s)
                deepest = max(deepest, foot_penetration_m(ev.sim.scene, ev.sim.initial_state))
                result = ev.evaluate_one(GAIT)
            warned += bool(raised)
            outcomes[result.outcome] = outcomes.get(result.outcome, 0) + 1
        summary = ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items()))
        print(f"  {family:<10} warned {warned:3d}/{seeds}   {summary:<30} "
              f"penetration {deepest * 1e3:.4f} mm")


def _best_s_per_sim_s(grounds: dict[str, object], repeats: int) -> dict[str, float]:
    """Best wall time per simulated second of one protocol rollout on each ground, the
    grounds' rollouts interleaved so that a busy machine slows them alike."""
    evaluators = {k: Evaluator(g) for k, g in grounds.items()}  # type: ignore[arg-type]
    best = dict.fromkeys(grounds, math.inf)
    try:
        controls = {k: ev.control(GAIT)[0] for k, ev in evaluators.items()}
        for _ in range(repeats):
            for k, ev in evaluators.items():
                start = time.perf_counter()
                ev.sim.open_loop_one(controls[k])
                best[k] = min(best[k], (time.perf_counter() - start)
                              / (controls[k].shape[0] * ev.dt_s))
    finally:
        for ev in evaluators.values():
            ev.close()
    return best


def cost(repeats: int) -> None:
    grounds: dict[str, object] = {"flat": ROCK}
    for family, d in (("rough", 0.5), ("rough", 1.0), ("steps", 0.5), ("obstacles", 0.5),
                      ("mixed", 0.5), ("slope", 0.5)):
        grounds[f"{family} d {d:g}"] = replace(ROCK, surface=family_surface(family, d, 0))
    best = _best_s_per_sim_s(grounds, repeats)
    flat = best.pop("flat")
    print(f"\ncost per simulated second (best of {repeats} interleaved, one thread): flat "
          f"{flat * 1e3:.1f} ms")
    for label, t in best.items():
        print(f"  {label:<14} {t * 1e3:6.1f} ms  {t / flat:5.2f}x flat")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=100)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    slopes()
    cost(args.repeats)
    generated(args.seeds)


if __name__ == "__main__":
    main()
