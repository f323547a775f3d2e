"""Deformable soil: the Bekker-Wong terramechanics ground model.

How it enters a scene: no MuJoCo contact at all over its patches (the feet have no contact
pair with them); every physics step the soil engine (``tgpso.sim.soil_engine``, a compiled
MuJoCo callback) computes each foot pad's soil force with ``tgpso.ground.soil_law`` and
applies it to the foot body.  State per foot and rollout: the footprint, the shear
displacement, the contact flag and the last forces (``soil_law.STATE_NAMES``), kept in the
MuJoCo state (activations of force-free state actuators) so that rollouts, closed-loop
continuation and recording carry it.  Measurement: the foot force is the soil's normal force
from that state; the true sinkage is the pad's depth below the undisturbed surface, along its
normal.  The surface may be any ``Surface`` (slope, roughness, steps, obstacles): the engine
reads its height and normal under each pad.

Parameters follow Wong, *Theory of Ground Vehicles* (4th ed., 2008), chapter 2: n; kc in
N/m^(n+1); kphi in N/m^(n+2); cohesion c in Pa; friction angle phi in degrees; Janosi's shear
deformation modulus K in m; bulk density in kg/m^3; the unloading-reloading slope k_u in Pa/m;
and the gravity the soil lies in (m/s^2: the soil's weight in bulldozing, the scene's gravity).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from tgpso.ground.base import (
    STANDARD_GRAVITY_MPS2,
    check_gravity,
    check_surface,
    check_terrain_class,
    gravity_record,
    surface_note,
    surface_record,
)
from tgpso.ground.soil_state import STATE_NAMES, STATE_WIDTH
from tgpso.ground.surface import FLAT, Surface

__all__ = ["BEKKER_WONG", "REFERENCE_PAD_RADIUS_M", "REFERENCE_PRESSURE_PA", "BekkerWong",
           "default_unloading_pa_per_m"]

BEKKER_WONG = "bekker-wong"
_FN = STATE_NAMES.index("normal_force_n")
REFERENCE_PAD_RADIUS_M = 0.08
REFERENCE_PRESSURE_PA = (121.2 * STANDARD_GRAVITY_MPS2 / 3
                         / (math.pi * REFERENCE_PAD_RADIUS_M ** 2))
"""19.7 kPa: the default pad under one foot of a tripod carrying the 121.2 kg robot on Earth."""


def default_unloading_pa_per_m(n: float, kc: float, kphi: float,
                               gravity_mps2: float = STANDARD_GRAVITY_MPS2) -> float:
    """k_u = 20 p / z at the static sinkage of the reference pad under one foot of a tripod at
    that gravity (19.7 kPa on Earth): unloading then springs back by 5 % of that sinkage (the
    choice behind the presets)."""
    p = REFERENCE_PRESSURE_PA * gravity_mps2 / STANDARD_GRAVITY_MPS2
    k = kc / REFERENCE_PAD_RADIUS_M + kphi
    z = (p / k) ** (1.0 / n)
    return 20.0 * p / z


@dataclass(frozen=True)
class BekkerWong:
    """One soil: Bekker pressure-sinkage, Mohr-Coulomb / Janosi shear, bulldozing (SI)."""

    model: ClassVar[str] = BEKKER_WONG
    uses_rigid_contact: ClassVar[bool] = False
    state_per_foot: ClassVar[int] = STATE_WIDTH

    name: str
    n: float
    """Sinkage exponent (-)."""
    kc: float
    """Cohesive modulus (N/m^(n+1))."""
    kphi: float
    """Frictional modulus (N/m^(n+2))."""
    cohesion_pa: float
    friction_angle_deg: float
    shear_modulus_m: float
    """Janosi-Hanamoto shear deformation modulus K (m)."""
    density_kg_per_m3: float
    unloading_pa_per_m: float
    """Slope k_u of the elastic unloading-reloading line (Pa/m)."""
    terrain_class: str | None = None
    note: str = ""
    """Where the numbers come from (each preset names its sources)."""
    gravity_mps2: float = STANDARD_GRAVITY_MPS2
    """Gravity the soil lies in (m/s^2): its weight in bulldozing, and the scene's gravity."""
    surface: Surface = FLAT
    """The shape of the soil's undisturbed surface: the soil engine presses each pad along the
    surface's normal under it and measures its depth from it (flat: z = 0)."""

    def __post_init__(self) -> None:
        where = f"terrain {self.name}"
        if not isinstance(self.name, str) or not self.name.strip():
            raise ValueError(f"terrain: name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.note, str):
            raise ValueError(f"{where}: note must be a string")
        check_surface(self.surface, self.name)
        check_terrain_class(self.terrain_class, self.name)
        check_gravity(self.gravity_mps2, self.name)
        for key in ("n", "kc", "kphi", "cohesion_pa", "friction_angle_deg", "shear_modulus_m",
                    "density_kg_per_m3", "unloading_pa_per_m"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                    math.isfinite(value)):
                raise ValueError(f"{where}: {key} must be a finite number, got {value!r}")
        checks = {
            "n > 0": self.n > 0,
            "kc >= 0 and kphi >= 0": self.kc >= 0 and self.kphi >= 0,
            "kc + kphi > 0": self.kc + self.kphi > 0,
            "cohesion >= 0": self.cohesion_pa >= 0,
            "0 < friction_angle < 90 degrees": 0 < self.friction_angle_deg < 90,
            "shear_modulus (K) > 0": self.shear_modulus_m > 0,
            "density > 0": self.density_kg_per_m3 > 0,
            "unloading stiffness > 0": self.unloading_pa_per_m > 0,
        }
        bad = [rule for rule, ok in checks.items() if not ok]
        if bad:
            raise ValueError(f"{where}: need {'; '.join(bad)}")

    # ---- analytic soil mechanics (the references the simulation is tested against) -----------
    def modulus(self, radius_m: float) -> float:
        """k = kc / b + kphi for a circular pad of radius b (N/m^(n+2))."""
        return self.kc / radius_m + self.kphi

    def pressure_pa(self, depth_m: float | np.ndarray, radius_m: float) -> np.ndarray:
        """Bekker pressure on fresh soil, p = (kc / b + kphi) z^n (Pa)."""
        z = np.maximum(np.asarray(depth_m, dtype=float), 0.0)
        return self.modulus(radius_m) * z ** self.n

    def static_sinkage_m(self, load_n: float, radius_m: float) -> float:
        """Depth at which a circular pad carrying ``load_n`` stops: (W / (A k))^(1/n) (m)."""
        area = math.pi * radius_m ** 2
        return float((load_n / (area * self.modulus(radius_m))) ** (1.0 / self.n))

    def shear_stress_pa(self, pressure_pa: float, displacement_m: float | np.ndarray) -> np.ndarray:
        """Janosi-Hanamoto: (c + p tan phi)(1 - exp(-j / K)) (Pa) under a pad pressing with
        p >= c (every loaded pad); below that the cohesion acts over the pressed share p / c
        of the area, (min(c, p) + p tan phi)(...), zero at p = 0 (``soil_law``)."""
        p = max(float(pressure_pa), 0.0)
        tau_max = min(self.cohesion_pa, p) + p * math.tan(math.radians(self.friction_angle_deg))
        j = np.abs(np.asarray(displacement_m, dtype=float))
        return tau_max * (1.0 - np.exp(-j / self.shear_modulus_m))

    def params(self) -> np.ndarray:
        """The row ``soil_law.soil_step`` reads (``soil_law.PARAM_NAMES``)."""
        phi = math.radians(self.friction_angle_deg)
        return np.array([self.n, self.kc, self.kphi, self.cohesion_pa, math.tan(phi),
                         self.shear_modulus_m, self.density_kg_per_m3, self.unloading_pa_per_m,
                         math.tan(math.pi / 4 + phi / 2) ** 2, self.gravity_mps2])

    def force_params(self) -> np.ndarray:
        """The force ground's row (``ground.base.ForceGround``): ``params``."""
        return self.params()

    # ---- the GroundModel interface -------------------------------------------------------
    def as_dict(self) -> dict[str, object]:
        record: dict[str, object] = {
                "model": self.model, "name": self.name, "terrain_class": self.terrain_class,
                "n": self.n, "kc": self.kc, "kphi": self.kphi, "cohesion_pa": self.cohesion_pa,
                "friction_angle_deg": self.friction_angle_deg,
                "shear_modulus_m": self.shear_modulus_m,
                "density_kg_per_m3": self.density_kg_per_m3,
                "unloading_pa_per_m": self.unloading_pa_per_m,
                "note": self.note}
        return record | gravity_record(self.gravity_mps2) | surface_record(self.surface)

    def describe(self) -> str:
        g = "" if self.gravity_mps2 == STANDARD_GRAVITY_MPS2 else (
            f", g = {self.gravity_mps2:g} m/s^2")
        return (f"bekker-wong n = {self.n:g}, kc = {self.kc:g} N/m^(n+1), kphi = {self.kphi:g} "
                f"N/m^(n+2), c = {self.cohesion_pa:g} Pa, phi = {self.friction_angle_deg:g} deg, "
                f"K = {self.shear_modulus_m:g} m{g}{surface_note(self.surface)}")

    def contact_pair_xml(self, pair_name: str, foot_geom: str, floor_geom: str,
                         inverse_mass_per_kg: float, settings: object) -> str:
        raise TypeError("bekker-wong ground: no rigid contact pairs (the soil engine applies "
                        "the foot forces)")

    @staticmethod
    def sensor_rows(foot_sites: tuple[str, ...]) -> list[str]:
        return []  # measured from its state, not by MuJoCo sensors

    @staticmethod
    def foot_force_n(sensor_block: np.ndarray, ground_state: np.ndarray | None = None
                     ) -> np.ndarray:
        """(T, 6) normal soil force on each pad (N), from the (T, 6 x STATE_WIDTH) state."""
        if ground_state is None:
            raise ValueError("bekker-wong ground: the foot force needs the ground state")
        t = ground_state.shape[0]
        return ground_state.reshape(t, -1, STATE_WIDTH)[:, :, _FN]
