"""Gait families at one mid-box gait: speed, support, cost and falls on rock; stance load and
sinkage per foot on wet loam (issue 21).

    PYTHONPATH=src python benchmarks/gait_families.py [--gait 0.15,0.08,1.0] [--json]

Per family (tripod, tetrapod, ripple, wave) on rock: the speed against L f, the support margin
D, the cost of transport, the outcome (walked / fell / stuck), the measured duty factor and the
MuJoCo warnings of the same walk.  On wet-loam: the mean normal force of a foot in stance, its
mean pad pressure (force / pad area) and the mean stance sinkage, against the duty factor.
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from tgpso.gait.families import FAMILIES
from tgpso.gait.params import GaitParams
from tgpso.ground import resolve_terrain
from tgpso.metrics.stance import stance_mask
from tgpso.metrics.window import window_slice
from tgpso.robot import DEFAULT_ROBOT
from tgpso.sim.diagnostics import walk_warnings
from tgpso.tasks import Evaluator


def rock_row(gait: GaitParams, family_name: str) -> dict[str, object]:
    family = FAMILIES[family_name]
    with Evaluator(resolve_terrain("rock"), family=family) as ev:
        control, _ = ev.control(gait)
        warnings = walk_warnings(ev.sim.scene, control, ev.settings.protocol.settle_s)
        r = ev.evaluate_one(gait)
    m = r.metrics
    assert m is not None
    return {"family": family_name, "duty_factor": family.duty_factor,
            "speed_mps": m.speed_mps, "speed_over_lf": m.speed_mps / gait.ideal_speed_mps,
            "support_margin": m.support_margin, "cot": m.cot, "outcome": r.outcome,
            "measured_duty_factor": m.duty_factor, "max_joint_torque_nm": m.max_joint_torque_nm,
            "mujoco_warnings": warnings}


def soil_row(gait: GaitParams, family_name: str, ground: str) -> dict[str, object]:
    family = FAMILIES[family_name]
    with Evaluator(resolve_terrain(ground), family=family) as ev:
        control, error = ev.control(gait)
        trace = ev.sim.trace(ev.sim.open_loop_one(control), 0, error)
        r = ev.evaluate_one(gait)
    s = trace.signals
    assert s is not None and r.metrics is not None
    stance = stance_mask(s.foot_force_n, s.dt_s, s.weight_n(DEFAULT_ROBOT.total_mass_kg),
                         ev.settings.metrics.stance)
    sl = window_slice(s.time_s, r.window_s)
    force = s.foot_force_n[sl][stance[sl]]
    pad_m2 = math.pi * DEFAULT_ROBOT.leg.pad_radius_m ** 2
    return {"family": family_name, "duty_factor": family.duty_factor,
            "stance_force_per_foot_n": float(np.mean(force)),
            "stance_pressure_kpa": float(np.mean(force)) / pad_m2 / 1e3,
            "feet_in_stance": float(np.mean(np.count_nonzero(stance[sl], axis=1))),
            "sinkage_m": r.metrics.sinkage_m, "max_sinkage_m": r.metrics.max_sinkage_m,
            "speed_over_lf": r.metrics.speed_mps / gait.ideal_speed_mps, "outcome": r.outcome}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--gait", default="0.15,0.08,1.0")
    p.add_argument("--soil", default="wet-loam")
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    gait = GaitParams.from_tuple([float(v) for v in args.gait.split(",")])
    rock = [rock_row(gait, name) for name in FAMILIES]
    soil = [soil_row(gait, name, args.soil) for name in FAMILIES]
    if args.json:
        print(json.dumps({"gait": gait.as_tuple(), "rock": rock, args.soil: soil}, indent=1))
        return
    print(f"gait L={gait.step_length_m} H={gait.step_height_m} f={gait.step_frequency_hz}"
          f" (L f = {gait.ideal_speed_mps:.3f} m/s)\nrock:")
    print(f"  {'family':<9} {'beta':>5} {'v (m/s)':>8} {'v/Lf':>6} {'D':>6} {'COT':>6}"
          f" {'duty':>6} {'tau max':>7}  outcome  warnings")
    for row in rock:
        print(f"  {row['family']:<9} {row['duty_factor']:5.3f} {row['speed_mps']:8.4f}"
              f" {row['speed_over_lf']:6.3f} {row['support_margin']:6.3f} {row['cot']:6.3f}"
              f" {row['measured_duty_factor']:6.3f} {row['max_joint_torque_nm']:7.1f}"
              f"  {row['outcome']:<8} {row['mujoco_warnings'] or 'none'}")
    print(f"{args.soil}:")
    print(f"  {'family':<9} {'beta':>5} {'F/foot (N)':>10} {'p (kPa)':>8} {'feet':>5}"
          f" {'sinkage (mm)':>12} {'max (mm)':>9} {'v/Lf':>6}  outcome")
    for row in soil:
        print(f"  {row['family']:<9} {row['duty_factor']:5.3f}"
              f" {row['stance_force_per_foot_n']:10.1f} {row['stance_pressure_kpa']:8.2f}"
              f" {row['feet_in_stance']:5.2f} {1e3 * row['sinkage_m']:12.2f}"  # type: ignore[operator]
              f" {1e3 * row['max_sinkage_m']:9.2f} {row['speed_over_lf']:6.3f}"  # type: ignore[operator]
              f"  {row['outcome']}")


if __name__ == "__main__":
    main()
