"""Throughput of the simulator, measured in one run (SPEC section 9): `tgpso bench`.

- raw_steps_per_s: MuJoCo's own C rollout loop on the walking model (same controls and
  lengths as the evaluator, one thread, no Python in the loop): the ceiling for one thread.
- raw_speedup_N_over_1: the same C rollouts from N threads at once (longest first, as the
  evaluator takes them) against one: what the machine itself gives N threads, the ceiling
  of the evaluator's speedup (two vCPUs that share a core, or a busy host, give less than N).
- steps_per_rollout: mean physics steps per gait under the protocol (version 2: each gait
  walks its ramp-in plus whole measured cycles).
- python_steps_per_s: a plain Python loop of mj_step with the controls set each step.
- eval_steps_per_s_N: the whole evaluator (joint targets, rollouts in N threads, signals,
  metrics, reward) on a batch of gaits, in physics steps per wall-clock second.
- batch_wall_s: wall time of that batch with the most threads.
- soil_eval_steps_per_s_1: the same evaluator, one thread, on deformable soil (``soil``,
  default dry-sand: the compiled soil engine instead of rigid contact), measured in the same
  run so it compares with eval_steps_per_s_1.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor

import mujoco
import numpy as np

from tgpso.gait.sampling import sample_gaits
from tgpso.ground import GroundModel
from tgpso.tasks import Evaluator, EvaluatorSettings


def _best_of(repeats: int, fn) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def run_benchmark(
    terrain: GroundModel,
    n_gaits: int = 20,
    threads: Sequence[int] = (1, 2),
    repeats: int = 3,
    settings: EvaluatorSettings | None = None,
    soil: GroundModel | None = None,
) -> dict[str, float | int | str]:
    """Measure the figures above; best of ``repeats`` for each."""
    gaits = sample_gaits(n_gaits)
    # One evaluator alive at a time: an idle rollout pool must not compete for the cores.
    with Evaluator(terrain, settings, nthread=1) as first:
        lengths = [first.n_steps(g) for g in gaits]
        steps = sum(lengths)  # each gait walks its protocol length
        controls = [first.control(g)[0] for g in gaits]
        raw_s = _best_of(repeats, lambda: [first.sim.open_loop_one(c) for c in controls])
        py_s = _python_loop_s(first, controls[0])
        longest_first = sorted(controls, key=lambda c: -len(c))
        raw_n = {}
        for n in threads:
            if n > 1:
                with ThreadPoolExecutor(max_workers=n) as pool:
                    raw_n[n] = _best_of(repeats, lambda pool=pool: list(
                        pool.map(first.sim.open_loop_one, longest_first)))
        out: dict[str, float | int | str] = {
            "terrain": terrain.name,
            "n_gaits": n_gaits,
            "protocol": first.settings.protocol.version,
            "steps_per_rollout": steps / n_gaits,
            "dt_s": first.dt_s,
            "raw_steps_per_s": steps / raw_s,
            "python_steps_per_s": len(controls[0]) / py_s,
        }
    wall = {}
    for n in threads:
        with Evaluator(terrain, settings, nthread=n) as e:
            wall[n] = _best_of(repeats, lambda e=e: e.evaluate(gaits))
        out[f"eval_steps_per_s_{n}"] = steps / wall[n]
    if soil is not None:
        with Evaluator(soil, settings, nthread=1) as e:
            e.evaluate(gaits[:1])  # compiles the soil engine outside the timing
            out["soil_terrain"] = soil.name
            soil_s = _best_of(repeats, lambda e=e: e.evaluate(gaits))
            out["soil_eval_steps_per_s_1"] = steps / soil_s
        out["soil_over_rigid_1"] = float(out["soil_eval_steps_per_s_1"]) / float(
            out[f"eval_steps_per_s_{threads[0]}"])
    top = max(threads)
    out[f"batch{n_gaits}_wall_s"] = wall[top]
    out["eval_over_raw_1"] = float(out[f"eval_steps_per_s_{threads[0]}"]) / float(
        out["raw_steps_per_s"])
    if len(threads) > 1:
        out[f"speedup_{top}_over_{threads[0]}"] = wall[threads[0]] / wall[top]
    for n, seconds in raw_n.items():
        out[f"raw_speedup_{n}_over_1"] = raw_s / seconds
    return out


def _python_loop_s(evaluator: Evaluator, ctrl: np.ndarray) -> float:
    model = evaluator.sim.scene.model
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, evaluator.sim.initial_state,
                       mujoco.mjtState.mjSTATE_FULLPHYSICS)
    t0 = time.perf_counter()
    for row in ctrl:
        data.ctrl[:] = row
        mujoco.mj_step(model, data)
    return time.perf_counter() - t0
