"""A scene's MjData, with soil forces when the scene has deformable ground.

Only MjData registered with the soil engine (``tgpso.sim.soil_engine``) get soil forces (an
unregistered MjData of a soil model it knows raises inside the step; ``check_soil_data`` checks
before each rollout); the engine is compiled with numba, so a scene of rigid ground only never
imports it.
"""

from __future__ import annotations

from typing import Protocol

import mujoco

from tgpso.ground.patches import GroundLayout

__all__ = ["SoilScene", "check_soil_data", "has_soil", "new_data"]


class SoilScene(Protocol):
    """What the engine reads of a scene (``model.scene.Scene``, ``model.bevameter``)."""

    @property
    def model(self) -> mujoco.MjModel: ...

    @property
    def layout(self) -> GroundLayout: ...

    @property
    def pads(self) -> tuple[tuple[str, float, float], ...]: ...

    @property
    def soil_act_offset(self) -> int: ...


def has_soil(scene: SoilScene) -> bool:
    return any(not g.uses_rigid_contact for g in scene.layout.grounds())


def new_data(scene: SoilScene) -> mujoco.MjData:
    """A fresh MjData of the scene, with soil forces if the scene has soil."""
    data = mujoco.MjData(scene.model)
    if has_soil(scene):
        from tgpso.sim.soil_engine import register_data  # numba: only for soil

        register_data(scene, data)
    return data


def check_soil_data(scene: SoilScene, datas: list[mujoco.MjData]) -> None:
    """Before a rollout of a soil scene: RuntimeError unless the soil engine's callback is the
    one MuJoCo calls and every data is registered with it (nothing to check without soil)."""
    if has_soil(scene):
        from tgpso.sim.soil_engine import check_data

        check_data(scene, datas)
