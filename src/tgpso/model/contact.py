"""Mapping the paper's contact law Fn = kp x + kd x' (SI units) onto MuJoCo's soft contact.

MuJoCo's direct solref (-stiffness, -damping) is not N/m: its reference acceleration is
aref = -b v - k imp r with k = stiffness / dmax^2, b = damping / dmax, and the constraint's
regulariser is R = (1 - d)/d * A with A the contact's approximate diagonal inverse mass
(``body_invweight0`` of the foot's body; the world adds nothing).  In quasi-static contact the
force is aref / R, so choosing

    stiffness = kp (1 - d) A,   damping = kd (1 - d) A,   solimp = (d, d, width, 0.5, 2)

(a flat impedance d = dmax) gives F = kp x + kd x' with x the penetration, in N.  The elliptic
friction cone keeps the normal row's A equal to the translational inverse weight; the pyramidal
cone spreads the normal force over the pyramid edges and breaks the identity.  The static
sinkage test in tests/model/test_contact.py checks the identity on the compiled model.
"""

from __future__ import annotations

from dataclasses import dataclass

from tgpso.model.terrains import TerrainParams


@dataclass(frozen=True)
class ContactSettings:
    """MuJoCo-side settings of the rigid foot contact."""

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


def solref_direct(
    terrain: TerrainParams, inverse_mass_per_kg: float, settings: ContactSettings
) -> tuple[float, float]:
    """MuJoCo's direct (negative) solref that realises kp and kd in SI for one contact."""
    if inverse_mass_per_kg <= 0:
        raise ValueError("contact: inverse mass must be positive")
    scale = (1.0 - settings.impedance) * inverse_mass_per_kg
    return (-terrain.stiffness_n_per_m * scale, -terrain.damping_ns_per_m * scale)


def solimp(settings: ContactSettings) -> tuple[float, float, float, float, float]:
    d = settings.impedance
    return (d, d, settings.impedance_width_m, 0.5, 2.0)


def friction_coefficient(terrain: TerrainParams, settings: ContactSettings) -> float:
    if settings.friction == "static":
        return terrain.static_friction
    return terrain.dynamic_friction
