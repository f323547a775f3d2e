"""Draw the training curve of ``train.py``: episode reward and reward per cycle vs timesteps.

    python examples/rl_baseline/plot_curve.py   # docs/results/rl/training_curve.{csv -> png}
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from rl_policy import RESULTS

WINDOW = 20
"""Episodes in the moving average."""


def moving_mean(values: np.ndarray, window: int = WINDOW) -> np.ndarray:
    """Mean of the last ``window`` values (fewer at the start)."""
    sums = np.cumsum(np.insert(values, 0, 0.0))
    idx = np.arange(1, len(values) + 1)
    lo = np.maximum(0, idx - window)
    return (sums[idx] - sums[lo]) / (idx - lo)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--dir", type=Path, default=RESULTS)
    args = p.parse_args(argv)
    with (args.dir / "training_curve.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    steps = np.array([float(r["timesteps"]) for r in rows])
    total = np.array([float(r["episode_reward"]) for r in rows])
    per_cycle = total / np.array([float(r["episode_cycles"]) for r in rows])
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for ax, y, label in ((axes[0], total, "episode reward (sum over cycles)"),
                         (axes[1], per_cycle, "mean reward per cycle")):
        ax.plot(steps, y, ".", ms=3, alpha=0.4, label="episode")
        ax.plot(steps, moving_mean(y), "-", lw=2, label=f"mean of last {WINDOW} episodes")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right")
    axes[1].set_xlabel("timesteps (gait cycles)")
    fig.suptitle("PPO on GaitTerrain-v0, training courses (rock, sand, clay, dry-sand)")
    fig.tight_layout()
    fig.savefig(args.dir / "training_curve.png", dpi=100)
    print(f"-> {args.dir / 'training_curve.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
