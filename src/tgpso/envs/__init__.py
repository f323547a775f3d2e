"""Gymnasium environments of the hexapod, registered on import of ``tgpso.envs``.

- ``tgpso/GaitTerrain-v0`` (``tgpso.envs.gait_terrain.GaitTerrainEnv``): one step is one
  gait cycle; the action is the gait (L m, H m, f Hz); the observation is what the robot
  sensed over that cycle; the reward is the gait task's reward for the cycle.
- ``tgpso/JointTerrain-v0`` (``tgpso.envs.joint_terrain.JointTerrainEnv``): one step is one
  control interval (10 ms); the action is the 18 joint targets, normalised to [-1, 1] over
  each joint's range; the observation is the robot's sensors at the end of the interval
  (``SENSOR_FEATURES``); the reward is the gait task's reward of the trailing second.

``gymnasium.make("tgpso/GaitTerrain-v0", terrain="rock")`` after ``import tgpso.envs``, or
``gymnasium.make("tgpso.envs:tgpso/GaitTerrain-v0", ...)``, which imports it for you.
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

from tgpso.envs.features import (
    OBSERVATION_FEATURES,
    SENSED_TRACES,
    SENSOR_FEATURES,
    sensed_features,
    sensor_vector,
)
from tgpso.envs.gait_terrain import GaitTerrainEnv, GaitTerrainSettings
from tgpso.envs.joint_terrain import JointTerrainEnv, JointTerrainSettings

__all__ = ["GAIT_TERRAIN_ID", "JOINT_TERRAIN_ID", "OBSERVATION_FEATURES", "SENSED_TRACES",
           "SENSOR_FEATURES", "GaitTerrainEnv", "GaitTerrainSettings", "JointTerrainEnv",
           "JointTerrainSettings", "sensed_features", "sensor_vector"]

GAIT_TERRAIN_ID = "tgpso/GaitTerrain-v0"
JOINT_TERRAIN_ID = "tgpso/JointTerrain-v0"

# importing twice (e.g. a reload) registers once
if GAIT_TERRAIN_ID not in registry:
    register(id=GAIT_TERRAIN_ID, entry_point="tgpso.envs.gait_terrain:GaitTerrainEnv")
if JOINT_TERRAIN_ID not in registry:
    register(id=JOINT_TERRAIN_ID, entry_point="tgpso.envs.joint_terrain:JointTerrainEnv")
