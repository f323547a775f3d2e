"""Courses: a straight run of ground patches, from an inline spec or a TOML file.

Inline: ``"rock:4,dry-sand:4,wet-loam:4"``, each item ``TERRAIN:LENGTH_M`` with TERRAIN a
preset name or a terrain ``.toml`` path; optionally ``@START_M`` at the end
(``"rock:4,sand:4@0.5"``) to start the first patch at x = START_M instead of 0.

TOML file (``.toml``)::

    start_x_m = 0.0            # optional, m: where the first patch starts
    [[patch]]
    terrain = "rock"           # a preset name or a terrain .toml path (relative to this file)
    length_m = 4.0
    [[patch]]
    length_m = 4.0
    [patch.ground]             # or an inline terrain table, keys as in a terrain file
    model = "bekker-wong"
    name = "my-loam"
    ...
    [[patch]]
    terrain = "rock"
    length_m = 3.0
    [patch.surface]            # optional: this patch's shape (tgpso.ground.surface), in
    slope_deg = 10.0           # place of the terrain's own; rigid grounds only for now

The robot starts standing at x = 0; the first patch also reaches back behind the start and the
last one on past the finish (``GroundLayout.from_lengths``), so the course proper is
[start_x_m, start_x_m + total length).  Every problem is one ValueError line.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from tgpso.ground.base import GroundModel
from tgpso.ground.files import ground_from_table, resolve_terrain
from tgpso.ground.patches import GroundLayout
from tgpso.ground.surface import surface_from_table
from tgpso.tomlfile import read_toml

__all__ = ["Course", "course_from_spec", "course_from_toml", "parse_course"]

_INLINE_HELP = "expected TERRAIN:LENGTH_M[,TERRAIN:LENGTH_M...][@START_M], e.g. rock:4,dry-sand:4"
_PATCH_KEYS = ("terrain", "ground", "length_m", "surface")


@dataclass(frozen=True)
class Course:
    """Patches of given lengths (m) from ``start_x_m`` (m) along world x."""

    segments: tuple[tuple[GroundModel, float], ...]
    """(ground, length m) in walking order."""
    start_x_m: float = 0.0
    spec: str = ""
    """The text it was read from (recorded with results)."""

    def __post_init__(self) -> None:
        if not self.segments:
            raise ValueError("course: needs at least one patch")
        if not math.isfinite(self.start_x_m):
            raise ValueError(f"course: start_x_m must be a finite number, got {self.start_x_m}")
        for ground, length in self.segments:
            if not (isinstance(length, (int, float)) and math.isfinite(length) and length > 0):
                raise ValueError(f"course: patch {ground.name} needs a positive length in m, "
                                 f"got {length!r}")

    @property
    def length_m(self) -> float:
        return float(sum(length for _, length in self.segments))

    @property
    def stop_x_m(self) -> float:
        """Where the course ends (m): the finish line."""
        return self.start_x_m + self.length_m

    def edges_m(self) -> tuple[float, ...]:
        """Patch boundaries along x (m), start to finish (len = patches + 1)."""
        edges = [self.start_x_m]
        for _, length in self.segments:
            edges.append(edges[-1] + length)
        return tuple(edges)

    def layout(self) -> GroundLayout:
        return GroundLayout.from_lengths(self.segments, self.start_x_m)

    def as_dict(self) -> dict[str, Any]:
        return {"spec": self.spec, "start_x_m": self.start_x_m, "length_m": self.length_m,
                "patches": [{"terrain": g.name, "class": g.terrain_class, "model": g.model,
                             "length_m": length}
                            | ({} if g.surface.is_flat else {"surface": g.surface.as_dict()})
                            for g, length in self.segments]}


def parse_course(text: str) -> Course:
    """A course from an inline spec or a ``.toml`` path (see the module docstring)."""
    if text.strip().lower().endswith(".toml"):  # an inline item always ends in a number
        return course_from_toml(text.strip())
    return course_from_spec(text)


def course_from_spec(text: str) -> Course:
    """A course from ``TERRAIN:LENGTH_M,...[@START_M]``."""
    body, start = text.strip(), 0.0
    if "@" in body:
        body, _, start_text = body.rpartition("@")
        start = _number(start_text, f"course {text!r}: start {start_text!r}")
    if not body:
        raise ValueError(f"course {text!r}: no patches; {_INLINE_HELP}")
    segments = []
    for item in body.split(","):
        name, sep, length_text = item.strip().rpartition(":")
        if not sep or not name.strip():
            raise ValueError(f"course {text!r}: item {item.strip()!r} is not TERRAIN:LENGTH_M; "
                             f"{_INLINE_HELP}")
        length = _number(length_text, f"course {text!r}: length of {name.strip()!r}")
        if not length > 0:
            raise ValueError(f"course {text!r}: patch {name.strip()!r} needs a positive length "
                             f"in m, got {length_text.strip()!r}")
        segments.append((resolve_terrain(name.strip()), length))
    return Course(tuple(segments), start, text.strip())


def course_from_toml(path: str | os.PathLike[str]) -> Course:
    """A course from a TOML file (see the module docstring)."""
    p = Path(path)
    origin = f"course file {p}"
    data = read_toml(p, origin)
    unknown = sorted(set(data) - {"start_x_m", "patch"})
    if unknown:
        raise ValueError(f"{origin}: unknown key(s) {', '.join(unknown)}; expected start_x_m "
                         "(optional) and [[patch]] tables")
    start = data.get("start_x_m", 0.0)
    if isinstance(start, bool) or not isinstance(start, (int, float)):
        raise ValueError(f"{origin}: start_x_m must be a number, got {start!r}")
    patches = data.get("patch")
    if not isinstance(patches, list) or not patches:
        raise ValueError(f"{origin}: needs at least one [[patch]] table with terrain (or an "
                         "inline [patch.ground] table) and length_m")
    segments = [_patch(entry, k, p, origin) for k, entry in enumerate(patches, 1)]
    return Course(tuple(segments), float(start), str(p))


def _patch(entry: object, k: int, path: Path, origin: str) -> tuple[GroundModel, float]:
    ground, length = _patch_ground(entry, k, path, origin)
    if isinstance(entry, Mapping) and "surface" in entry:
        where = f"{origin}: patch {k}"
        surface = surface_from_table(entry["surface"], where)
        try:
            ground = replace(ground, surface=surface)  # type: ignore[type-var]
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None
    return ground, length


def _patch_ground(entry: object, k: int, path: Path, origin: str
                  ) -> tuple[GroundModel, float]:
    where = f"{origin}: patch {k}"
    if not isinstance(entry, Mapping):
        raise ValueError(f"{where}: must be a table")
    unknown = sorted(set(entry) - set(_PATCH_KEYS))
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {', '.join(unknown)}; expected terrain or "
                         "ground, length_m, and optionally surface")
    if ("terrain" in entry) == ("ground" in entry):
        raise ValueError(f"{where}: give exactly one of terrain (preset or .toml path) or an "
                         "inline ground table")
    length = entry.get("length_m")
    if isinstance(length, bool) or not isinstance(length, (int, float)):
        raise ValueError(f"{where}: length_m must be a number (m), got {length!r}")
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"{where}: length_m must be positive, got {length!r}")
    if "ground" in entry:
        table = entry["ground"]
        if not isinstance(table, Mapping):
            raise ValueError(f"{where}: ground must be a table of terrain keys")
        return ground_from_table(table, where), float(length)
    terrain = entry["terrain"]
    if not isinstance(terrain, str):
        raise ValueError(f"{where}: terrain must be a string, got {terrain!r}")
    if terrain.lower().endswith(".toml") and not Path(terrain).is_absolute():
        terrain = str(path.parent / terrain)
    try:
        return resolve_terrain(terrain), float(length)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{what} is not a number; {_INLINE_HELP}") from None
    if not math.isfinite(value):
        raise ValueError(f"{what} must be finite; {_INLINE_HELP}")
    return value
