"""`tgpso terrains [--json]`: list the terrain presets."""

from __future__ import annotations

import argparse

from tgpso.cli.common import dumps
from tgpso.ground import (
    BEKKER_WONG_KEYS,
    GROUND_MODELS,
    SOIL_PRESETS_VERSION,
    SPRING_DAMPER_KEYS,
    TERRAIN_PRESETS,
    TERRAIN_PRESETS_VERSION,
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "terrains", help="list terrain presets",
        description="List the terrain presets (Table 1 grounds and deformable soils) with their "
        "parameters, and the keys a user terrain .toml file takes.")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    if args.json:
        print(dumps({"version": TERRAIN_PRESETS_VERSION, "soil_version": SOIL_PRESETS_VERSION,
                     "presets": {k: v.as_dict() for k, v in TERRAIN_PRESETS.items()}}))
        return 0
    print(f"terrain presets (Table 1 version {TERRAIN_PRESETS_VERSION}, soils version "
          f"{SOIL_PRESETS_VERSION})")
    # column widths from the content (at least the historical 11 and 15), a space between
    wn = max(11, 1 + max(map(len, TERRAIN_PRESETS)))
    wm = max(15, 1 + max(len(t.model) for t in TERRAIN_PRESETS.values()))
    print(f"  {'name':<{wn}}{'model':<{wm}}{'class':<6}  parameters; note")
    for name, t in TERRAIN_PRESETS.items():
        print(f"  {name:<{wn}}{t.model:<{wm}}{t.terrain_class or '-':<6}  {t.describe()}; "
              f"{t.note}")
    print(f"user terrains: a .toml file with model = {' | '.join(GROUND_MODELS)}; "
          f"spring-damper (the default) keys: {', '.join(SPRING_DAMPER_KEYS)} (optional class, "
          f"note); bekker-wong keys: {', '.join(BEKKER_WONG_KEYS)} (optional "
          "unloading_stiffness, note)")
    return 0
