"""TGPSO's re-seeding made visible: how often it fired and what it gained against the ablation.

Each TGPSO run records the iterations after which its stagnation test fired and it re-seeded
its worst particles (``Run.events``; the re-seeded particles are evaluated in the next
iteration, so a re-seed decided after the last iteration never acts).  The no-reseed ablation
with the same seed is the same run up to its first re-seed (same start, same random stream),
so "what re-seeding gained" is measured per seed: the best reward's rise over the ``window``
iterations after the first re-seed that acted, in TGPSO and in the ablation, whose history up
to that iteration is checked to be identical.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from tgpso.analysis.load import GAIT_COLUMNS, Comparison, Run

__all__ = ["RESEED_COLUMNS", "WINDOW_ITERATIONS", "reseed_findings", "reseed_rows"]

WINDOW_ITERATIONS = 5
"""Iterations after a re-seed over which its gain is measured (TGPSO's N_stag default)."""
ABLATION = "tgpso-noreseed"
RESEED_COLUMNS = (
    "terrain", "seed", "iterations", "stagnation_iterations", "reseed_iterations",
    "reseeds_acting", "first_reseed_iteration", "window_iterations", "best_reward_at_reseed",
    "reference_gain", "ablation_gain", "gain_difference", "identical_before_reseed",
)
"""reseeding.csv: one row per reference run; gains are best-reward rises (dimensionless)."""

Row = Mapping[str, object]


def _iterations(run: Run) -> np.ndarray:
    return run.columns["iteration"].astype(int)


def best_reward_after(run: Run, iteration: int) -> float:
    """Best reward among the evaluations of iterations 0..``iteration``."""
    rewards = run.column("reward")[_iterations(run) <= iteration]
    finite = rewards[np.isfinite(rewards)]
    return float(finite.max()) if finite.size else float("nan")


def _same_until(a: Run, b: Run, iteration: int) -> bool:
    mask_a, mask_b = _iterations(a) <= iteration, _iterations(b) <= iteration
    return all(np.array_equal(a.column(c)[mask_a], b.column(c)[mask_b])
               for c in (*GAIT_COLUMNS, "reward"))


def _join(values: Sequence[int]) -> str:
    return ";".join(str(v) for v in values)


def _run_row(run: Run, ablation: Run | None, window: int) -> dict[str, object]:
    last = int(_iterations(run).max())
    reseeds = run.events.get("reseed_iterations", ())
    acting = [t for t in reseeds if t < last]
    row: dict[str, object] = {
        "terrain": run.terrain, "seed": run.seed, "iterations": last + 1,
        "stagnation_iterations": _join(run.events.get("stagnation_iterations", ())),
        "reseed_iterations": _join(reseeds), "reseeds_acting": len(acting),
    }
    if not acting:
        return row
    t = acting[0]
    k = min(window, last - t)
    before = best_reward_after(run, t)
    row.update({"first_reseed_iteration": t, "window_iterations": k,
                "best_reward_at_reseed": before,
                "reference_gain": best_reward_after(run, t + k) - before})
    if ablation is not None:
        same = _same_until(run, ablation, t)
        gain = best_reward_after(ablation, t + k) - best_reward_after(ablation, t)
        row.update({"ablation_gain": gain, "identical_before_reseed": same,
                    "gain_difference": float(row["reference_gain"]) - gain})  # type: ignore[arg-type]
    return row


def reseed_rows(comparison: Comparison, reference: str = "tgpso",
                window: int = WINDOW_ITERATIONS) -> list[dict[str, object]]:
    """One row per reference run (see ``RESEED_COLUMNS``); empty without reference runs."""
    if reference not in comparison.algorithms:
        return []
    has_ablation = ABLATION in comparison.algorithms
    return [_run_row(comparison.runs[(t, reference, s)],
                     comparison.runs[(t, ABLATION, s)] if has_ablation else None, window)
            for t in comparison.terrains for s in comparison.seeds]


def _median(rows: Sequence[Row], key: str) -> float:
    return float(np.median([float(r[key]) for r in rows]))  # type: ignore[arg-type]


def _terrain_sentence(terrain: str, rows: Sequence[Row]) -> str:
    n = len(rows)
    fired = [r for r in rows if r["stagnation_iterations"]]
    total = sum(len(str(r["reseed_iterations"]).split(";")) for r in rows
                if r["reseed_iterations"])
    acting = [r for r in rows if int(r["reseeds_acting"]) > 0]  # type: ignore[call-overload]
    iterations = int(max(int(r["iterations"]) for r in rows))  # type: ignore[call-overload]
    text = (f"**{terrain}**: the stagnation test fired in {len(fired)} of {n} runs of "
            f"{iterations} iterations ({total} re-seeds in all, "
            f"{sum(int(r['reseeds_acting']) for r in rows)} early enough to act)")  # type: ignore[call-overload]
    if not acting:
        return text + "; re-seeding never changed a run, so it can explain no difference."
    first = ", ".join(str(r["first_reseed_iteration"]) for r in acting)
    text += (f". After the first acting re-seed (iteration {first}; window "
             f"{_median(acting, 'window_iterations'):.0f} iterations, median) TGPSO's best "
             f"reward rose by a median of {_median(acting, 'reference_gain'):+.4f}")
    paired = [r for r in acting if r.get("ablation_gain") is not None]
    if paired:
        identical = sum(bool(r["identical_before_reseed"]) for r in paired)
        text += (f"; the no-reseed ablation with the same seed (identical up to the re-seed "
                 f"in {identical} of {len(paired)} runs) rose by "
                 f"{_median(paired, 'ablation_gain'):+.4f}; per seed TGPSO minus ablation: "
                 f"median {_median(paired, 'gain_difference'):+.4f} over {len(paired)} runs")
    return text + "."


def reseed_findings(rows: Sequence[Row]) -> list[str]:
    """One sentence per terrain: how often re-seeding fired and acted, what it gained."""
    terrains = dict.fromkeys(str(r["terrain"]) for r in rows)
    return [_terrain_sentence(t, [r for r in rows if r["terrain"] == t]) for t in terrains]
