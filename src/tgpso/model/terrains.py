"""Terrain contact parameters: presets (SPEC section 3, Table 1), user TOML files, helpers.

Pure Python: no MuJoCo here (the mapping to MuJoCo's solver parameters lives with the scene).
The force law is Fn = kp x + kd x' in SI units (x = foot penetration in m).

Presets (``TERRAIN_PRESETS``, versioned by ``TERRAIN_PRESETS_VERSION``; record both in every
results file):

- ``rock`` (the default): Table 1 rock with its stiffness capped at 3e7 N/m and its damping
  scaled by sqrt(3e7 / 3e9) so the damping ratio is unchanged (kd = 1.8e4 N s/m).  Sinkage
  stays at microns; it runs at dt = 1 ms.
- ``rock-exact``: Table 1 rock, kp = 3e9 N/m; SPEC: needs dt <= 0.15 ms to stay stable.
- ``sand``, ``clay``: Table 1 as printed.

User terrains come from a TOML file with the keys ``name``, ``stiffness`` (N/m), ``damping``
(N s/m), ``static_friction``, ``dynamic_friction``, ``density`` (kg/m^3) and an optional
``note``; see ``src/tgpso/data/example_terrain.toml``.
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = [
    "DEFAULT_TERRAIN",
    "ROCK_STIFFNESS_CAP_N_PER_M",
    "TERRAIN_PRESETS",
    "TERRAIN_PRESETS_VERSION",
    "TOML_KEYS",
    "TerrainParams",
    "cap_stiffness",
    "damping_from_ratio",
    "example_terrain_path",
    "load_terrain_toml",
    "preset_names",
    "resolve_terrain",
    "stiffness_from_material",
]

TERRAIN_PRESETS_VERSION = "1"
"""Bump whenever a preset's numbers change, so results stay comparable."""

ROCK_STIFFNESS_CAP_N_PER_M = 3e7
"""Stiffness of the default (capped) rock, N/m."""

TOML_KEYS: tuple[str, ...] = (
    "name",
    "stiffness",
    "damping",
    "static_friction",
    "dynamic_friction",
    "density",
)
"""Required keys of a terrain TOML file (units: N/m, N s/m, -, -, kg/m^3)."""
_OPTIONAL_TOML_KEYS: tuple[str, ...] = ("note",)


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


@dataclass(frozen=True)
class TerrainParams:
    """Contact parameters of one ground.

    stiffness_n_per_m (kp, N/m) and damping_ns_per_m (kd, N s/m) define Fn = kp x + kd x';
    static_friction >= dynamic_friction > 0 are Coulomb coefficients (MuJoCo uses one: the
    static value); density_kg_per_m3 is the soil's bulk density; note says where the numbers
    come from.
    """

    name: str
    stiffness_n_per_m: float
    damping_ns_per_m: float
    static_friction: float
    dynamic_friction: float
    density_kg_per_m3: float
    note: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ValueError(f"terrain: name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.note, str):
            raise ValueError(f"terrain {self.name}: note must be a string")
        for field_name in (
            "stiffness_n_per_m",
            "damping_ns_per_m",
            "static_friction",
            "dynamic_friction",
            "density_kg_per_m3",
        ):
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

    def as_dict(self) -> dict[str, float | str]:
        """Plain dict of all fields (for results files)."""
        return {
            "name": self.name,
            "stiffness_n_per_m": self.stiffness_n_per_m,
            "damping_ns_per_m": self.damping_ns_per_m,
            "static_friction": self.static_friction,
            "dynamic_friction": self.dynamic_friction,
            "density_kg_per_m3": self.density_kg_per_m3,
            "note": self.note,
        }


def cap_stiffness(
    terrain: TerrainParams, max_stiffness_n_per_m: float, *, name: str | None = None
) -> TerrainParams:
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


_TABLE1 = "SPEC section 3, Table 1 (paper)"
_ROCK_EXACT = TerrainParams(
    "rock-exact", 3e9, 1.8e5, 0.55, 0.52, 1800.0,
    note=f"{_TABLE1}; paper-exact rock: needs dt <= 0.15 ms to stay stable",
)  # fmt: skip
_ROCK = cap_stiffness(_ROCK_EXACT, ROCK_STIFFNESS_CAP_N_PER_M, name="rock")
_ROCK = replace(
    _ROCK,
    note=(
        f"capped default: {_TABLE1} rock with kp capped at {ROCK_STIFFNESS_CAP_N_PER_M:g} N/m"
        " and kd scaled by sqrt(3e7/3e9) (same damping ratio); stable at dt = 1 ms,"
        " sinkage still microns. Paper-exact values: rock-exact"
    ),
)
_SAND = TerrainParams("sand", 9.1e6, 9000.0, 0.65, 0.60, 1700.0, note=_TABLE1)
_CLAY = TerrainParams("clay", 1.7e6, 3900.0, 0.55, 0.50, 1600.0, note=_TABLE1)

TERRAIN_PRESETS: MappingProxyType[str, TerrainParams] = MappingProxyType(
    {t.name: t for t in (_ROCK, _ROCK_EXACT, _SAND, _CLAY)}
)
"""Read-only mapping of preset name -> parameters."""

DEFAULT_TERRAIN = _ROCK


def preset_names() -> tuple[str, ...]:
    """Names of the terrain presets, default first."""
    return tuple(TERRAIN_PRESETS)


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


def _expected_keys() -> str:
    return (
        "expected keys: name (string), stiffness (N/m), damping (N s/m), static_friction,"
        " dynamic_friction, density (kg/m^3); optional: note (string)"
    )


def load_terrain_toml(path: str | os.PathLike[str]) -> TerrainParams:
    """Read a user terrain from a TOML file; every problem is one ValueError line naming the
    file, the problem and the expected keys."""
    p = Path(path)
    try:
        with p.open("rb") as fh:
            data: dict[str, Any] = tomllib.load(fh)
    except FileNotFoundError:
        raise ValueError(f"terrain file {p}: not found") from None
    except OSError as exc:
        raise ValueError(f"terrain file {p}: cannot read ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        msg = str(exc).splitlines()[0] if str(exc) else "syntax error"
        raise ValueError(f"terrain file {p}: not valid TOML ({msg}); {_expected_keys()}") from None
    missing = [k for k in TOML_KEYS if k not in data]
    unknown = sorted(set(data) - set(TOML_KEYS) - set(_OPTIONAL_TOML_KEYS))
    if missing:
        raise ValueError(f"terrain file {p}: missing {', '.join(missing)}; {_expected_keys()}")
    if unknown:
        raise ValueError(
            f"terrain file {p}: unknown key(s) {', '.join(unknown)}; {_expected_keys()}"
        )
    for key in ("name", *_OPTIONAL_TOML_KEYS):
        if key in data and not isinstance(data[key], str):
            raise ValueError(
                f"terrain file {p}: {key} must be a string, got {type(data[key]).__name__};"
                f" {_expected_keys()}"
            )
    for key in TOML_KEYS[1:]:
        if not _is_number(data[key]):
            raise ValueError(
                f"terrain file {p}: {key} must be a number, got {type(data[key]).__name__}"
                f" {data[key]!r}; {_expected_keys()}"
            )
    try:
        return TerrainParams(
            name=data["name"],
            stiffness_n_per_m=float(data["stiffness"]),
            damping_ns_per_m=float(data["damping"]),
            static_friction=float(data["static_friction"]),
            dynamic_friction=float(data["dynamic_friction"]),
            density_kg_per_m3=float(data["density"]),
            note=data.get("note", f"user terrain from {p}"),
        )
    except ValueError as exc:
        raise ValueError(f"terrain file {p}: {exc}") from None


def resolve_terrain(name_or_path: str | os.PathLike[str]) -> TerrainParams:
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
