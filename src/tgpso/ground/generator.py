"""Seeded terrain files: a family and a difficulty in [0, 1] -> a terrain TOML text.

Families and what the difficulty d maps to (the seed picks the direction of slopes and steps
and seeds the roughness and the obstacles; ``tgpso terrains --generate``):

- ``flat``: no surface (d has no effect);
- ``slope``: a slope of 25 d degrees, uphill or downhill;
- ``rough``: roughness of rms 0.05 d m over a wavelength of 0.5 - 0.3 d m;
- ``steps``: steps of 0.12 d m, up or down, every 0.5 - 0.2 d m;
- ``obstacles``: blocks up to 0.15 d m high, 0.5 + 1.5 d per square metre;
- ``mixed``: a slope of 15 d degrees, roughness of rms 0.03 d m over 0.4 m and blocks up to
  0.08 d m high at d per square metre.

The ground is the rock preset, or ``soil`` (a preset name: a deformable soil or another Table 1
ground) under any family's surface.  The same arguments give the same bytes.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from tgpso.ground.base import GroundModel
from tgpso.ground.presets import DEFAULT_TERRAIN, TERRAIN_PRESETS
from tgpso.ground.surface import FLAT, Surface

__all__ = ["FAMILIES", "family_surface", "generated_name", "terrain_toml"]

FAMILIES = ("flat", "slope", "rough", "steps", "obstacles", "mixed")
"""The generator's terrain families."""

_FILE_KEYS = {
    "spring-damper": {"stiffness_n_per_m": "stiffness", "damping_ns_per_m": "damping",
                      "static_friction": "static_friction",
                      "dynamic_friction": "dynamic_friction", "density_kg_per_m3": "density"},
    "bekker-wong": {"n": "n", "kc": "kc", "kphi": "kphi", "cohesion_pa": "cohesion",
                    "friction_angle_deg": "friction_angle", "shear_modulus_m": "shear_modulus",
                    "density_kg_per_m3": "density", "unloading_pa_per_m": "unloading_stiffness"},
}
"""A ground record's keys -> the terrain file's, per model."""


def _check(family: str, difficulty: float, seed: int) -> None:
    if family not in FAMILIES:
        raise ValueError(f"unknown terrain family {family!r}; families: {', '.join(FAMILIES)}")
    if isinstance(difficulty, bool) or not isinstance(difficulty, (int, float)) or not (
            0.0 <= difficulty <= 1.0):
        raise ValueError(f"difficulty must be a number in [0, 1], got {difficulty!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")


def family_surface(family: str, difficulty: float, seed: int) -> Surface:
    """The surface of ``family`` at ``difficulty`` (0 to 1) for ``seed`` (module docstring)."""
    _check(family, difficulty, seed)
    d = float(difficulty)
    sign = 1.0 if np.random.default_rng([seed, 2]).random() < 0.5 else -1.0
    if family == "slope":
        return Surface(slope_deg=sign * 25.0 * d)
    if family == "rough":
        return Surface(roughness_rms_m=0.05 * d, roughness_wavelength_m=0.5 - 0.3 * d, seed=seed)
    if family == "steps":
        return Surface(step_height_m=sign * 0.12 * d, step_run_m=0.5 - 0.2 * d)
    if family == "obstacles":
        return Surface(obstacle_height_m=0.15 * d, obstacle_density=0.5 + 1.5 * d, seed=seed)
    if family == "mixed":
        return Surface(slope_deg=sign * 15.0 * d, roughness_rms_m=0.03 * d,
                       roughness_wavelength_m=0.4, obstacle_height_m=0.08 * d,
                       obstacle_density=d, seed=seed)
    return FLAT


def generated_name(family: str, difficulty: float, seed: int, ground: str = "rock") -> str:
    return f"{family}-d{float(difficulty):g}-s{seed}" + ("" if ground == "rock" else f"-{ground}")


def _toml_value(value: object) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _ground_rows(ground: GroundModel, name: str) -> list[str]:
    record: Mapping[str, object] = ground.as_dict()
    rows = [f"name = {_toml_value(name)}", f"model = {_toml_value(ground.model)}"]
    if ground.terrain_class is not None:
        rows.append(f"class = {_toml_value(ground.terrain_class)}")
    rows += [f"{key} = {_toml_value(float(record[field]))}"  # type: ignore[arg-type]
             for field, key in _FILE_KEYS[ground.model].items()]
    if "gravity_mps2" in record:
        rows.append(f"gravity_mps2 = {_toml_value(float(record['gravity_mps2']))}"  # type: ignore[arg-type]
                    )
    rows.append(f"note = {_toml_value(f'{ground.name} preset: {ground.note}')}")
    return rows


def terrain_toml(family: str, difficulty: float, seed: int, soil: str | None = None) -> str:
    """The terrain file of ``family`` at ``difficulty`` for ``seed`` on the rock preset or on
    the preset ``soil``; one-line ValueErrors."""
    surface = family_surface(family, difficulty, seed)
    if soil is not None and soil not in TERRAIN_PRESETS:
        raise ValueError(f"unknown soil preset {soil!r}; presets: {', '.join(TERRAIN_PRESETS)}")
    ground = TERRAIN_PRESETS[soil] if soil is not None else DEFAULT_TERRAIN
    args = f"--generate {family} --difficulty {float(difficulty):g} --seed {seed}"
    if soil is not None:
        args += f" --soil {soil}"
    lines = [f"# Generated by `tgpso terrains {args}`: the same arguments give the same file.",
             *_ground_rows(ground, generated_name(family, difficulty, seed, ground.name))]
    if not surface.is_flat:
        lines += ["", "[surface]", *(f"{k} = {_toml_value(v)}"
                                      for k, v in surface.as_dict().items())]
    return "\n".join(lines) + "\n"
