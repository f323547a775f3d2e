"""The soil optimum's band under its unmeasured parameters, for a results folder's report.

A results folder may hold ``sensitivity/<terrain>/sensitivity.json`` (written by
``tgpso sensitivity --out RESULTS/sensitivity/<terrain>``): the terrain's optimum re-polished
with each uncertain soil or robot parameter at either end of its plausible range.  The report
shows, per terrain, the nominal reward and the band of the re-optimised reward over the
variants, overall and per parameter, beside the comparison's own numbers: a difference between
methods smaller than the band is a difference the soil's parameters do not settle.

Only sensitivity.json is read; a file that cannot be read is a one-line ValueError.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tgpso.results.files import read_json
from tgpso.results.layout import SENSITIVITY_FILE

__all__ = ["SENSITIVITY_COLUMNS", "SENSITIVITY_DIR", "SENSITIVITY_FILE", "band_rows"]

SENSITIVITY_DIR = "sensitivity"
# SENSITIVITY_FILE (sensitivity.json) is what ``tgpso sensitivity`` writes
# (``tgpso.landscape.sensitivity_run``); its name is the results layout's
SENSITIVITY_COLUMNS = ("terrain", "parameter", "low", "high", "unit", "nominal_reward", "band_min",
                       "band_max", "nominal_gait_min", "nominal_gait_max", "variants")
"""One row per terrain and parameter ("all": every variant): the re-optimised reward's band
(band_min, band_max) and the nominal gait's reward unchanged under the variants."""


def _read(path: Path) -> dict[str, Any]:
    try:
        data = read_json(path)
    except ValueError as exc:
        raise ValueError(f"sensitivity: cannot read {exc}") from None
    if not isinstance(data, dict) or "band" not in data:
        raise ValueError(f"sensitivity: {path} is not a tgpso sensitivity file")
    return data


def band_rows(results_dir: Path, terrains: Sequence[str]) -> list[dict[str, Any]]:
    """The band rows of every terrain of ``terrains`` that has a sensitivity file."""
    rows: list[dict[str, Any]] = []
    for terrain in terrains:
        path = Path(results_dir) / SENSITIVITY_DIR / terrain / SENSITIVITY_FILE
        if not path.is_file():
            continue
        data = _read(path)
        band, ranges = data["band"], {r["parameter"]: r for r in data["ranges"]}
        nominal = band["nominal"]["reoptimised_reward"]
        parts = [("all", band)] + [(p, band["by_parameter"][p]) for p in data["parameters"]]
        for name, part in parts:
            r = ranges.get(name, {})
            rows.append({
                "terrain": terrain, "parameter": name,
                "low": r.get("low", ""), "high": r.get("high", ""), "unit": r.get("unit", ""),
                "nominal_reward": nominal,
                "band_min": part["reoptimised_reward"]["min"],
                "band_max": part["reoptimised_reward"]["max"],
                "nominal_gait_min": part["nominal_gait_reward"]["min"],
                "nominal_gait_max": part["nominal_gait_reward"]["max"],
                "variants": part["reoptimised_reward"]["count"],
            })
    return rows
