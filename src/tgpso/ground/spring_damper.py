"""The paper's ground (Table 1): a spring-damper contact Fn = kp x + kd x' in SI units.

How it enters a scene: an explicit MuJoCo contact pair between each foot and each of its
patches, whose solref realises kp and kd in SI.  MuJoCo's direct solref (-stiffness, -damping)
is not N/m: its reference acceleration is aref = -b v - k imp r with k = stiffness / dmax^2,
b = damping / dmax, and the constraint's regulariser is R = (1 - d)/d * A with A the contact's
approximate diagonal inverse mass (``body_invweight0`` of the foot's body; the world adds
nothing).  In quasi-static contact the force is aref / R, so choosing

    stiffness = kp (1 - d) A,   damping = kd (1 - d) A,   solimp = (d, d, width, 0.5, 2)

(a flat impedance d = dmax) gives F = kp x + kd x' with x the penetration, in N.  The elliptic
friction cone keeps the normal row's A equal to the translational inverse weight; the pyramidal
cone spreads the normal force over the pyramid edges and breaks the identity.  The static
sinkage test in tests/ground/test_spring_damper.py checks the identity on the compiled model.

Forces per step: none of its own (MuJoCo's contact solver does it all); state per rollout: none.
Measurement: the foot force is MuJoCo's ``touch`` sensor on each foot's site (the sum of the
normal forces of the contacts inside it); the true sinkage is the penetration below the
patch's surface, which on this ground springs back, so the undisturbed surface is the surface.

Pure Python: no MuJoCo import here (the scene compiles what this writes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from tgpso.ground.base import (
    MODEL_KEY_DEFAULT,
    STANDARD_GRAVITY_MPS2,
    check_gravity,
    check_surface,
    check_terrain_class,
    gravity_record,
    surface_note,
    surface_record,
)
from tgpso.ground.surface import FLAT, Surface

__all__ = [
    "RigidContactSettings",
    "SpringDamper",
    "cap_stiffness",
    "damping_from_ratio",
    "stiffness_from_material",
]


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


@dataclass(frozen=True)
class RigidContactSettings:
    """MuJoCo-side settings of the rigid foot contact (the same for every spring-damper patch)."""

    impedance: float = 0.9
    """d = dmax of the flat solimp; any 0 < d < 1 works, the mapping compensates for it."""
    impedance_width_m: float = 0.001
    condim: int = 3
    friction: str = "static"
    """Which of the terrain's coefficients MuJoCo's single Coulomb coefficient takes."""

    def __post_init__(self) -> None:
        if not 0.0 < self.impedance < 1.0:
            raise ValueError("contact: impedance must be in (0, 1)")
        if self.condim not in (1, 3, 4, 6):
            raise ValueError("contact: condim must be 1, 3, 4 or 6")
        if self.friction not in ("static", "dynamic"):
            raise ValueError("contact: friction must be 'static' or 'dynamic'")

    def solimp(self) -> tuple[float, float, float, float, float]:
        d = self.impedance
        return (d, d, self.impedance_width_m, 0.5, 2.0)


@dataclass(frozen=True)
class SpringDamper:
    """Contact parameters of one spring-damper ground.

    stiffness_n_per_m (kp, N/m) and damping_ns_per_m (kd, N s/m) define Fn = kp x + kd x';
    static_friction >= dynamic_friction > 0 are Coulomb coefficients (MuJoCo uses one: the
    static value); density_kg_per_m3 is the soil's bulk density; terrain_class is which of the
    paper's classes (rock, sand, clay) it stands for, or None; note says where the numbers
    come from; gravity_mps2 is the gravity it lies in (m/s^2, Earth by default).
    """

    model: ClassVar[str] = MODEL_KEY_DEFAULT
    uses_rigid_contact: ClassVar[bool] = True
    """Feet touch it through MuJoCo contact pairs (no forces of its own)."""
    state_per_foot: ClassVar[int] = 0
    """It keeps no state: the surface springs back."""

    name: str
    stiffness_n_per_m: float
    damping_ns_per_m: float
    static_friction: float
    dynamic_friction: float
    density_kg_per_m3: float
    note: str = ""
    terrain_class: str | None = None
    gravity_mps2: float = STANDARD_GRAVITY_MPS2
    surface: Surface = FLAT
    """The shape of the ground (flat: z = 0, the paper's ground)."""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ValueError(f"terrain: name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.note, str):
            raise ValueError(f"terrain {self.name}: note must be a string")
        check_surface(self.surface, self.name)
        check_terrain_class(self.terrain_class, self.name)
        check_gravity(self.gravity_mps2, self.name)
        for field_name in ("stiffness_n_per_m", "damping_ns_per_m", "static_friction",
                           "dynamic_friction", "density_kg_per_m3"):
            value = getattr(self, field_name)
            if not _is_number(value) or not math.isfinite(value):
                raise ValueError(
                    f"terrain {self.name}: {field_name} must be a finite number, got {value!r}"
                )
        where = f"terrain {self.name}"
        if self.stiffness_n_per_m <= 0:
            raise ValueError(
                f"{where}: stiffness_n_per_m must be > 0, got {self.stiffness_n_per_m:g}"
            )
        if self.damping_ns_per_m < 0:
            raise ValueError(
                f"{where}: damping_ns_per_m must be >= 0, got {self.damping_ns_per_m:g}"
            )
        if not 0 < self.dynamic_friction <= self.static_friction:
            raise ValueError(
                f"{where}: need 0 < dynamic_friction <= static_friction, got"
                f" dynamic {self.dynamic_friction:g}, static {self.static_friction:g}"
            )
        if self.density_kg_per_m3 <= 0:
            raise ValueError(
                f"{where}: density_kg_per_m3 must be > 0, got {self.density_kg_per_m3:g}"
            )

    def as_dict(self) -> dict[str, object]:
        """Plain dict of all fields and the model key (for results files)."""
        return {
            "model": self.model,
            "name": self.name,
            "terrain_class": self.terrain_class,
            "stiffness_n_per_m": self.stiffness_n_per_m,
            "damping_ns_per_m": self.damping_ns_per_m,
            "static_friction": self.static_friction,
            "dynamic_friction": self.dynamic_friction,
            "density_kg_per_m3": self.density_kg_per_m3,
            "note": self.note,
        } | gravity_record(self.gravity_mps2) | surface_record(self.surface)

    def describe(self) -> str:
        """One line for scene comments and listings."""
        g = "" if self.gravity_mps2 == STANDARD_GRAVITY_MPS2 else (
            f", g = {self.gravity_mps2:g} m/s^2")
        return (f"spring-damper kp = {self.stiffness_n_per_m:g} N/m, kd = "
                f"{self.damping_ns_per_m:g} N s/m, friction static {self.static_friction:g} / "
                f"dynamic {self.dynamic_friction:g}{g}{surface_note(self.surface)}")

    # ---- how it enters a scene ---------------------------------------------------------------
    def friction_coefficient(self, settings: RigidContactSettings) -> float:
        return self.static_friction if settings.friction == "static" else self.dynamic_friction

    def solref_direct(self, inverse_mass_per_kg: float,
                      settings: RigidContactSettings) -> tuple[float, float]:
        """MuJoCo's direct (negative) solref that realises kp and kd in SI for one contact."""
        if inverse_mass_per_kg <= 0:
            raise ValueError("contact: inverse mass must be positive")
        scale = (1.0 - settings.impedance) * inverse_mass_per_kg
        return (-self.stiffness_n_per_m * scale, -self.damping_ns_per_m * scale)

    def contact_pair_xml(self, pair_name: str, foot_geom: str, floor_geom: str,
                         inverse_mass_per_kg: float, settings: RigidContactSettings) -> str:
        """The <pair> row between one foot and one patch of this ground."""
        mu = self.friction_coefficient(settings)
        imp = " ".join(f"{v:g}" for v in settings.solimp())
        k, b = self.solref_direct(inverse_mass_per_kg, settings)
        return (f'    <pair name="{pair_name}" geom1="{foot_geom}" geom2="{floor_geom}" '
                f'condim="{settings.condim}" friction="{mu:g} {mu:g} 0.005 0.0001 0.0001" '
                f'solref="{k:.9g} {b:.9g}" solimp="{imp}"/>')

    # ---- how it is measured ------------------------------------------------------------------
    @staticmethod
    def sensor_rows(foot_sites: tuple[str, ...]) -> list[str]:
        """MuJoCo sensors this ground's measurement needs: a touch sensor per foot site."""
        return [f'    <touch name="{f}_force" site="{f}"/>' for f in foot_sites]

    @staticmethod
    def foot_force_n(sensor_block: np.ndarray, ground_state: np.ndarray | None = None
                     ) -> np.ndarray:
        """(T, 6) normal foot forces (N) from the (T, 6) touch sensor block (a view)."""
        return sensor_block


def cap_stiffness(
    terrain: SpringDamper, max_stiffness_n_per_m: float, *, name: str | None = None
) -> SpringDamper:
    """``terrain`` with kp capped at max_stiffness_n_per_m (N/m) and kd scaled by the square
    root of the reduction, keeping the damping ratio kd / (2 sqrt(kp m)) for any mass m.
    Unchanged (apart from the name) if kp is already at or below the cap."""
    if not _is_number(max_stiffness_n_per_m) or not max_stiffness_n_per_m > 0:
        raise ValueError(f"max_stiffness_n_per_m must be > 0, got {max_stiffness_n_per_m!r}")
    scale = min(1.0, max_stiffness_n_per_m / terrain.stiffness_n_per_m)
    return replace(
        terrain,
        name=terrain.name if name is None else name,
        stiffness_n_per_m=terrain.stiffness_n_per_m * scale,
        damping_ns_per_m=terrain.damping_ns_per_m * math.sqrt(scale),
    )


def stiffness_from_material(
    shear_modulus_pa: float, poisson_ratio: float, contact_radius_m: float
) -> float:
    """Contact stiffness kp = 4 G r / (1 - nu) in N/m (paper eq. 3; rigid circular punch).

    shear_modulus_pa: G (Pa); poisson_ratio: nu in (-1, 0.5]; contact_radius_m: r (m).
    """
    if not shear_modulus_pa > 0:
        raise ValueError(f"shear_modulus_pa must be > 0, got {shear_modulus_pa!r}")
    if not -1.0 < poisson_ratio <= 0.5:
        raise ValueError(f"poisson_ratio must be in (-1, 0.5], got {poisson_ratio!r}")
    if not contact_radius_m > 0:
        raise ValueError(f"contact_radius_m must be > 0, got {contact_radius_m!r}")
    return 4.0 * shear_modulus_pa * contact_radius_m / (1.0 - poisson_ratio)


def damping_from_ratio(stiffness_n_per_m: float, damping_ratio: float, mass_kg: float) -> float:
    """Contact damping kd = 2 zeta sqrt(kp m) in N s/m (paper eq. 4).

    stiffness_n_per_m: kp (N/m); damping_ratio: zeta (>= 0, 1 = critical); mass_kg: the mass
    the contact carries (kg), e.g. the robot's mass over the number of stance feet.
    """
    if not stiffness_n_per_m > 0:
        raise ValueError(f"stiffness_n_per_m must be > 0, got {stiffness_n_per_m!r}")
    if not damping_ratio >= 0:
        raise ValueError(f"damping_ratio must be >= 0, got {damping_ratio!r}")
    if not mass_kg > 0:
        raise ValueError(f"mass_kg must be > 0, got {mass_kg!r}")
    return 2.0 * damping_ratio * math.sqrt(stiffness_n_per_m * mass_kg)
