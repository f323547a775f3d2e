"""A PPO policy trained on ``tgpso/GaitTerrain-v0``, walked as a course controller.

``PolicyController`` implements ``tgpso.control.Controller``: once per gait cycle it computes
the observation ``GaitTerrain-v0`` gives its agent (``tgpso.envs.features.sensed_features``
of the cycle just walked: the gait in force, the robot's own sinkage estimate of the cycle's
landings, IMU, body height, foot forces, servo power), normalises it with the statistics
frozen at the end of training, asks the policy for the next gait (deterministic: the mean of
its Gaussian) and walks one cycle of it through the same phase oscillator the course uses.
So ``tgpso course`` scores it exactly as it scores the adaptive controller and the fixed
gaits::

    tgpso course --course rock:2,wet-loam:3,rock:2 \\
        --strategy examples/rl_baseline/rl_policy.py:PolicyController

It reads sensed traces only.  The landings come from the ground detector the built-in
strategies use (robot sensing, the soil thresholds): the same estimates the environment
averages into ``est_sinkage_m``; its debounced class is logged as ``detected`` so the course
scores detection as it does for the fixed gaits, but the policy never reads it.

Needs the optional extra: ``pip install -e '.[rl]'`` (torch, stable-baselines3).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.control import ROBOT_SOIL_THRESHOLDS, ControlContext, Decision, GaitDriver
from tgpso.control.detection import AdaptiveSettings, GroundDetector
from tgpso.envs.features import OBSERVATION_FEATURES, SENSED_TRACES, sensed_features
from tgpso.gait.params import BOUNDS, GaitParams
from tgpso.metrics.summary import DEFAULT_SETTINGS
from tgpso.sim.sensed import SensedSignals, SensedSoFar

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "results" / "rl"
POLICY_FILE = RESULTS / "policy.zip"
"""The committed policy (SB3 ``PPO.save``)."""
NORMALIZATION_FILE = RESULTS / "obs_normalization.json"
"""The observation statistics of ``VecNormalize`` at the end of training."""

LOW = np.array([b[0] for b in BOUNDS], dtype=np.float64)
HIGH = np.array([b[1] for b in BOUNDS], dtype=np.float64)


def gait_of_action(action: np.ndarray) -> np.ndarray:
    """The policy's action in [-1, 1]^3 (clipped) -> (L m, H m, f Hz) in the gait box."""
    a = np.clip(np.asarray(action, dtype=np.float64).reshape(3), -1.0, 1.0)
    return LOW + (a + 1.0) * 0.5 * (HIGH - LOW)


def normalize(obs: np.ndarray, stats: dict[str, Any]) -> np.ndarray:
    """``VecNormalize``'s observation transform with frozen statistics."""
    mean = np.asarray(stats["mean"], dtype=np.float64)
    var = np.asarray(stats["var"], dtype=np.float64)
    clip = float(stats["clip_obs"])
    out = np.clip((obs - mean) / np.sqrt(var + float(stats["epsilon"])), -clip, clip)
    return out.astype(np.float32)


def cycle_observation(latest: SensedSignals, gait_params: np.ndarray, sinkage_m: list[float],
                      context: ControlContext) -> np.ndarray:
    """``GaitTerrain-v0``'s observation of a cycle, from the sensed view of it."""
    traces = {name: getattr(latest, name) for name in SENSED_TRACES}
    weight_n = context.robot.total_mass_kg * latest.gravity_mps2
    obs = sensed_features(traces, gait_params, sinkage_m, context.dt_s, weight_n,
                          context.robot, DEFAULT_SETTINGS.stance)
    # as the environment: a diverged rollout's observation is meaningless
    return obs if np.all(np.isfinite(obs)) else np.zeros_like(obs)


class PolicyController:
    """The trained PPO policy as a ``tgpso.control.Controller`` (module docstring)."""

    def __init__(self, policy_file: str | Path = POLICY_FILE,
                 normalization_file: str | Path = NORMALIZATION_FILE) -> None:
        from stable_baselines3 import PPO  # the optional extra: only when a policy is built

        self.policy_file = Path(policy_file)
        self.model = PPO.load(self.policy_file, device="cpu")
        self.stats: dict[str, Any] = json.loads(Path(normalization_file).read_text())
        if self.stats["features"] != list(OBSERVATION_FEATURES):
            raise ValueError("policy controller: the policy was trained on other features")
        self.log: list[Decision] = []

    def reset(self, context: ControlContext) -> None:
        self.context = context
        self.driver = GaitDriver(context.dt_s, context.robot)
        self.detector = GroundDetector(AdaptiveSettings(ROBOT_SOIL_THRESHOLDS),
                                       context.dt_s, context.robot)
        self._gait_params: np.ndarray | None = None
        self.log = []
        self.observations: list[np.ndarray] = []
        """The observation behind each decision (unnormalised), in order."""

    def observe(self, sensed: SensedSoFar) -> tuple[np.ndarray, tuple[Any, ...]]:
        """The observation of the cycle just walked (zeros before the first, as ``reset``
        of the environment) and the landings sensed in it."""
        latest, gait = sensed.latest, self.driver.gait
        if latest is None or gait is None or self._gait_params is None:
            return np.zeros(len(OBSERVATION_FEATURES)), ()
        landings = self.detector.sense(latest, gait.period_s)
        obs = cycle_observation(latest, self._gait_params,
                                [ln.estimate.sinkage_m for ln in landings], self.context)
        return obs, landings

    def decide(self, sensed: SensedSoFar, time_s: float) -> np.ndarray:
        obs, landings = self.observe(sensed)
        self.observations.append(obs)
        action, _ = self.model.predict(normalize(obs, self.stats), deterministic=True)
        gait = GaitParams.from_tuple(gait_of_action(action).tolist())
        cycle = self.driver.cycle(gait)
        self._gait_params = cycle.gait_params
        sinkage = (float(np.mean([ln.estimate.sinkage_m for ln in landings])) if landings
                   else (self.log[-1].sinkage_m if self.log else math.nan))
        self.log.append(Decision(time_s, self.detector.accepted, sinkage, gait, landings))
        return cycle.joint_targets_rad

    def describe(self) -> dict[str, Any]:
        return {"controller": "PPO policy (stable-baselines3), deterministic",
                "policy_file": self.policy_file.name,
                "detected": "ground detector, robot sensing, estimate-soil thresholds "
                            "(logged for scoring only; the policy does not read it)"}
