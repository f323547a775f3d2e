"""The virtual bevameter: plate sinkage and shear tests on a soil, against Bekker and Janosi.

Terramechanics calibrates soils with a bevameter: a plate pressed into the soil gives the
pressure-sinkage curve, a loaded plate (or shear ring) dragged sideways gives the shear curve.
Here the plate is a MuJoCo body (``tgpso.model.bevameter``) whose soil forces come from the
same soil engine as the feet, so every figure measures the simulation the robot walks on:

1. load ramped from 0 to ``load_n`` over ``ramp_s``, held ``hold_s``: the static sinkage;
2. unloaded to zero and held: the residual sinkage (plastic: the footprint stays);
3. re-loaded to ``load_n`` and held: the depth it returns to;
4. dragged sideways at ``shear_speed_mps`` under the load to ``shear_displacement_m``: the shear
   stress (the Janosi part of the soil's tangential force, over the plate area).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import mujoco

from tgpso.ground.base import GroundModel
from tgpso.ground.bekker_wong import REFERENCE_PAD_RADIUS_M, BekkerWong
from tgpso.ground.soil_state import STATE_NAMES
from tgpso.model.bevameter import PLATE_MASS_KG, BevameterScene, build_bevameter
from tgpso.robot import GRAVITY_MPS2
from tgpso.sim.mjdata import new_data

__all__ = ["BevameterResult", "BevameterSettings", "run_bevameter"]

_SHEAR = STATE_NAMES.index("shear_force_n")
_JX = STATE_NAMES.index("shear_x")


@dataclass(frozen=True)
class BevameterSettings:
    """The test programme (SI units)."""

    plate_radius_m: float = REFERENCE_PAD_RADIUS_M
    load_n: float = 121.2 * GRAVITY_MPS2 / 3
    """Default: one foot's share of the robot on a tripod (396 N)."""
    shear_displacement_m: float = 0.05
    ramp_s: float = 8.0
    """Loading time (s): slow enough to be quasi-static (the plate curve within 1.3 % of Bekker)."""
    hold_s: float = 1.0
    shear_speed_mps: float = 0.01
    timestep_s: float = 0.001

    def __post_init__(self) -> None:
        if not (math.isfinite(self.load_n) and self.load_n > 0):
            raise ValueError(f"bevameter: load must be > 0 N, got {self.load_n!r}")
        if not (math.isfinite(self.shear_displacement_m) and 0 < self.shear_displacement_m <= 0.5):
            raise ValueError("bevameter: shear displacement must be in (0, 0.5] m, got "
                             f"{self.shear_displacement_m!r}")
        if not (self.ramp_s > 0 and self.hold_s > 0 and self.shear_speed_mps > 0):
            raise ValueError("bevameter: ramp_s, hold_s and shear_speed_mps must be > 0")


@dataclass(frozen=True)
class BevameterResult:
    """Simulated against analytic values, and the two curves."""

    terrain: str
    plate_radius_m: float
    load_n: float
    pressure_pa: float
    sinkage_m: float
    analytic_sinkage_m: float
    residual_sinkage_m: float
    unload_residual_fraction: float
    analytic_unload_residual_fraction: float
    reload_sinkage_m: float
    shear_displacement_m: float
    shear_stress_pa: float
    analytic_shear_stress_pa: float
    pressure_sinkage: tuple[dict[str, float], ...]
    """(pressure_pa, sinkage_m, analytic_sinkage_m) along the first loading."""
    shear_curve: tuple[dict[str, float], ...]
    """(displacement_m, shear_stress_pa, analytic_shear_stress_pa) along the drag."""
    warnings: int
    """MuJoCo warnings raised during the test (0 for a sound run)."""

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


class _Rig:
    """The plate scene stepped in Python (a few thousand cheap steps)."""

    def __init__(self, scene: BevameterScene) -> None:
        self.scene, self.m = scene, scene.model
        self.d = new_data(scene)
        mujoco.mj_forward(self.m, self.d)
        self.state = scene.soil_act_offset

    def step(self, load_n: float, x_target_m: float) -> None:
        self.d.ctrl[0] = PLATE_MASS_KG * GRAVITY_MPS2 - load_n  # total down force = load
        self.d.ctrl[1] = x_target_m
        mujoco.mj_step(self.m, self.d)

    def hold(self, load_n: float, seconds: float, x_target_m: float = 0.0) -> None:
        for _ in range(round(seconds / self.m.opt.timestep)):
            self.step(load_n, x_target_m)

    @property
    def depth_m(self) -> float:
        return float(-self.d.qpos[1])

    def soil(self, index: int) -> float:
        return float(self.d.act[self.state + index])


def run_bevameter(ground: GroundModel, settings: BevameterSettings | None = None
                  ) -> BevameterResult:
    """Run the four tests on ``ground`` (a bekker-wong soil)."""
    s = settings or BevameterSettings()
    if not isinstance(ground, BekkerWong):
        raise ValueError(f"bevameter: {ground.name!r} is a {ground.model} ground; the "
                         "bevameter measures deformable soils (bekker-wong)")
    scene = build_bevameter(ground, s.plate_radius_m, s.timestep_s)
    soil = ground
    rig, dt = _Rig(scene), s.timestep_s
    area = math.pi * s.plate_radius_m ** 2
    curve = []
    n_ramp = round(s.ramp_s / dt)
    for k in range(1, n_ramp + 1):
        load = s.load_n * k / n_ramp
        rig.step(load, 0.0)
        if k % max(1, n_ramp // 40) == 0:
            p = load / area
            curve.append({"pressure_pa": p, "sinkage_m": rig.depth_m,
                          "analytic_sinkage_m": soil.static_sinkage_m(load, s.plate_radius_m)})
    rig.hold(s.load_n, s.hold_s)
    sinkage = rig.depth_m
    for k in range(n_ramp // 2, -1, -1):
        rig.step(s.load_n * k / (n_ramp // 2), 0.0)
    rig.hold(0.0, s.hold_s)
    residual = rig.depth_m
    for k in range(1, n_ramp // 2 + 1):
        rig.step(s.load_n * k / (n_ramp // 2), 0.0)
    rig.hold(s.load_n, s.hold_s)
    reload = rig.depth_m
    shear = _shear(rig, soil, s, area)
    target = min(shear, key=lambda r: abs(r["displacement_m"] - s.shear_displacement_m))
    p_max = s.load_n / area
    return BevameterResult(
        terrain=ground.name, plate_radius_m=s.plate_radius_m, load_n=s.load_n, pressure_pa=p_max,
        sinkage_m=sinkage, analytic_sinkage_m=soil.static_sinkage_m(s.load_n, s.plate_radius_m),
        residual_sinkage_m=residual, unload_residual_fraction=residual / sinkage,
        analytic_unload_residual_fraction=1.0 - p_max / soil.unloading_pa_per_m / sinkage,
        reload_sinkage_m=reload, shear_displacement_m=target["displacement_m"],
        shear_stress_pa=target["shear_stress_pa"],
        analytic_shear_stress_pa=target["analytic_shear_stress_pa"],
        pressure_sinkage=tuple(curve), shear_curve=tuple(shear),
        warnings=int(sum(w.number for w in rig.d.warning)))


def _shear(rig: _Rig, soil: BekkerWong, s: BevameterSettings,
           area: float) -> list[dict[str, float]]:
    """Drag the loaded plate to past the shear displacement; the curve every millimetre."""
    dt, p = s.timestep_s, s.load_n / area
    n = round((s.shear_displacement_m * 1.2) / (s.shear_speed_mps * dt))
    out, last = [], -1.0
    for k in range(1, n + 1):
        rig.step(s.load_n, s.shear_speed_mps * dt * k)
        j = abs(rig.soil(_JX))
        if j - last >= 1e-3:
            last = j
            out.append({"displacement_m": j, "shear_stress_pa": rig.soil(_SHEAR) / area,
                        "analytic_shear_stress_pa": float(soil.shear_stress_pa(p, j))})
    return out
