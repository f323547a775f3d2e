"""Issue 20 prototype: local sub-stepping around contact events, in a Python step loop.

A coarse step (the scene's dt) whose set of feet in contact changes during it is rolled back
and redone in ``substeps`` steps of dt / substeps, and so are the ``hold`` coarse steps after
it (the contact rings for a few ms after a touch-down).  The record stays on the coarse grid:
sensors of the coarse sample (the first sub-step's forward pass), the state after the coarse
step, and the joint work summed over the sub-steps (applied torque x travel, as
``tgpso.sim.servo``).  Python stepping: a measurement of the idea, not a fast path.

    python benchmarks/convergence_substep.py --terrain rock --gaits 20 [--substeps 4] [--hold 15]
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from convergence_probe import TARGETS, changes, gaits_of

from tgpso.gait.params import GaitParams
from tgpso.ground.presets import TERRAIN_PRESETS
from tgpso.model.hexapod import foot_names
from tgpso.sim.recording import signals_from_sensordata
from tgpso.sim.rollout import STATE_SPEC
from tgpso.tasks import Evaluator, EvaluatorSettings
from tgpso.tasks.gait_task import score


def _contact_feet(model: mujoco.MjModel, data: mujoco.MjData, foot_geoms: set[int]) -> frozenset:
    return frozenset(int(c.geom1) if int(c.geom1) in foot_geoms else int(c.geom2)
                     for c in data.contact[:data.ncon])


def walk_substepped(ev: Evaluator, gait: GaitParams, substeps: int, hold: int
                    ) -> tuple[object, int]:
    """(evaluation, refined coarse steps) of ``gait`` under local sub-stepping."""
    sim, model = ev.sim, ev.sim.scene.model
    dt = float(model.opt.timestep)
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, sim.initial_state, STATE_SPEC)
    ctrl, _ = ev.control(gait)
    n = ctrl.shape[0]
    nstate = mujoco.mj_stateSize(model, STATE_SPEC)
    state = np.empty((n, nstate))
    sensordata = np.empty((n, model.nsensordata))
    servo = sim.servo
    qv, qp = servo.qvel_columns - 1 - model.nq, servo.qpos_columns - 1
    torque = np.empty((n, 18))
    work = np.empty((n, 18))
    foot_geoms = {mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f) for f in foot_names()}
    saved = np.empty(nstate)
    refine_until, refined = -1, 0
    mujoco.mj_forward(model, data)
    feet = _contact_feet(model, data, foot_geoms)

    def advance(h: float, parts: int, k: int) -> None:
        model.opt.timestep = h
        w = np.zeros(18)
        for j in range(parts):
            v0, q0 = data.qvel[qv].copy(), data.qpos[qp].copy()
            mujoco.mj_step(model, data)
            raw = data.sensordata.copy()
            if j == 0:
                sensordata[k] = raw
            tau_s = data.actuator_force[:18].copy()
            corr = servo.velocity_gain_nms * (data.qvel[qv] - v0)
            clipped = (tau_s <= servo.force_low_nm) | (tau_s >= servo.force_high_nm)
            tau = np.where(clipped, tau_s, tau_s + corr) if servo.implicit else tau_s
            if j == 0:
                torque[k] = tau
            w += tau * (data.qpos[qp] - q0)
        work[k] = w
        model.opt.timestep = dt

    try:
        for k in range(n):
            data.ctrl[:18] = ctrl[k]
            if k <= refine_until:
                advance(dt / substeps, substeps, k)
                refined += 1
            else:
                mujoco.mj_getState(model, data, saved, STATE_SPEC)
                advance(dt, 1, k)
                mujoco.mj_kinematics(model, data)
                mujoco.mj_collision(model, data)
                after = _contact_feet(model, data, foot_geoms)
                if after != feet:
                    mujoco.mj_setState(model, data, saved, STATE_SPEC)
                    mujoco.mj_forward(model, data)
                    data.ctrl[:18] = ctrl[k]
                    advance(dt / substeps, substeps, k)
                    refined += 1
                    refine_until = k + hold
            mujoco.mj_getState(model, data, state[k], STATE_SPEC)
            mujoco.mj_kinematics(model, data)
            mujoco.mj_collision(model, data)
            feet = _contact_feet(model, data, foot_geoms)
    finally:
        model.opt.timestep = dt
    sig = signals_from_sensordata(sensordata, sim.scene, 0, state, servo)
    sig = replace(sig, joint_torque_nm=torque, joint_power_w=work / dt)
    return score(gait, ev.terrain, sig, None, ev.settings, ev.robot), refined


def metrics_of(terrain: str, gaits: list[GaitParams], dt: float, substeps: int,
               hold: int) -> tuple[list[dict[str, float]], float]:
    s = EvaluatorSettings()
    s = replace(s, physics=replace(s.physics, timestep_s=dt))
    out, refined, total = [], 0, 0
    with Evaluator(TERRAIN_PRESETS[terrain], s) as ev:
        for g in gaits:
            r, k = walk_substepped(ev, g, substeps, hold)
            refined += k
            total += ev.n_steps(g)
            m = r.metrics
            out.append({"reward": r.reward.reward, "cot": m.cot, "speed_mps": m.speed_mps,
                        "com_z_std_m": m.com_z_std_m, "sinkage_m": m.sinkage_m})
    return out, refined / total


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--terrain", default="rock")
    ap.add_argument("--run", help="a convergence record to take the gaits from")
    ap.add_argument("--gaits", type=int, default=20)
    ap.add_argument("--substeps", type=int, default=4)
    ap.add_argument("--hold", type=int, default=15)
    args = ap.parse_args()
    gaits = gaits_of(args.run, args.gaits)
    a, fa = metrics_of(args.terrain, gaits, 1e-3, args.substeps, args.hold)
    b, fb = metrics_of(args.terrain, gaits, 5e-4, args.substeps, args.hold)
    cells = []
    for m, target in TARGETS.items():
        c = changes(a, b, m)
        scale = 1 if m == "reward" else 100
        cells.append(f"{m} {scale * np.median(c):.2g} / {scale * c.max():.2g} "
                     f"({int((c > target).sum())})")
    print(f"{args.terrain} substeps {args.substeps} hold {args.hold}: refined steps "
          f"{100 * fa:.0f} % at dt, {100 * fb:.0f} % at dt/2 | " + " | ".join(cells))


if __name__ == "__main__":
    main()
