"""Both environments under ``gymnasium.make_vec``: sync and async (worker processes)."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import tgpso.envs as envs

GAIT = np.array([0.18, 0.07, 2.0])

CASES = {
    envs.GAIT_TERRAIN_ID: ({"episode_cycles": 2}, len(envs.OBSERVATION_FEATURES)),
    envs.JOINT_TERRAIN_ID: ({"episode_intervals": 3}, len(envs.SENSOR_FEATURES)),
}


def _actions(env_id: str, vec: gymnasium.vector.VectorEnv) -> tuple[np.ndarray, np.ndarray]:
    """The same action for both copies, then different ones."""
    if env_id == envs.GAIT_TERRAIN_ID:
        return np.stack([GAIT, GAIT]), np.stack([GAIT, [0.05, 0.03, 2.0]])
    stand = vec.get_attr("standing_action")[0]
    return np.stack([stand, stand]), np.stack([stand, np.clip(stand + 0.3, -1, 1)])


@pytest.mark.parametrize("mode", ["sync", "async"])
@pytest.mark.parametrize("env_id", list(CASES))
def test_make_vec_steps_the_copies_alike(env_id: str, mode: str) -> None:
    kwargs, width = CASES[env_id]
    vec = gymnasium.make_vec(env_id, num_envs=2, vectorization_mode=mode, terrain="rock",
                             **kwargs)
    try:
        same, differ = _actions(env_id, vec)
        obs, _ = vec.reset(seed=5)
        assert obs.shape == (2, width)
        assert np.array_equal(obs[0], obs[1])
        obs, reward, term, trunc, info = vec.step(same)
        assert not (term.any() or trunc.any())
        # no random element in the rollout: both copies walk the same interval or cycle
        assert np.array_equal(obs[0], obs[1]) and reward[0] == reward[1] > 0
        assert list(info["true_class"]) == ["rock", "rock"]
        obs, reward, term, _, _ = vec.step(differ)
        assert not np.array_equal(obs[0], obs[1])
        assert not term.any()
    finally:
        vec.close()
