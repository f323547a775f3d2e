"""User terrains from TOML files, and resolving a terrain argument (preset name or file).

A file names its ground model with ``model`` (default ``"spring-damper"``, so every file
written before the key existed keeps working) and gives that model's keys (bekker-wong:
``BEKKER_WONG_KEYS``).  Spring-damper keys:
``name``, ``stiffness`` (N/m), ``damping`` (N s/m), ``static_friction``, ``dynamic_friction``,
``density`` (kg/m^3); optional ``class`` (rock, sand or clay: the paper's class it stands for)
and ``note``.  Both models take an optional ``gravity_mps2`` (m/s^2, default 9.81): the
gravity the ground lies in (a lunar soil at 1.62).  An optional ``[surface]`` table shapes
the ground (slope, roughness, steps, obstacles: ``tgpso.ground.surface``; on either model).
See ``src/tgpso/data/example_terrain.toml``.
Every problem is one ValueError line naming the file, the problem and the expected keys.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import replace
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from tgpso.ground.base import MODEL_KEY_DEFAULT, STANDARD_GRAVITY_MPS2, GroundModel
from tgpso.ground.bekker_wong import BekkerWong, default_unloading_pa_per_m
from tgpso.ground.presets import TERRAIN_PRESETS, preset_names
from tgpso.ground.spring_damper import SpringDamper
from tgpso.ground.surface import surface_from_table
from tgpso.tomlfile import read_toml

__all__ = [
    "BEKKER_WONG_KEYS",
    "GROUND_MODELS",
    "SPRING_DAMPER_KEYS",
    "example_terrain_path",
    "ground_from_table",
    "load_terrain_toml",
    "resolve_terrain",
]

SPRING_DAMPER_KEYS: tuple[str, ...] = (
    "name", "stiffness", "damping", "static_friction", "dynamic_friction", "density",
)
"""Required keys of a spring-damper terrain (units: N/m, N s/m, -, -, kg/m^3)."""
_SPRING_DAMPER_OPTIONAL = ("model", "class", "note", "gravity_mps2")


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _spring_damper_keys() -> str:
    return ("expected keys: name (string), stiffness (N/m), damping (N s/m), static_friction,"
            " dynamic_friction, density (kg/m^3); optional: model = \"spring-damper\","
            " class (rock, sand or clay), note (string), gravity_mps2 (m/s^2, default 9.81)")


def _spring_damper(data: Mapping[str, Any], origin: str) -> SpringDamper:
    missing = [k for k in SPRING_DAMPER_KEYS if k not in data]
    unknown = sorted(set(data) - set(SPRING_DAMPER_KEYS) - set(_SPRING_DAMPER_OPTIONAL))
    if missing:
        raise ValueError(f"{origin}: missing {', '.join(missing)}; {_spring_damper_keys()}")
    if unknown:
        raise ValueError(f"{origin}: unknown key(s) {', '.join(unknown)}; "
                         f"{_spring_damper_keys()}")
    for key in ("name", "class", "note"):
        if key in data and not isinstance(data[key], str):
            raise ValueError(f"{origin}: {key} must be a string, got "
                             f"{type(data[key]).__name__}; {_spring_damper_keys()}")
    numbers = [*SPRING_DAMPER_KEYS[1:], *(k for k in ("gravity_mps2",) if k in data)]
    for key in numbers:
        if not _is_number(data[key]):
            raise ValueError(f"{origin}: {key} must be a number, got {type(data[key]).__name__}"
                             f" {data[key]!r}; {_spring_damper_keys()}")
    try:
        return SpringDamper(
            name=data["name"],
            stiffness_n_per_m=float(data["stiffness"]),
            damping_ns_per_m=float(data["damping"]),
            static_friction=float(data["static_friction"]),
            dynamic_friction=float(data["dynamic_friction"]),
            density_kg_per_m3=float(data["density"]),
            note=data.get("note", f"user terrain from {origin}"),
            terrain_class=data.get("class"),
            gravity_mps2=float(data.get("gravity_mps2", STANDARD_GRAVITY_MPS2)),
        )
    except ValueError as exc:
        raise ValueError(f"{origin}: {exc}") from None


BEKKER_WONG_KEYS: tuple[str, ...] = (
    "name", "model", "class", "n", "kc", "kphi", "cohesion", "friction_angle", "shear_modulus",
    "density",
)
"""Required keys of a bekker-wong soil (SI: N/m^(n+1), N/m^(n+2), Pa, degrees, m, kg/m^3)."""
_BEKKER_WONG_OPTIONAL = ("unloading_stiffness", "note", "gravity_mps2")


def _bekker_wong_keys() -> str:
    return ("expected keys: name, model = \"bekker-wong\", class (rock, sand or clay), n, kc "
            "(N/m^(n+1)), kphi (N/m^(n+2)), cohesion (Pa), friction_angle (degrees), "
            "shear_modulus (Janosi K, m), density (kg/m^3); optional: unloading_stiffness "
            "(Pa/m), note, gravity_mps2 (m/s^2, default 9.81)")


def _bekker_wong(data: Mapping[str, Any], origin: str) -> BekkerWong:
    missing = [k for k in BEKKER_WONG_KEYS if k not in data]
    unknown = sorted(set(data) - set(BEKKER_WONG_KEYS) - set(_BEKKER_WONG_OPTIONAL))
    if missing or unknown:
        what = (f"missing {', '.join(missing)}" if missing
                else f"unknown key(s) {', '.join(unknown)}")
        raise ValueError(f"{origin}: {what}; {_bekker_wong_keys()}")
    for key in ("name", "class", "note"):
        if key in data and not isinstance(data[key], str):
            raise ValueError(f"{origin}: {key} must be a string; {_bekker_wong_keys()}")
    numbers = [k for k in (*BEKKER_WONG_KEYS[3:], "unloading_stiffness", "gravity_mps2")
               if k in data]
    for key in numbers:
        if not _is_number(data[key]):
            raise ValueError(f"{origin}: {key} must be a number, got {data[key]!r}; "
                             f"{_bekker_wong_keys()}")
    n, kc, kphi = (float(data[k]) for k in ("n", "kc", "kphi"))
    gravity = float(data.get("gravity_mps2", STANDARD_GRAVITY_MPS2))
    try:
        soil = BekkerWong(
            name=data["name"], n=n, kc=kc, kphi=kphi, cohesion_pa=float(data["cohesion"]),
            friction_angle_deg=float(data["friction_angle"]),
            shear_modulus_m=float(data["shear_modulus"]), density_kg_per_m3=float(data["density"]),
            unloading_pa_per_m=float(data.get("unloading_stiffness", 1.0)),
            terrain_class=data["class"], note=data.get("note", f"user soil from {origin}"),
            gravity_mps2=gravity)
    except ValueError as exc:
        raise ValueError(f"{origin}: {exc}") from None
    if "unloading_stiffness" in data:
        return soil
    return replace(soil, unloading_pa_per_m=default_unloading_pa_per_m(n, kc, kphi, gravity))


GROUND_MODELS: Mapping[str, Callable[[Mapping[str, Any], str], GroundModel]] = MappingProxyType(
    {SpringDamper.model: _spring_damper, BekkerWong.model: _bekker_wong}
)
"""TOML ``model`` key -> reader of that model's table (a mapping and its origin for errors)."""


def ground_from_table(data: Mapping[str, Any], origin: str) -> GroundModel:
    """A ground from one TOML table (a file's top level, or an inline table of a course); its
    optional ``[surface]`` table (``tgpso.ground.surface.SURFACE_KEYS``) shapes it."""
    model = data.get("model", MODEL_KEY_DEFAULT)
    if model not in GROUND_MODELS:
        raise ValueError(f"{origin}: unknown model {model!r}; models: "
                         f"{', '.join(GROUND_MODELS)}")
    if "surface" not in data:
        return GROUND_MODELS[model](data, origin)
    surface = surface_from_table(data["surface"], origin)
    ground = GROUND_MODELS[model]({k: v for k, v in data.items() if k != "surface"}, origin)
    try:
        return replace(ground, surface=surface)  # type: ignore[type-var]
    except ValueError as exc:
        raise ValueError(f"{origin}: {exc}") from None


def load_terrain_toml(path: str | os.PathLike[str]) -> GroundModel:
    """Read a user terrain from a TOML file (one-line ValueErrors)."""
    origin = f"terrain file {Path(path)}"
    return ground_from_table(read_toml(path, origin, _spring_damper_keys()), origin)


def resolve_terrain(name_or_path: str | os.PathLike[str]) -> GroundModel:
    """A preset by name, or a user terrain from a path ending in ``.toml``."""
    text = os.fspath(name_or_path)
    if isinstance(name_or_path, os.PathLike) or text.lower().endswith(".toml"):
        return load_terrain_toml(text)
    try:
        return TERRAIN_PRESETS[text]
    except KeyError:
        raise ValueError(
            f"unknown terrain {text!r}; presets: {', '.join(preset_names())},"
            " or a path to a .toml file"
        ) from None


def example_terrain_path() -> Path:
    """Path of the example user terrain shipped with the package."""
    return Path(str(resources.files("tgpso") / "data" / "example_terrain.toml"))
