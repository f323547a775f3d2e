"""Train a PPO policy on ``tgpso/GaitTerrain-v0`` over random courses of the training grounds.

    python examples/rl_baseline/train.py --timesteps 24576 --seed 0

Every episode walks one course drawn (seeded) from a pool of two- and three-patch courses of
``TRAIN_GROUNDS`` (rock, sand, clay: Table 1 spring-dampers; dry-sand: Bekker-Wong); the
held-out soil ``wet-loam`` never appears.  One step is one gait cycle; the action is the next
cycle's (L, H, f), rescaled from [-1, 1]^3 (``rl_policy.gait_of_action``); observations are
normalised by ``VecNormalize`` (running mean and variance; its statistics are frozen into
``obs_normalization.json``), rewards by its running return scale.

Writes to ``--out`` (default docs/results/rl/): ``policy.zip``, ``obs_normalization.json``,
``training_curve.csv`` (one row per finished episode: timesteps so far, its reward, cycles,
course, how it ended) and ``training.json`` (hyper-parameters, budget, wall time, revision).
Needs the optional extra (``pip install -e '.[rl]'``).
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from rl_policy import RESULTS, gait_of_action

from tgpso.envs.features import OBSERVATION_FEATURES
from tgpso.envs.gait_terrain import GaitTerrainEnv

TRAIN_GROUNDS = ("rock", "sand", "clay", "dry-sand")
HELD_OUT = "wet-loam"
PATCH_LENGTHS_M = (1.0, 1.5, 2.0)
N_COURSES = 16
EPISODE_CYCLES = 30
PPO_SETTINGS: dict[str, Any] = {
    "n_steps": 256, "batch_size": 64, "n_epochs": 10, "learning_rate": 3e-4,
    "gamma": 0.99, "gae_lambda": 0.95, "clip_range": 0.2, "ent_coef": 0.0,
    "policy": "MlpPolicy", "net_arch": "SB3 default (64, 64) tanh, separate pi/vf",
}


def training_courses(seed: int, n: int = N_COURSES) -> list[str]:
    """``n`` course specs of 2 or 3 patches of the training grounds (seeded)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        k = int(rng.integers(2, 4))
        grounds = rng.choice(TRAIN_GROUNDS, size=k)
        lengths = rng.choice(PATCH_LENGTHS_M, size=k)
        out.append(",".join(f"{g}:{float(m):g}" for g, m in zip(grounds, lengths, strict=True)))
    if any(HELD_OUT in c for c in out):
        raise AssertionError("the held-out soil leaked into training")
    return out


class TrainingCourses(gym.Env):  # type: ignore[misc]
    """``GaitTerrain-v0`` on a course drawn per episode; actions in [-1, 1]^3."""

    def __init__(self, courses: list[str], seed: int) -> None:
        self.courses = courses
        self.rng = np.random.default_rng(seed)
        self._envs: dict[str, GaitTerrainEnv] = {}
        self.action_space = gym.spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        n = len(OBSERVATION_FEATURES)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n,), dtype=np.float64)
        self.course = courses[0]

    def _env(self, spec: str) -> GaitTerrainEnv:
        if spec not in self._envs:
            self._envs[spec] = GaitTerrainEnv(spec, episode_cycles=EPISODE_CYCLES)
        return self._envs[spec]

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self.course = self.courses[int(self.rng.integers(len(self.courses)))]
        obs, info = self._env(self.course).reset()
        return obs, {**info, "course": self.course}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self._env(self.course).step(
            gait_of_action(action))
        ended = ("fell" if info["failure"] else "finished" if info["finished"]
                 else "truncated" if truncated else "")
        return obs, reward, terminated, truncated, {**info, "course": self.course,
                                                    "ended": ended}


def revision() -> str:
    """The git revision, ``-dirty`` when the worktree has uncommitted changes."""
    def git(*a: str) -> str:
        return subprocess.run(["git", *a], capture_output=True, text=True,
                              cwd=Path(__file__).parent).stdout.strip()
    return git("rev-parse", "HEAD") + ("-dirty" if git("status", "--porcelain") else "")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--timesteps", type=int, default=24576, help="environment steps (cycles)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=RESULTS)
    p.add_argument("--max-wall-s", type=float, default=2400.0,
                   help="stop early (and say so in training.json) past this wall time")
    args = p.parse_args(argv)
    if args.timesteps < PPO_SETTINGS["n_steps"]:
        print(f"train: --timesteps must be >= {PPO_SETTINGS['n_steps']}", file=sys.stderr)
        return 2

    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    torch.set_num_threads(1)  # a shared machine; also makes the run repeatable
    courses = training_courses(args.seed)
    venv = VecNormalize(DummyVecEnv([lambda: Monitor(TrainingCourses(courses, args.seed),
                                                     info_keywords=("course", "ended"))]),
                        norm_obs=True, norm_reward=True, gamma=PPO_SETTINGS["gamma"])
    venv.seed(args.seed)
    rows: list[dict[str, Any]] = []
    code_revision = revision()  # before anything is written
    start = time.perf_counter()

    class Curve(BaseCallback):  # type: ignore[misc]
        stopped_early = False

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode" in info:
                    ep = info["episode"]
                    rows.append({"timesteps": self.num_timesteps,
                                 "episode_reward": round(float(ep["r"]), 6),
                                 "episode_cycles": int(ep["l"]), "course": info["course"],
                                 "ended": info["ended"],
                                 "wall_s": round(time.perf_counter() - start, 1)})
            if time.perf_counter() - start > args.max_wall_s:
                Curve.stopped_early = True
                return False
            return True

    keys = ("n_steps", "batch_size", "n_epochs", "learning_rate", "gamma", "gae_lambda",
            "clip_range", "ent_coef")
    model = PPO("MlpPolicy", venv, seed=args.seed, device="cpu", verbose=0,
                **{k: PPO_SETTINGS[k] for k in keys})
    model.learn(total_timesteps=args.timesteps, callback=Curve())
    wall_s = time.perf_counter() - start

    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    model.save(out / "policy.zip")
    rms = venv.obs_rms
    (out / "obs_normalization.json").write_text(json.dumps({
        "features": list(OBSERVATION_FEATURES), "mean": rms.mean.tolist(),
        "var": rms.var.tolist(), "epsilon": float(venv.epsilon),
        "clip_obs": float(venv.clip_obs)}, indent=1) + "\n")
    with (out / "training_curve.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["timesteps"])
        w.writeheader()
        w.writerows(rows)
    import stable_baselines3

    (out / "training.json").write_text(json.dumps({
        "revision": code_revision, "seed": args.seed, "timesteps_asked": args.timesteps,
        "timesteps_trained": int(model.num_timesteps), "stopped_early": Curve.stopped_early,
        "wall_s": round(wall_s, 1), "steps_per_s": round(model.num_timesteps / wall_s, 2),
        "episodes": len(rows), "train_grounds": list(TRAIN_GROUNDS), "held_out": HELD_OUT,
        "courses": courses, "episode_cycles": EPISODE_CYCLES, "ppo": PPO_SETTINGS,
        "vec_normalize": {"norm_obs": True, "norm_reward": True},
        "versions": {"torch": torch.__version__,
                     "stable_baselines3": stable_baselines3.__version__}}, indent=1) + "\n")
    print(f"trained {model.num_timesteps} steps in {wall_s:.0f} s, {len(rows)} episodes "
          f"-> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
