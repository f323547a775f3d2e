"""`tgpso bevameter --terrain SOIL [--plate-radius R] [--load N] [--shear-displacement J]
[--plot F.png] [--json]`: plate sinkage and shear tests in simulation, against Bekker/Janosi."""

from __future__ import annotations

import argparse
from pathlib import Path

from tgpso.cli.common import dumps, terrain_arg
from tgpso.cli.flags import from_flags
from tgpso.cli.outputs import check_out_file
from tgpso.tasks.bevameter import BevameterSettings, run_bevameter

_DEFAULTS = BevameterSettings()


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bevameter", help="virtual bevameter: plate sinkage and shear on a soil",
        description="Press a plate into a deformable soil, unload and reload it, and shear it, "
        "in simulation; compare the sinkage and shear stress with Bekker's and Janosi's "
        "formulas.")
    p.add_argument("--terrain", required=True, type=terrain_arg,
                   help="a bekker-wong soil: preset (see `tgpso terrains`) or .toml file")
    p.add_argument("--plate-radius", type=float, default=_DEFAULTS.plate_radius_m, metavar="M",
                   help=f"plate radius in m (default {_DEFAULTS.plate_radius_m:g}: the foot pad)")
    p.add_argument("--load", type=float, default=_DEFAULTS.load_n, metavar="N",
                   help=f"plate load in N (default {_DEFAULTS.load_n:.1f}: one tripod foot)")
    p.add_argument("--shear-displacement", type=float, default=_DEFAULTS.shear_displacement_m,
                   metavar="M", help="shear displacement in m at which the stress is read "
                   f"(default {_DEFAULTS.shear_displacement_m:g})")
    p.add_argument("--plot", type=Path, default=None, metavar="F.png",
                   help="draw the pressure-sinkage and shear curves")
    p.add_argument("--json", action="store_true", help="print one JSON object with the curves")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    check_out_file(args.plot, "--plot", suffixes=(".png",))
    from tgpso.model.bevameter import build_bevameter

    def plate(plate_radius_m: float = _DEFAULTS.plate_radius_m) -> object:
        return build_bevameter(args.terrain, plate_radius_m)  # compiles in milliseconds

    from_flags(plate, {"plate_radius_m": "--plate-radius"}, plate_radius_m=args.plate_radius)
    settings = from_flags(BevameterSettings, {"plate_radius_m": "--plate-radius",
                                              "load_n": "--load",
                                              "shear_displacement_m": "--shear-displacement"},
                          plate_radius_m=args.plate_radius, load_n=args.load,
                          shear_displacement_m=args.shear_displacement)
    result = run_bevameter(args.terrain, settings)
    record = result.to_dict()
    if args.plot is not None:
        from tgpso.analysis.figures.soil import write_bevameter_figure

        write_bevameter_figure(record, args.plot)
    if args.json:
        print(dumps(record))
        return 0
    r = result
    print(f"virtual bevameter on {r.terrain}: plate r = {r.plate_radius_m:g} m, load "
          f"{r.load_n:.1f} N ({r.pressure_pa / 1e3:.2f} kPa)")
    rows = [("static sinkage (m)", r.sinkage_m, r.analytic_sinkage_m),
            ("residual after unloading (fraction)", r.unload_residual_fraction,
             r.analytic_unload_residual_fraction),
            ("re-loaded sinkage (m)", r.reload_sinkage_m, r.analytic_sinkage_m),
            (f"shear stress at {r.shear_displacement_m:.4f} m (Pa)", r.shear_stress_pa,
             r.analytic_shear_stress_pa)]
    print(f"  {'':<40}{'simulated':>12}{'analytic':>12}")
    for label, sim, ana in rows:
        print(f"  {label:<40}{sim:>12.5g}{ana:>12.5g}")
    if r.warnings:
        print(f"  MuJoCo warnings: {r.warnings}")
    if args.plot is not None:
        print(f"wrote {args.plot}")
    return 0
