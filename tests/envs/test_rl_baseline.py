"""The learned baseline of examples/rl_baseline/: the committed policy walks a course as a
controller, seeing what the environment showed it in training; the results README's table is
the committed comparison.  The walking tests need the optional ``rl`` extra (torch,
stable-baselines3), which CI does not install: skipped then, with the reason."""

from __future__ import annotations

import importlib
import json
import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "rl_baseline"
RESULTS = ROOT / "docs" / "results" / "rl"

sys.path.insert(0, str(EXAMPLE))
rl_policy = importlib.import_module("rl_policy")
train = importlib.import_module("train")


def _sb3() -> None:
    pytest.importorskip("stable_baselines3", reason="the rl extra (torch, stable-baselines3) "
                        "is not installed: pip install -e '.[rl]'")


def test_actions_span_the_gait_box_and_clip_outside_it() -> None:
    low, high = rl_policy.LOW, rl_policy.HIGH
    assert np.array_equal(rl_policy.gait_of_action(np.full(3, -1.0)), low)
    assert np.array_equal(rl_policy.gait_of_action(np.full(3, 1.0)), high)
    assert np.allclose(rl_policy.gait_of_action(np.zeros(3)), (low + high) / 2)
    assert np.array_equal(rl_policy.gait_of_action(np.array([5.0, -7.0, 1.5])),
                          [high[0], low[1], high[2]])


def test_training_courses_are_seeded_and_never_hold_the_held_out_soils() -> None:
    a, b = train.training_courses(0), train.training_courses(0)
    assert a == b and a != train.training_courses(1)
    grounds = {p.split(":")[0] for c in a for p in c.split(",")}
    assert grounds <= set(train.TRAIN_GROUNDS)
    assert not grounds & {"wet-loam", "clayey-soil"}


def test_the_committed_training_pool_is_the_seeded_one() -> None:
    recorded = json.loads((RESULTS / "training.json").read_text())
    assert recorded["courses"] == train.training_courses(recorded["seed"])
    assert recorded["timesteps_trained"] >= recorded["ppo"]["n_steps"]


def _readme_rows() -> list[list[str]]:
    text = (RESULTS / "README.md").read_text()
    rows = [ln for ln in text.splitlines() if ln.startswith("| `")]
    return [[cell.strip() for cell in ln.strip("|").split("|")] for ln in rows]


def test_the_readme_table_is_the_committed_comparison() -> None:
    found = json.loads((RESULTS / "comparison.json").read_text())
    want = [(c, r) for c in found["courses"] for r in c["rows"]]
    rows = _readme_rows()
    assert len(rows) == len(want)
    for cells, (course, r) in zip(rows, want, strict=True):
        best = r["strategy"] == course["best_fixed"]
        assert cells[0] == f"`{course['course']}`" and cells[1] == course["split"]
        assert cells[2] == r["strategy"] + (" (best fixed)" if best else "")
        assert cells[3:5] == ["yes" if r["finished"] else "no", "yes" if r["fell"] else "no"]
        for cell, key, digits in zip(cells[5:], ("time_s", "cot", "mean_reward",
                                                 "classification_accuracy"), (2, 3, 4, 2),
                                     strict=True):
            assert cell == ("-" if key not in r else f"{r[key]:.{digits}f}")


def test_the_best_fixed_gait_is_the_best_finished_single_gait() -> None:
    found = json.loads((RESULTS / "comparison.json").read_text())
    for course in found["courses"]:
        single = [r for r in course["rows"] if r["strategy"] not in ("rl-policy", "adaptive")]
        assert len(single) == 4  # the paper's fixed gait and the table's three class gaits
        pool = [r for r in single if r["finished"]] or single
        best = max(pool, key=lambda r: r["mean_reward"])
        assert course["best_fixed"] == best["strategy"]


def test_the_committed_policy_walks_a_course_seeing_what_the_env_showed_it() -> None:
    _sb3()
    import tgpso
    from tgpso.envs.gait_terrain import GaitTerrainEnv

    policy = rl_policy.PolicyController()
    walk = tgpso.course("rock:0.5,wet-loam:0.5", policy)
    assert walk.decisions and len(policy.observations) == len(walk.decisions)
    assert all(d.gait is not None for d in walk.decisions)
    assert math.isfinite(walk.mean_reward) and walk.distance_m > 0.2
    # the environment, given the gaits the policy chose, observes what the controller saw
    env = GaitTerrainEnv("rock:0.5,wet-loam:0.5", episode_cycles=len(walk.decisions))
    obs, _ = env.reset()
    for seen, decision in zip(policy.observations, walk.decisions, strict=True):
        assert np.array_equal(seen, obs)
        assert decision.gait is not None
        obs, _, terminated, truncated, _ = env.step(np.array(decision.gait.as_tuple()))
        if terminated or truncated:
            break
    # and the policy's choice from that observation is the gait it walked
    again = rl_policy.PolicyController()
    action, _ = again.model.predict(rl_policy.normalize(policy.observations[-1], again.stats),
                                    deterministic=True)
    assert np.allclose(rl_policy.gait_of_action(action), walk.decisions[-1].gait.as_tuple())


def test_a_policy_of_other_features_is_refused(tmp_path: Path) -> None:
    _sb3()
    stats = json.loads((RESULTS / "obs_normalization.json").read_text())
    (tmp_path / "n.json").write_text(json.dumps({**stats, "features": ["x"]}))
    with pytest.raises(ValueError, match="other features"):
        rl_policy.PolicyController(RESULTS / "policy.zip", tmp_path / "n.json")


def test_the_readme_names_the_committed_revisions() -> None:
    text = (RESULTS / "README.md").read_text()
    assert json.loads((RESULTS / "comparison.json").read_text())["git_revision"] in text
    assert json.loads((RESULTS / "training.json").read_text())["revision"] in text
    assert re.search(r"timesteps", text)
