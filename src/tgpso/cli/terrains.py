"""`tgpso terrains [--json]`: list the terrain presets; `tgpso terrains --generate FAMILY
--difficulty D --seed S [--soil PRESET] --out F.toml`: write a seeded terrain file."""

from __future__ import annotations

import argparse
from pathlib import Path

from tgpso.cli.common import UsageError, dumps
from tgpso.cli.outputs import check_out_file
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
    g = p.add_argument_group("generator (a seeded terrain file with a surface)")
    g.add_argument("--generate", metavar="FAMILY", default=None,
                   help="flat, slope, rough, steps, obstacles or mixed (docs/MODEL.md, "
                        "Surfaces: what the difficulty maps to)")
    g.add_argument("--difficulty", type=float, default=None, metavar="D",
                   help="0 (flat) to 1 (slope 25 deg, rms 5 cm, steps 12 cm, ...)")
    g.add_argument("--seed", type=int, default=None, metavar="S",
                   help="picks the direction and seeds the roughness and obstacles")
    g.add_argument("--soil", default=None, metavar="PRESET",
                   help="the ground preset under the surface (default rock; a soil such as "
                        "dry-sand too)")
    g.add_argument("--out", type=Path, default=None, metavar="F.toml",
                   help="the terrain file to write")
    p.set_defaults(handler=run)


def _generate(args: argparse.Namespace) -> int:
    from tgpso.ground.generator import FAMILIES, terrain_toml

    if args.generate not in FAMILIES:
        raise UsageError(f"--generate: unknown family {args.generate!r}; families: "
                         f"{', '.join(FAMILIES)}")
    missing = [f for f, v in (("--difficulty", args.difficulty), ("--seed", args.seed),
                              ("--out", args.out)) if v is None]
    if missing:
        raise UsageError(f"--generate needs {', '.join(missing)}")
    if not 0.0 <= args.difficulty <= 1.0:
        raise UsageError(f"--difficulty must be in [0, 1], got {args.difficulty:g}")
    if args.seed < 0:
        raise UsageError(f"--seed must be >= 0, got {args.seed}")
    if args.json:
        raise UsageError("--json lists the presets; --generate writes a file (give one)")
    check_out_file(args.out, "--out")
    text = terrain_toml(args.generate, args.difficulty, args.seed, args.soil)
    args.out.write_text(text, encoding="utf-8")
    print(f"wrote {args.out}")
    return 0


def run(args: argparse.Namespace) -> int:
    if args.generate is not None:
        return _generate(args)
    given = [f for f, v in (("--difficulty", args.difficulty), ("--seed", args.seed),
                            ("--soil", args.soil), ("--out", args.out)) if v is not None]
    if given:
        raise UsageError(f"{', '.join(given)} need --generate FAMILY")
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
