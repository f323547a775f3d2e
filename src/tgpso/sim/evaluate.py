"""Evaluate gaits on one terrain: joint targets -> batched rollouts -> signals -> metrics ->
terrain class -> reward.  A failed simulation is a failed ``Evaluation`` with a reason, never an
exception that kills the batch."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Literal, TypeVar

import mujoco
import numpy as np

from tgpso.gait.kinematics import UnreachableFootError
from tgpso.gait.params import GaitParams
from tgpso.gait.trajectory import joint_targets_rad, nominal_joint_angles_rad
from tgpso.metrics.constraints import (
    BODY_CONTACT,
    DEFAULT_LIMITS,
    ConstraintLimits,
    violated_constraints,
)
from tgpso.metrics.summary import DEFAULT_SETTINGS, Metrics, MetricsSettings, compute_metrics
from tgpso.model.scene import PhysicsSettings, Scene, build_scene
from tgpso.model.terrains import TerrainParams
from tgpso.reward import (
    DEFAULT_CONSTANTS,
    DEFAULT_POLICY,
    RewardConstants,
    RewardResult,
    ViolationPolicy,
    compute_reward,
    failed_reward,
)
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry
from tgpso.sim.protocol import Protocol
from tgpso.sim.runner import (
    STATE_SPEC,
    BatchRunner,
    SettleError,
    rollout_failure,
    settled_state,
    signals_from_sensordata,
)
from tgpso.sim.signals import Signals
from tgpso.terrain.calibrate import CALIBRATED_THRESHOLDS
from tgpso.terrain.classify import Thresholds, classify
from tgpso.terrain.weights import weights_for

T = TypeVar("T")


@dataclass(frozen=True)
class EvaluatorSettings:
    """Everything an evaluation depends on besides the gait and the terrain."""

    protocol: Protocol = field(default_factory=Protocol)
    physics: PhysicsSettings = field(default_factory=PhysicsSettings)
    metrics: MetricsSettings = DEFAULT_SETTINGS
    limits: ConstraintLimits = DEFAULT_LIMITS
    reward: RewardConstants = DEFAULT_CONSTANTS
    policy: ViolationPolicy = DEFAULT_POLICY
    thresholds: Thresholds = CALIBRATED_THRESHOLDS
    weights_from: Literal["detected", "true"] = "detected"
    """Reward weights of the terrain class detected from sinkage (the paper's method) or of the
    terrain actually simulated."""
    swing_profile: Literal["body-cycloid", "ground-cycloid"] = "body-cycloid"

    def __post_init__(self) -> None:
        if self.weights_from not in ("detected", "true"):
            raise ValueError("evaluator: weights_from must be 'detected' or 'true'")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class Evaluation:
    """One gait on one terrain: measured metrics, terrain class, reward with its terms."""

    gait: GaitParams
    terrain: str
    detected_terrain: str | None
    metrics: Metrics | None
    reward: RewardResult
    window_s: tuple[float, float]

    @property
    def failed(self) -> bool:
        return self.reward.failed

    def to_dict(self) -> dict[str, Any]:
        """Flat record: gait, terrain, headline keys, every metric and every reward term."""
        m = self.metrics
        record: dict[str, Any] = {
            "terrain": self.terrain,
            "detected_terrain": self.detected_terrain,
            "step_length_m": self.gait.step_length_m,
            "step_height_m": self.gait.step_height_m,
            "step_frequency_hz": self.gait.step_frequency_hz,
            "speed_mps": m.speed_mps if m else math.nan,
            "com_z_std_m": m.com_z_std_m if m else math.nan,
            "cot": m.cot if m else math.nan,
            "sinkage_m": m.sinkage_m if m else math.nan,
        }
        terms = self.reward.to_dict()
        record.update(
            speed_score=terms.pop("speed_score"),
            stability_score=terms.pop("stability_score"),
            efficiency_score=terms.pop("efficiency_score"),
            reward=terms.pop("reward"),
            fitness=terms.pop("fitness"),
            failed=terms.pop("failed"),
            reason=terms.pop("failure_reason"),
            violations=terms.pop("violations"),
            window_start_s=self.window_s[0],
            window_stop_s=self.window_s[1],
        )
        if m is not None:
            record.update({k: v for k, v in m.to_dict().items() if k not in record})
        record.update(terms)
        return record


class Evaluator:
    """Evaluates batches of gaits on one terrain with ``nthread`` rollout threads."""

    def __init__(
        self,
        terrain: TerrainParams,
        settings: EvaluatorSettings | None = None,
        robot: RobotGeometry = DEFAULT_ROBOT,
        nthread: int = 1,
    ) -> None:
        self.settings = settings or EvaluatorSettings()
        self.robot = robot
        self.scene: Scene = build_scene(terrain, robot, self.settings.physics)
        try:
            self.initial_state = settled_state(self.scene, self.settings.protocol.settle_s)
            self.settle_failure: str | None = None
        except SettleError as exc:  # every evaluation then fails with this reason
            self.initial_state = np.zeros(_state_size(self.scene))
            self.settle_failure = f"diverged: {exc}"
        self.runner = BatchRunner(self.scene, nthread)
        self.dt_s = float(self.scene.model.opt.timestep)
        self.n_steps = self.settings.protocol.n_steps(self.dt_s)
        self.time_s = np.arange(self.n_steps) * self.dt_s
        # Targets and scores are NumPy work (its larger operations release the GIL): spread
        # them over as many threads as the rollouts so they serialise less of the batch.
        self._pool = ThreadPoolExecutor(max_workers=nthread) if nthread > 1 else None

    def _map(self, fn: Callable[[int], T], n: int) -> list[T]:
        if self._pool is None or n < 2:
            return [fn(i) for i in range(n)]
        return list(self._pool.map(fn, range(n)))

    def close(self) -> None:
        self.runner.close()
        if self._pool is not None:
            self._pool.shutdown()

    def __enter__(self) -> Evaluator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def controls(self, gaits: Sequence[GaitParams]) -> tuple[np.ndarray, list[str | None]]:
        """(B, nstep, 18) joint targets and, per gait, why its targets could not be made."""
        s = self.settings
        ramp = float(s.protocol.ramp_cycles)
        ctrl = np.empty((len(gaits), self.n_steps, 18))

        def one(b: int) -> str | None:
            try:
                ctrl[b] = joint_targets_rad(gaits[b], self.time_s, self.robot, ramp,
                                            swing_profile=s.swing_profile)
            except UnreachableFootError as exc:
                ctrl[b] = nominal_joint_angles_rad(self.robot)
                return f"unreachable: {exc}"
            return None

        return ctrl, self._map(one, len(gaits))

    def evaluate(self, gaits: Sequence[GaitParams]) -> list[Evaluation]:
        """Evaluate every gait (one rollout each, run in parallel threads)."""
        if not gaits:
            return []
        if self.settle_failure:
            return [self._score(g, None, self.settle_failure) for g in gaits]
        ctrl, errors = self.controls(gaits)
        out = self.runner.run(self.initial_state, ctrl)

        def score(b: int) -> Evaluation:
            reason = errors[b] or rollout_failure(out.state[b], out.sensordata[b])
            signals = signals_from_sensordata(
                out.sensordata[b], self.dt_s, self.robot.leg.foot_radius_m
            )
            return self._score(gaits[b], signals, reason)

        return self._map(score, len(gaits))

    def evaluate_one(self, gait: GaitParams) -> Evaluation:
        return self.evaluate([gait])[0]

    def signals(self, gait: GaitParams) -> Signals:
        """The full recorded signals of one gait (a copy), for inspection and plotting."""
        ctrl, errors = self.controls([gait])
        if errors[0]:
            raise ValueError(errors[0])
        out = self.runner.run(self.initial_state, ctrl)
        return signals_from_sensordata(
            out.sensordata[0].copy(), self.dt_s, self.robot.leg.foot_radius_m
        )

    def _score(self, gait: GaitParams, signals: Signals | None, reason: str | None) -> Evaluation:
        s = self.settings
        name = self.scene.terrain.name
        window = s.protocol.window_s(gait)
        if reason or signals is None:
            reason = reason or "no signals"
            return Evaluation(gait, name, None, None, failed_reward(reason, None, (), s.reward),
                              window)
        metrics = compute_metrics(signals, window, self.robot, s.metrics)
        violations = violated_constraints(metrics, s.limits, self.robot)
        detected = classify(metrics.sinkage_m, s.thresholds)
        weights = weights_for(detected if s.weights_from == "detected" else _base_class(name))
        if BODY_CONTACT in violations:
            clearance = metrics.min_body_clearance_m
            reward = failed_reward(
                f"body_on_ground: body clearance {clearance:.4f} m", weights, violations, s.reward
            )
        else:
            reward = compute_reward(metrics, weights, violations, s.reward, s.policy)
        return Evaluation(gait, name, detected, metrics, reward, window)


def _state_size(scene: Scene) -> int:
    return int(mujoco.mj_stateSize(scene.model, STATE_SPEC))


def _base_class(terrain_name: str) -> str:
    """'rock-exact' -> 'rock'; user terrains must be named after a class for weights_from=true."""
    base = terrain_name.split("-")[0]
    if base not in ("rock", "sand", "clay"):
        raise ValueError(
            f"evaluator: terrain {terrain_name!r} has no class; use weights_from='detected'"
        )
    return base
