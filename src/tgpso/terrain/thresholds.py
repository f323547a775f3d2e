"""Thresholds from reference sinkages (SPEC section 4), and their small JSON file.

The ``tgpso calibrate`` command measures the mean stance sinkage of a fixed gait on each
reference terrain and passes it to ``thresholds_from_reference``: each threshold sits at the
geometric mean of its two neighbouring references (sinkage spans decades, so the midpoint on
a log scale is the fair one).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path

from tgpso.results.files import write_atomic
from tgpso.terrain.classify import TerrainClass, Thresholds

FILE_FORMAT = 1
"""Version of the thresholds JSON layout."""


def thresholds_from_reference(sinkage_by_terrain: Mapping[str, float],
                              source: str = "calibrated from reference sinkage") -> Thresholds:
    """Thresholds at sqrt(rock * sand) and sqrt(sand * clay) of reference sinkages (m).

    ``sinkage_by_terrain`` needs positive finite values for "rock", "sand" and "clay", strictly
    increasing in that order (other keys are ignored).
    """
    missing = [name for name in TerrainClass if name not in sinkage_by_terrain]
    if missing:
        raise ValueError(f"calibrate: missing reference sinkage for {', '.join(missing)}")
    refs = [float(sinkage_by_terrain[name]) for name in TerrainClass]
    got = {c.value: v for c, v in zip(TerrainClass, refs, strict=True)}
    if not all(math.isfinite(v) and v > 0 for v in refs):
        raise ValueError(f"calibrate: reference sinkages must be positive and finite, got {got}")
    if not refs[0] < refs[1] < refs[2]:
        raise ValueError("calibrate: reference sinkages must increase strictly rock < sand < "
                         f"clay, got {got}")
    rock, sand, clay = refs
    return Thresholds(math.sqrt(rock * sand), math.sqrt(sand * clay), source)


MEASURED_REFERENCE_SINKAGE_M = {"rock": 1.2894e-05, "sand": 4.2801e-05, "clay": 2.2331e-04}
"""Mean stance sinkage (m) of the fixed gait on the reference terrains, measured by
``tgpso calibrate`` (MuJoCo 4.0.1, dt 1 ms, terrain presets version 1; SPEC's prototype saw
0.015 / 0.05 / 0.25 mm).  Over a 200-gait survey of the box the resulting thresholds
classify 100 % / 99.5 % / 99.5 % of rock / sand / clay gaits correctly."""
CALIBRATED_THRESHOLDS = thresholds_from_reference(
    MEASURED_REFERENCE_SINKAGE_M,
    source="calibrated v1: fixed gait on rock 0.0129 mm, sand 0.0428 mm, clay 0.2233 mm",
)
"""Default thresholds: 0.0235 mm (rock/sand) and 0.0978 mm (sand/clay)."""

MEASURED_SOIL_REFERENCE_SINKAGE_M = {"rock": 1.29035e-05, "sand": 1.898781e-02,
                                     "clay": 9.022302e-02}
"""Mean stance sinkage (m) of the fixed gait on rock, dry-sand (class sand) and wet-loam (class
clay), measured by ``tgpso calibrate --references rock,dry-sand,wet-loam`` (soil presets
version 2, physics version 2, dt 1 ms).  Version 1 (soil presets 1: cohesive drag on unloaded
pads, whole-pad fresh pressure) read 20.19 / 103.6 mm."""
SOIL_THRESHOLDS = thresholds_from_reference(
    MEASURED_SOIL_REFERENCE_SINKAGE_M,
    source="soil v2: fixed gait on rock 0.0129 mm, dry-sand 18.99 mm, wet-loam 90.22 mm",
)
"""Thresholds for deformable ground: 0.49 mm (rock/sand) and 41.4 mm (sand/clay)
(``--thresholds soil``)."""


def thresholds_to_dict(thresholds: Thresholds,
                       references_m: Mapping[str, float] | None = None) -> dict[str, object]:
    """The JSON-ready record of thresholds (and optionally the references they came from)."""
    record: dict[str, object] = {
        "format": FILE_FORMAT,
        "sand_m": thresholds.sand_m,
        "clay_m": thresholds.clay_m,
        "source": thresholds.source,
    }
    if references_m is not None:
        record["reference_sinkage_m"] = {k: float(v) for k, v in references_m.items()}
    return record


def write_thresholds(path: str | os.PathLike[str], thresholds: Thresholds,
                     references_m: Mapping[str, float] | None = None) -> None:
    """Write thresholds as JSON, atomically (temporary file in the same folder, then rename)."""
    target = Path(path)
    text = json.dumps(thresholds_to_dict(thresholds, references_m), indent=2) + "\n"
    write_atomic(target, text)


def thresholds_from_dict(record: Mapping[str, object], origin: str = "thresholds") -> Thresholds:
    """Thresholds from a record made by ``thresholds_to_dict``; clear errors if malformed."""
    if record.get("format") != FILE_FORMAT:
        raise ValueError(f"{origin}: unsupported format {record.get('format')!r} "
                         f"(expected {FILE_FORMAT})")
    missing = [key for key in ("sand_m", "clay_m", "source") if key not in record]
    if missing:
        raise ValueError(f"{origin}: missing key(s) {', '.join(missing)}")
    source = record["source"]
    if not isinstance(source, str):
        raise ValueError(f"{origin}: source must be a string")
    sand_m, clay_m = _number(record, "sand_m", origin), _number(record, "clay_m", origin)
    try:
        return Thresholds(sand_m, clay_m, source)
    except ValueError as exc:
        raise ValueError(f"{origin}: {exc}") from None


def _number(record: Mapping[str, object], key: str, origin: str) -> float:
    value = record[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{origin}: {key} must be a number, got {value!r}")
    return float(value)


def read_thresholds(path: str | os.PathLike[str]) -> Thresholds:
    """Read thresholds written by ``write_thresholds``; ValueError naming the file if bad."""
    try:
        record = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: cannot read thresholds ({exc})") from None
    if not isinstance(record, dict):
        raise ValueError(f"{path}: expected a JSON object")
    return thresholds_from_dict(record, origin=str(path))
