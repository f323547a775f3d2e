"""Sinkage thresholds for the robot's own estimate, read from the file their calibration writes.

The one-gait task's thresholds (``tgpso.terrain.CALIBRATED_THRESHOLDS``) are calibrated on the
true sinkage of the fixed gait.  An online controller classifies what the robot estimates
(``tgpso.control.sensing``: the larger of two successive landing estimates) while walking its
gait table's gaits, so its thresholds are calibrated on exactly that: the mean classified value
on one reference ground per class, each walked for 10 s with that class's table gait, and the
thresholds at the geometric means of neighbouring references.  The experiment
(``tgpso.experiments.course_sensing``, run by ``benchmarks/course_sensing.py --write``) writes
what it finds to ``src/tgpso/data/estimate_thresholds.toml``; this module reads that file,
and refuses one whose thresholds are not the geometric means of its references.

Sinkage alone cannot order all grounds by class: Table 1 clay sinks 0.25 mm, dry sand (class
sand) 25 mm, and the clayey-soil preset (class clay) only 2-5 mm.  So there are two sets, one
per family of grounds, chosen for a course by the family its patches belong to (a mission
setting, like the paper's thresholds; never from where the robot is):

- ``ESTIMATE_TABLE1`` (``estimate-table1``) for courses of Table 1 spring-damper grounds
  (references rock, sand, clay with the built-in Table 1 gaits);
- ``ESTIMATE_SOIL`` (``estimate-soil``) for courses with deformable soil (references rock,
  dry-sand, wet-loam with the built-in soil gaits).

Set v3 is calibrated with the gait tables made under physics version 2 (joint work from the
applied servo torque, soil presets 2); v2 used the protocol 2 tables of physics version 1, v1
the protocol 1 tables.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from decimal import Decimal
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from tgpso.terrain.classify import TerrainClass, Thresholds
from tgpso.terrain.thresholds import thresholds_from_reference
from tgpso.tomlfile import read_toml

__all__ = ["ESTIMATE_CALIBRATIONS", "ESTIMATE_SOIL", "ESTIMATE_SOIL_REFERENCE_M",
           "ESTIMATE_TABLE1", "ESTIMATE_TABLE1_REFERENCE_M", "FILE_FORMAT",
           "EstimateCalibration", "agrees_at_stored_digits", "estimate_calibrations_text",
           "estimate_thresholds_path", "read_estimate_calibrations", "round_significant"]

FILE_FORMAT = 1
"""Version of the data file's layout."""
SIGNIFICANT_DIGITS = 5
"""A new set's references are written to this many significant digits: the reproducible part
of a 10 s walk's mean (a re-run agrees to them; MuJoCo versions differ in the last)."""


@dataclass(frozen=True)
class EstimateCalibration:
    """One robot-estimate set as its calibration found it (SI units)."""

    name: str
    """Registry name, e.g. ``estimate-soil``."""
    version: int
    """Bumped whenever the values change; a re-measurement that agrees keeps the version."""
    references: Mapping[str, str]
    """Class -> the reference ground (preset) walked for it."""
    gaits: str
    """Which gaits walked the references, e.g. "built-in soil gaits"."""
    reference_estimate_m: Mapping[str, float]
    """Class -> mean classified estimate (m) on its reference ground."""
    thresholds: Thresholds
    """At the geometric means of neighbouring references; its source is what results record."""
    conditions: str
    """What the references were measured under (MuJoCo, time step, preset and physics
    versions)."""
    command: str
    """The command that writes this set (and, while a re-run agrees, writes it unchanged)."""

    def __post_init__(self) -> None:
        where = f"estimate thresholds {self.name}"
        for field in ("references", "reference_estimate_m"):
            table = getattr(self, field)
            if sorted(table) != sorted(c.value for c in TerrainClass):
                raise ValueError(f"{where}: {field} needs exactly rock, sand, clay, got "
                                 f"{', '.join(table) or 'none'}")
            object.__setattr__(self, field, MappingProxyType(
                {c.value: table[c.value] for c in TerrainClass}))
        want = thresholds_from_reference(self.reference_estimate_m, self.thresholds.source)
        if (want.sand_m, want.clay_m) != (self.thresholds.sand_m, self.thresholds.clay_m):
            raise ValueError(f"{where}: sand_m, clay_m must be the geometric means of the "
                             f"references ({want.sand_m!r}, {want.clay_m!r}), got "
                             f"({self.thresholds.sand_m!r}, {self.thresholds.clay_m!r})")
        if isinstance(self.version, bool) or not isinstance(self.version, int) \
                or self.version < 1:
            raise ValueError(f"{where}: version must be a positive integer, got "
                             f"{self.version!r}")


def round_significant(value: float, digits: int = SIGNIFICANT_DIGITS) -> float:
    """``value`` rounded to ``digits`` significant digits (as its shortest decimal text)."""
    return float(f"{value:.{digits}g}")


def agrees_at_stored_digits(stored: float, measured: float) -> bool:
    """Whether ``measured`` rounds to ``stored`` at the significant digits ``stored`` is
    written with (1.8599e-05 agrees with 1.85992e-05, not with 1.8601e-05)."""
    digits = len(Decimal(repr(stored)).normalize().as_tuple().digits)
    return round_significant(measured, digits) == stored


def estimate_thresholds_path() -> Path:
    """The data file shipped with the package."""
    return Path(str(resources.files("tgpso") / "data" / "estimate_thresholds.toml"))


def _table(record: Mapping[str, Any], key: str, kind: type, where: str) -> dict[str, Any]:
    table = record.get(key)
    if not isinstance(table, Mapping) or not all(
            isinstance(v, kind) and not isinstance(v, bool) for v in table.values()):
        raise ValueError(f"{where}: {key} must be a table of {kind.__name__} by class")
    return {str(k): (float(v) if kind is float else v) for k, v in table.items()}


def _calibration(name: str, record: object, where: str) -> EstimateCalibration:
    if not isinstance(record, Mapping):
        raise ValueError(f"{where}: [{name}] must be a table")
    keys = ("version", "references", "gaits", "reference_estimate_m", "sand_m", "clay_m",
            "source", "conditions", "command")
    missing = [k for k in keys if k not in record]
    if missing:
        raise ValueError(f"{where}: [{name}] misses {', '.join(missing)}")
    try:
        return EstimateCalibration(
            name=name, version=record["version"],
            references=_table(record, "references", str, f"{where}: [{name}]"),
            gaits=str(record["gaits"]),
            reference_estimate_m=_table(record, "reference_estimate_m", float,
                                        f"{where}: [{name}]"),
            thresholds=Thresholds(record["sand_m"], record["clay_m"], str(record["source"])),
            conditions=str(record["conditions"]), command=str(record["command"]))
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None


def read_estimate_calibrations(path: str | os.PathLike[str] | None = None
                               ) -> dict[str, EstimateCalibration]:
    """Every set in the data file (default: the package's), by name; ValueError (one line,
    naming the file) if it is malformed or its thresholds are not its references' means."""
    target = Path(path) if path is not None else estimate_thresholds_path()
    where = f"estimate thresholds file {target}"
    data = read_toml(target, where)
    if data.get("format") != FILE_FORMAT:
        raise ValueError(f"{where}: unsupported format {data.get('format')!r} "
                         f"(expected {FILE_FORMAT})")
    return {name: _calibration(name, record, where)
            for name, record in data.items() if name != "format"}


_HEADER = """\
# The robot-estimate threshold sets (tgpso.terrain.threshold_sets: estimate-*), as the sensing
# calibration found them: written by `python benchmarks/course_sensing.py --write`; do not edit.
# Per set: the mean classified estimate (m) on one reference ground per class, each walked
# 10 s with that class's gait; sand_m = sqrt(rock * sand), clay_m = sqrt(sand * clay) of those
# references (tgpso.terrain.thresholds_from_reference), checked when the file is read.
"""


def _text(value: object) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, float):
        return repr(value)  # round-trips exactly
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{k} = {_text(v)}" for k, v in value.items()) + " }"
    return str(value)


def estimate_calibrations_text(calibrations: Sequence[EstimateCalibration]) -> str:
    """The data file's text for ``calibrations`` (read back by ``read_estimate_calibrations``
    to equal objects)."""
    lines = [_HEADER, f"format = {FILE_FORMAT}"]
    for c in calibrations:
        lines += ["", f"[{c.name}]"]
        fields: dict[str, object] = {
            "version": c.version, "references": c.references, "gaits": c.gaits,
            "reference_estimate_m": c.reference_estimate_m, "sand_m": c.thresholds.sand_m,
            "clay_m": c.thresholds.clay_m, "source": c.thresholds.source,
            "conditions": c.conditions, "command": c.command}
        lines += [f"{k} = {_text(v)}" for k, v in fields.items()]
    return "\n".join(lines) + "\n"


ESTIMATE_CALIBRATIONS: Mapping[str, EstimateCalibration] = MappingProxyType(
    read_estimate_calibrations())
"""The package's sets, by registry name."""
ESTIMATE_TABLE1: Thresholds = ESTIMATE_CALIBRATIONS["estimate-table1"].thresholds
"""0.0282 mm (rock/sand), 0.1013 mm (sand/clay) (set v3)."""
ESTIMATE_SOIL: Thresholds = ESTIMATE_CALIBRATIONS["estimate-soil"].thresholds
"""0.641 mm (rock/sand), 51.0 mm (sand/clay) (set v3)."""
ESTIMATE_TABLE1_REFERENCE_M = ESTIMATE_CALIBRATIONS["estimate-table1"].reference_estimate_m
"""Mean classified estimate (m) on rock, sand, clay."""
ESTIMATE_SOIL_REFERENCE_M = ESTIMATE_CALIBRATIONS["estimate-soil"].reference_estimate_m
"""Mean classified estimate (m) on rock, dry-sand, wet-loam."""
