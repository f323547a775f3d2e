"""The interface every ground model implements, and the registry of models by TOML key.

A ground model is a frozen dataclass of its parameters that knows
- how it enters a scene: ``uses_rigid_contact`` grounds are touched through MuJoCo contact
  pairs (``contact_pair_xml``); a ground that computes its own foot forces every step (the
  Bekker-Wong soil, ``ground/bekker_wong.py``) turns rigid contact off over its patches and
  applies forces to the foot bodies;
- which forces it applies each step (none for a rigid-contact ground) and what state it keeps
  per rollout (none for a rigid-contact ground);
- how the foot force and the true sinkage are measured for it (``sensor_rows`` and
  ``foot_force_n``), so that ``Signals.foot_force_n`` means the same on every ground;
- which of the paper's terrain classes it stands for (``terrain_class``: behaviour is keyed on
  this attribute, never on the name);
- the gravity it lies in (``gravity_mps2``: a lunar soil is at lunar gravity; the scene sets
  MuJoCo's gravity from its patches, which must agree, and the cost of transport divides by
  the weight there).

A new model is one module with such a dataclass, registered in ``tgpso.ground.files`` under
its ``model`` key; the shared contract test (tests/ground/test_contract.py) then covers it.

A *force ground* (``ForceGround``: ``uses_rigid_contact`` off) applies its own forces inside
MuJoCo's step: the soil engine (``tgpso.sim.soil_engine``) looks its force law up by the
ground's ``model`` key (``soil_engine.FORCE_LAWS``), never by its class, reads the law's
parameter row from ``force_params()``, and gives the law the surface under each pad (its
height and normal, from the patch's ``surface``).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np

from tgpso.ground.surface import Surface
from tgpso.terrain.classify import TerrainClass

__all__ = ["MODEL_KEY_DEFAULT", "STANDARD_GRAVITY_MPS2", "ForceGround", "GroundModel",
           "check_gravity",
           "check_surface", "check_terrain_class", "gravity_record", "surface_note",
           "surface_record"]

MODEL_KEY_DEFAULT = "spring-damper"
"""The ``model`` key of a terrain file that names none: the paper's Table 1 contact."""
STANDARD_GRAVITY_MPS2 = 9.81
"""Gravity of a ground that names none (m/s^2): Earth, as the paper's (and the robot's
``GRAVITY_MPS2``)."""


@runtime_checkable
class GroundModel(Protocol):
    """What the scene, the simulator and the results files need of a ground."""

    model: ClassVar[str]
    """TOML ``model`` key, e.g. "spring-damper"."""
    uses_rigid_contact: ClassVar[bool]
    """True: feet touch it through MuJoCo contact pairs and it applies no forces of its own."""
    state_per_foot: ClassVar[int]
    """Floats of state it keeps per foot and rollout (0: none; a soil keeps its footprints)."""

    @property
    def name(self) -> str: ...

    @property
    def note(self) -> str: ...

    @property
    def terrain_class(self) -> str | None:
        """The paper's class it stands for ("rock", "sand", "clay": a ``TerrainClass`` value)
        or None for an unclassed ground."""
        ...

    @property
    def gravity_mps2(self) -> float:
        """Gravitational acceleration where this ground lies (m/s^2, > 0; Earth 9.81)."""
        ...

    @property
    def surface(self) -> Surface:
        """The shape of its ground (``tgpso.ground.surface``; flat: z = 0)."""
        ...

    def as_dict(self) -> dict[str, Any]: ...

    def describe(self) -> str: ...

    def contact_pair_xml(self, pair_name: str, foot_geom: str, floor_geom: str,
                         inverse_mass_per_kg: float, settings: Any) -> str:
        """The MuJoCo <pair> between a foot and a patch (rigid-contact grounds only)."""
        ...

    @staticmethod
    def sensor_rows(foot_sites: tuple[str, ...]) -> list[str]:
        """MJCF sensor rows this model's measurement needs (once per scene, whatever the number
        of its patches), placed after the robot's own sensors."""
        ...

    @staticmethod
    def foot_force_n(sensor_block: np.ndarray, ground_state: np.ndarray | None = None
                     ) -> np.ndarray:
        """(T, 6) normal foot forces (N) from this model's (T, k) sensor values and the
        scene's (T, w) soil state."""
        ...


@runtime_checkable
class ForceGround(GroundModel, Protocol):
    """A ground that applies its own foot forces inside MuJoCo's step (``uses_rigid_contact``
    False) and keeps ``state_per_foot`` floats of state per pad and rollout.  The soil engine
    runs the force law registered under its ``model`` key (``tgpso.sim.soil_engine``: the
    Bekker-Wong soil's is ``tgpso.ground.soil_law.soil_step_on``) with this row."""

    def force_params(self) -> np.ndarray:
        """The (k,) parameter row its force law reads (float64)."""
        ...


def check_gravity(gravity_mps2: object, name: str) -> None:
    """ValueError unless ``gravity_mps2`` is a finite number > 0 (m/s^2)."""
    if (isinstance(gravity_mps2, bool) or not isinstance(gravity_mps2, (int, float))
            or not math.isfinite(gravity_mps2) or gravity_mps2 <= 0):
        raise ValueError(f"terrain {name}: gravity_mps2 must be a finite number > 0 (m/s^2), "
                         f"got {gravity_mps2!r}")


def gravity_record(gravity_mps2: float) -> dict[str, float]:
    """``{"gravity_mps2": g}`` for a ground's record, empty at standard gravity: records made
    before gravity was a ground property stay valid, and read back at 9.81."""
    return {} if gravity_mps2 == STANDARD_GRAVITY_MPS2 else {"gravity_mps2": gravity_mps2}


def check_surface(surface: object, name: str) -> None:
    """TypeError unless ``surface`` is a ``Surface``."""
    if not isinstance(surface, Surface):
        raise TypeError(f"terrain {name}: surface must be a Surface, got "
                        f"{type(surface).__name__}")


def surface_record(surface: Surface) -> dict[str, object]:
    """``{"surface": {...}}`` for a ground's record, empty for a flat surface: records of flat
    grounds stay as they were."""
    return {} if surface.is_flat else {"surface": surface.as_dict()}


def surface_note(surface: Surface) -> str:
    """What ``describe`` appends for a surface ("" for a flat one)."""
    return "" if surface.is_flat else f"; surface: {surface.describe()}"


def check_terrain_class(terrain_class: str | None, name: str) -> None:
    """ValueError unless ``terrain_class`` is None or one of the paper's classes."""
    if terrain_class is not None and terrain_class not in tuple(TerrainClass):
        raise ValueError(f"terrain {name}: class must be one of {', '.join(TerrainClass)}, "
                         f"got {terrain_class!r}")
