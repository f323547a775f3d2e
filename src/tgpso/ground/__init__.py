"""Ground models behind one interface, the patches a scene's ground is made of, presets and
TOML files.  Pure Python: how a ground enters a MuJoCo scene is written here as MJCF text,
compiled by ``tgpso.model``; nothing here imports MuJoCo.

- ``base``: the ``GroundModel`` interface (every ground has a ``gravity_mps2``, default
  ``STANDARD_GRAVITY_MPS2``); ``spring_damper``: the paper's Table 1 contact
  Fn = kp x + kd x' (SI mapping onto MuJoCo's solver); ``bekker_wong`` and ``soil_law``:
  deformable soil (Bekker pressure-sinkage, footprints, Janosi shear, bulldozing);
  ``patches``: ``Patch``/``GroundLayout``; ``presets``: named, versioned grounds;
  ``files``: user TOML files and ``resolve_terrain``; ``surface``: a ground's shape (slope,
  roughness, steps, obstacles; flat by default), ``relief``: its heights, ``generator``:
  seeded terrain files.
"""

from tgpso.ground.base import MODEL_KEY_DEFAULT, STANDARD_GRAVITY_MPS2, GroundModel
from tgpso.ground.bekker_wong import BekkerWong
from tgpso.ground.files import (
    BEKKER_WONG_KEYS,
    GROUND_MODELS,
    SPRING_DAMPER_KEYS,
    example_terrain_path,
    ground_from_table,
    load_terrain_toml,
    resolve_terrain,
)
from tgpso.ground.patches import GroundLayout, Patch
from tgpso.ground.presets import (
    DEFAULT_TERRAIN,
    LUNAR_GRAVITY_MPS2,
    MARS_GRAVITY_MPS2,
    ROCK_STIFFNESS_CAP_N_PER_M,
    SOIL_PRESETS,
    SOIL_PRESETS_VERSION,
    TERRAIN_PRESETS,
    TERRAIN_PRESETS_VERSION,
    preset_names,
)
from tgpso.ground.spring_damper import (
    RigidContactSettings,
    SpringDamper,
    cap_stiffness,
    damping_from_ratio,
    stiffness_from_material,
)
from tgpso.ground.surface import FLAT, SURFACE_KEYS, Surface

__all__ = [
    "BEKKER_WONG_KEYS",
    "DEFAULT_TERRAIN",
    "FLAT",
    "GROUND_MODELS",
    "LUNAR_GRAVITY_MPS2",
    "MARS_GRAVITY_MPS2",
    "MODEL_KEY_DEFAULT",
    "ROCK_STIFFNESS_CAP_N_PER_M",
    "SOIL_PRESETS",
    "SOIL_PRESETS_VERSION",
    "SPRING_DAMPER_KEYS",
    "STANDARD_GRAVITY_MPS2",
    "SURFACE_KEYS",
    "TERRAIN_PRESETS",
    "TERRAIN_PRESETS_VERSION",
    "BekkerWong",
    "GroundLayout",
    "GroundModel",
    "Patch",
    "RigidContactSettings",
    "SpringDamper",
    "Surface",
    "cap_stiffness",
    "damping_from_ratio",
    "example_terrain_path",
    "ground_from_table",
    "load_terrain_toml",
    "preset_names",
    "resolve_terrain",
    "stiffness_from_material",
]
