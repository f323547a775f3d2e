"""Probe the time-step dependence of single gaits (issue 20): walk a gait at several steps,
keep its signals and take the metrics apart.

    python benchmarks/convergence_probe.py --run F.json --terrain rock --metric sinkage_m \
        [--worst 3] [--steps 1,0.5,0.25]

reads a `tgpso convergence --json --out F.json` record, picks the gaits with the largest
dt -> dt/2 change of ``--metric`` and prints, per step, the metric and its parts (see
``explain``).  Prototypes of metric-definition changes live here too (``sinkage_loaded``,
``edges_subsample``): they read the same Signals the metrics do.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace

import numpy as np

from tgpso.gait.params import GaitParams
from tgpso.ground.presets import TERRAIN_PRESETS
from tgpso.metrics import stability
from tgpso.metrics.sinkage import stance_sinkage_m
from tgpso.metrics.stance import stance_mask
from tgpso.metrics.window import window_slice
from tgpso.robot import DEFAULT_ROBOT
from tgpso.tasks import Evaluator, EvaluatorSettings
from tgpso.tasks.gait_task import score


def walk(terrain_name: str, gait: GaitParams, dt_s: float,
         settings: EvaluatorSettings | None = None):
    """(evaluation, signals) of one gait at ``dt_s``."""
    s = settings or EvaluatorSettings()
    s = replace(s, physics=replace(s.physics, timestep_s=dt_s))
    terrain = TERRAIN_PRESETS[terrain_name]
    with Evaluator(terrain, s) as ev:
        ctrl, err = ev.control(gait)
        out = ev.sim.open_loop_one(ctrl)
        trace = ev.sim.trace(out, 0, err)
        sig = trace.signals
        # copy: the buffers are reused
        sig = replace(sig, **{k: np.array(getattr(sig, k)) for k in (
            "foot_force_n", "foot_pos_m", "ground_height_m", "com_pos_m", "joint_torque_nm",
            "joint_power_w", "time_s")})
        return score(gait, terrain, sig, trace.failure, s), sig


def sinkage_parts(sig, window) -> dict[str, float]:
    """The stance sinkage's mean split into loaded samples (force > 0) and unloaded ones
    (inside the stance mask but off the ground: bridged bounces, the lift-off tail)."""
    weight = sig.weight_n(DEFAULT_ROBOT.total_mass_kg)
    stance = stance_mask(sig.foot_force_n, sig.dt_s, weight, EvaluatorSettings().metrics.stance)
    sk = stance_sinkage_m(sig.foot_pos_m[:, :, 2], stance, sig.foot_force_n, 0.0, "surface",
                          sig.foot_radius_m, sig.ground_height_m)
    sl = window_slice(sig.time_s, window)
    s, f = sk[sl], sig.foot_force_n[sl]
    st = np.isfinite(s)
    loaded = st & (f > 0)
    unloaded = st & ~loaded
    return {
        "mean_um": 1e6 * float(s[st].mean()),
        "loaded_mean_um": 1e6 * float(s[loaded].mean()),
        "n_stance": int(st.sum()),
        "n_unloaded": int(unloaded.sum()),
        "unloaded_sum_um": 1e6 * float(s[unloaded].sum()),
        "unloaded_share": float(s[unloaded].sum() / s[st].sum()),
        "force_weighted_um": 1e6 * float((s[loaded] * f[loaded]).sum() / f[loaded].sum()),
    }


def balance_parts(sig, window, window_s: float = 0.01) -> dict[str, float]:
    weight = sig.weight_n(DEFAULT_ROBOT.total_mass_kg)
    stance = stance_mask(sig.foot_force_n, sig.dt_s, weight, EvaluatorSettings().metrics.stance)
    sl = window_slice(sig.time_s, window)
    avg = stability.moving_average(sig.foot_force_n, window_s, sig.dt_s)
    cv = stability.force_cv_per_sample(avg[sl], stance[sl])
    return {"cv": float(np.nanmean(cv)), "n_valid": int(np.isfinite(cv).sum()),
            "stance_on": int(stance[sl].sum())}


def worst(run: dict, metric: str, n: int) -> list[dict]:
    rows = []
    for e in run["gaits"]:
        if e["dropped"]:
            continue
        a, b = e["values"]["dt"][metric], e["values"]["dt/2"][metric]
        c = abs(a - b) if metric == "reward" else abs(a - b) / abs(b)
        rows.append((c, e))
    rows.sort(key=lambda r: -r[0])
    return [e for _, e in rows[:n]]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", required=True)
    ap.add_argument("--terrain", required=True)
    ap.add_argument("--metric", required=True)
    ap.add_argument("--worst", type=int, default=3)
    ap.add_argument("--steps", default="1,0.5,0.25")
    args = ap.parse_args()
    run = json.load(open(args.run))
    for e in worst(run, args.metric, args.worst):
        gait = GaitParams(**e["gait"])
        print("gait", e["gait"], "violations", e["violations"])
        for ms in [float(x) for x in args.steps.split(",")]:
            ev, sig = walk(args.terrain, gait, ms * 1e-3)
            m = ev.metrics
            print(f"  dt {ms:g} ms: {args.metric} {getattr(m, args.metric, ev.reward.reward):.6g}"
                  f" reward {ev.reward.reward:.6f} raw {ev.reward.raw_reward:.6f} cot {m.cot:.5f}"
                  f" v {m.speed_mps:.5f} sz {m.com_z_std_m:.6g} cv {m.force_balance_cv:.5f}"
                  f" D {m.support_margin:.5f} tq {m.max_joint_torque_nm:.1f}"
                  f" det {ev.detected_terrain}")
            print("     sinkage", sinkage_parts(sig, ev.window_s))


if __name__ == "__main__":
    main()


# ---- a small convergence harness with hooks (prototypes of fixes outside sim/) -------------

def evaluate_hooked(terrain_name: str, gaits: list[GaitParams], dt_s: float,
                    settings: EvaluatorSettings | None = None, control_offset: float = 0.0,
                    extra=None, nthread: int = 2) -> list[dict[str, float]]:
    """Per gait the target metrics at ``dt_s`` with the joint targets sampled at
    (k + control_offset) dt instead of k dt (0.5: the step's midpoint), plus
    ``extra(evaluation, signals) -> dict`` prototype metrics."""
    from concurrent.futures import ThreadPoolExecutor

    from tgpso.gait.trajectory import joint_targets_rad

    s = settings or EvaluatorSettings()
    s = replace(s, physics=replace(s.physics, timestep_s=dt_s))
    terrain = TERRAIN_PRESETS[terrain_name]
    with Evaluator(terrain, s, nthread=nthread) as ev:
        def one(gait: GaitParams) -> dict[str, float]:
            n = ev.n_steps(gait)
            t = (np.arange(n) + control_offset) * dt_s
            ctrl = joint_targets_rad(gait, t, ev.robot, float(s.protocol.ramp_cycles),
                                     swing_profile=s.swing_profile)
            trace = ev.sim.trace(ev.sim.open_loop_one(ctrl), 0, None)
            r = score(gait, terrain, trace.signals, trace.failure, s, ev.robot)
            out = {"reward": r.reward.reward, "raw_reward": r.reward.raw_reward,
                   "failed": float(r.failed)}
            if r.metrics is not None:
                out |= {k: float(getattr(r.metrics, k)) for k in (
                    "cot", "speed_mps", "com_z_std_m", "sinkage_m", "force_balance_cv",
                    "support_margin", "max_joint_torque_nm")}
                if extra is not None:
                    out |= extra(r, trace.signals)
            return out

        with ThreadPoolExecutor(nthread) as pool:
            return list(pool.map(one, gaits))


def changes(a: list[dict[str, float]], b: list[dict[str, float]], metric: str) -> np.ndarray:
    absolute = metric in ("reward", "raw_reward") or metric.startswith("abs_")
    x = np.array([r[metric] for r in a])
    y = np.array([r[metric] for r in b])
    return np.abs(x - y) if absolute else np.abs(x - y) / np.abs(y)


TARGETS = {"cot": 0.01, "reward": 0.001, "speed_mps": 0.005, "com_z_std_m": 0.005,
           "sinkage_m": 0.005}


def table(a: list[dict[str, float]], b: list[dict[str, float]],
          metrics: dict[str, float] | None = None) -> str:
    cells = []
    for m, target in (metrics or TARGETS).items():
        c = changes(a, b, m)
        scale = 1 if m in ("reward", "raw_reward") or m.startswith("abs_") else 100
        cells.append(f"{m} {scale * np.median(c):.2g} / {scale * c.max():.2g} "
                     f"({int((c > target).sum())})")
    return " | ".join(cells)


def gaits_of(run_file: str, n: int) -> list[GaitParams]:
    run = json.load(open(run_file))
    return [GaitParams(**e["gait"]) for e in run["gaits"] if e["dropped"] is None][:n]
