"""`tgpso model --terrain T --out scene.xml`: write the scene MJCF for MuJoCo's viewer."""

from __future__ import annotations

import argparse
from pathlib import Path

from tgpso.cli.common import UsageError, terrain_arg
from tgpso.cli.flags import check_time_step
from tgpso.cli.outputs import check_out_file
from tgpso.model.scene import build_scene


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "model", help="write the MJCF scene of the robot on a terrain",
        description="Write the MuJoCo scene (robot, ground, lights) of a terrain as an MJCF "
        "file, to open in MuJoCo's viewer.")
    p.add_argument("--terrain", required=True, type=terrain_arg, help="preset or .toml file")
    p.add_argument("--out", required=True, type=Path, help="output .xml path")
    p.add_argument("--dt", type=float, default=0.001, help="physics time step (s)")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    check_out_file(args.out, "--out")
    scene = build_scene(args.terrain, physics=check_time_step(args.dt))
    try:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(scene.xml)
    except OSError as exc:
        raise UsageError(f"--out: cannot write {args.out}: {exc.strerror}") from None
    print(f"wrote {args.out} (view with: python -m mujoco.viewer --mjcf={args.out})")
    if not args.terrain.uses_rigid_contact:
        print("note: on deformable soil the feet have no contact; the soil forces come from "
              "tgpso's soil engine, which MuJoCo's viewer does not run (the robot sinks)")
    return 0
