"""A gait walked for the camera: the evaluation the numbers come from, and what to draw.

The walk is the gait task's own rollout (same settling, ramp-in and scoring as
``tgpso evaluate``), recorded step by step: qpos, the measured foot forces, the soil state.
It lasts at least the protocol's walk of the gait and is scored over the protocol's window,
so the caption's scores equal ``tgpso evaluate``'s; a longer clip just walks on.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from tgpso.gait.params import GaitParams
from tgpso.ground.base import GroundModel
from tgpso.render.overlays import Overlays
from tgpso.sim.recording import Recording, Trace
from tgpso.tasks.evaluate import Evaluator
from tgpso.tasks.gait_task import Evaluation, EvaluatorSettings, score

__all__ = ["Walk", "record_walk", "record_walks", "walk_captions"]


@dataclass(frozen=True, eq=False)
class Walk:
    """One recorded walk: its score, the compiled model, qpos per step, the overlays."""

    evaluation: Evaluation
    model: mujoco.MjModel
    qpos: np.ndarray
    """(T, nq), row r at (r + 1) dt_s after the gait started (finite rows only)."""
    overlays: Overlays
    dt_s: float


def record_walk(terrain: GroundModel, gait: GaitParams, seconds: float,
                settings: EvaluatorSettings | None = None) -> Walk:
    """Walk ``gait`` on ``terrain`` for max(seconds, its protocol walk) and score it.

    ValueError when the robot cannot even stand on the terrain or diverges at once."""
    return record_walks(terrain, [gait], seconds, settings)[0]


def record_walks(terrain: GroundModel, gaits: Sequence[GaitParams], seconds: float,
                 settings: EvaluatorSettings | None = None) -> list[Walk]:
    """``record_walk`` for several gaits on one terrain (one scene, one batch of rollouts)."""
    settings = settings or EvaluatorSettings()
    with Evaluator(terrain, settings, nthread=1,
                   recording=Recording(qpos=True, ground_state=True)) as ev:
        if ev.sim.settle_failure:
            raise ValueError(f"render: the robot cannot stand on {terrain.name}: "
                             f"{ev.sim.settle_failure}")
        n_steps = max(round(seconds / ev.dt_s), *(ev.n_steps(g) for g in gaits))
        controls, errors = ev.controls(list(gaits), n_steps)
        out = ev.sim.open_loop(controls)
        traces = [ev.sim.trace(out, b, errors[b]) for b in range(len(gaits))]
        evaluations = [score(g, terrain, t.signals, t.failure, settings, ev.robot)
                       for g, t in zip(gaits, traces, strict=True)]
        model = ev.sim.scene.model
        pad = ev.robot.leg.pad_radius_m
    return [_walk(e, t, model, pad) for e, t in zip(evaluations, traces, strict=True)]


def _walk(evaluation: Evaluation, trace: Trace, model: mujoco.MjModel, pad_m: float) -> Walk:
    if trace.qpos is None or trace.ground_state is None:
        raise RuntimeError("render: the simulator did not record qpos and ground state")
    finite = np.isfinite(trace.qpos).all(axis=1)
    n = len(finite) if finite.all() else int(np.argmin(finite))
    if n == 0:
        raise ValueError(f"render: the walk diverged at once ({evaluation.reward.failure_reason})")
    forces = trace.signals.foot_force_n[:n].copy() if trace.signals is not None else None
    overlays = Overlays(foot_force_n=forces, ground_state=trace.ground_state[:n],
                        pad_radius_m=pad_m)
    return Walk(evaluation, model, trace.qpos[:n], overlays, float(model.opt.timestep))


def _recent_speed_mps(x_m: np.ndarray, row: int, rows_back: int, dt_s: float) -> float:
    back = max(0, row - rows_back)
    return float(x_m[row] - x_m[back]) / max((row - back) * dt_s, dt_s)


def walk_captions(walk: Walk, label: str | None = None) -> Callable[[float], str]:
    """A caption function of time (s): label, time, terrain and detected terrain, gait, the
    speed over the last gait cycle and the evaluation's mean speed (m/s)."""
    ev = walk.evaluation
    g = ev.gait
    detected = ev.detected_terrain or "-"
    mean = "failed" if ev.metrics is None else f"mean {ev.metrics.speed_mps:.3f}"
    head = f"{label}   " if label else ""
    gait = (f"L {g.step_length_m:.3f} m  H {g.step_height_m:.3f} m  "
            f"f {g.step_frequency_hz:.2f} Hz")
    x_m = walk.qpos[:, 0]
    cycle_rows = max(1, round(g.period_s / walk.dt_s))

    def caption(time_s: float) -> str:
        row = min(len(x_m) - 1, max(0, round(time_s / walk.dt_s) - 1))
        v = _recent_speed_mps(x_m, row, cycle_rows, walk.dt_s)
        return (f"{head}t {time_s:4.1f} s   {ev.terrain} (detected: {detected})\n"
                f"{gait}   v {v:.2f} m/s ({mean})")

    return caption
