"""`tgpso terrains [--json]`: list the terrain presets."""

from __future__ import annotations

import argparse

from tgpso.cli.common import dumps
from tgpso.model.terrains import TERRAIN_PRESETS, TERRAIN_PRESETS_VERSION, TOML_KEYS


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("terrains", help="list terrain presets")
    p.add_argument("--json", action="store_true")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    if args.json:
        print(dumps({"version": TERRAIN_PRESETS_VERSION,
                     "presets": {k: v.as_dict() for k, v in TERRAIN_PRESETS.items()}}))
        return 0
    print(f"terrain presets (version {TERRAIN_PRESETS_VERSION})")
    print(f"  {'name':<11}{'kp (N/m)':>10}{'kd (N s/m)':>12}{'mu_s':>6}{'mu_d':>6}{'rho':>6}  note")
    for name, t in TERRAIN_PRESETS.items():
        print(f"  {name:<11}{t.stiffness_n_per_m:>10.3g}{t.damping_ns_per_m:>12.3g}"
              f"{t.static_friction:>6.2f}{t.dynamic_friction:>6.2f}{t.density_kg_per_m3:>6.0f}"
              f"  {t.note}")
    print(f"user terrains: a .toml file with keys {', '.join(TOML_KEYS)}")
    return 0
