"""Gymnasium environments of the hexapod, registered on import of ``tgpso.envs``.

- ``tgpso/GaitTerrain-v0`` (``tgpso.envs.gait_terrain.GaitTerrainEnv``): one step is one
  gait cycle; the action is the gait (L m, H m, f Hz); the observation is what the robot
  sensed over that cycle; the reward is the gait task's reward for the cycle.

``gymnasium.make("tgpso/GaitTerrain-v0", terrain="rock")`` after ``import tgpso.envs``, or
``gymnasium.make("tgpso.envs:tgpso/GaitTerrain-v0", ...)``, which imports it for you.
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

from tgpso.envs.features import OBSERVATION_FEATURES, SENSED_TRACES, sensed_features
from tgpso.envs.gait_terrain import GaitTerrainEnv, GaitTerrainSettings

__all__ = ["GAIT_TERRAIN_ID", "OBSERVATION_FEATURES", "SENSED_TRACES", "GaitTerrainEnv",
           "GaitTerrainSettings", "sensed_features"]

GAIT_TERRAIN_ID = "tgpso/GaitTerrain-v0"

if GAIT_TERRAIN_ID not in registry:  # importing twice (e.g. a reload) registers once
    register(id=GAIT_TERRAIN_ID, entry_point="tgpso.envs.gait_terrain:GaitTerrainEnv")
