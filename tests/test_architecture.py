"""The layers of docs/ARCHITECTURE.md: every tgpso module imports only the layers it may.

Read from the source (imports as written, also inside functions), so an arrow that runs back
up fails here before it becomes a cycle or a pure function that needs a simulator.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import tgpso

SRC = Path(tgpso.__file__).parent

# unit -> the tgpso units it may import (besides itself and ``extras``, the one way of
# reporting a missing optional package).  Units are top-level modules and packages; "api" is
# the notebook face, "provenance" records versions.
ALLOWED: dict[str, set[str]] = {
    "extras": set(),
    "tomlfile": set(),
    # results folders: layout, readers and writers; numbers and text only, no tgpso schema
    "results": set(),
    "robot": set(),
    "signals": {"robot"},
    "optim": set(),
    "terrain": {"results"},  # writes its thresholds files atomically
    "gait": {"robot"},
    "metrics": {"robot", "signals"},
    "reward": {"metrics", "terrain"},
    "ground": {"terrain"},
    "model": {"robot", "signals", "gait", "ground"},
    "sim": {"robot", "signals", "ground", "model"},
    # a sensing controller reads stance from the foot forces (metrics.stance) and classifies
    # sinkage (terrain); both are pure NumPy layers below it
    "control": {"robot", "signals", "gait", "sim", "metrics", "terrain", "results"},
    "tasks": {"robot", "signals", "gait", "ground", "model", "sim", "control", "metrics",
              "terrain", "reward"},
    "provenance": {"ground", "reward"},
    "experiments": {"robot", "gait", "ground", "optim", "tasks", "terrain", "reward", "metrics",
                    "provenance", "analysis", "model", "sim", "results"},
    "analysis": {"results"},
    "api": {"gait", "ground", "tasks", "experiments"},
    # render draws recorded runs, or asks tasks to walk a gait: it simulates nothing itself
    "render": {"robot", "gait", "ground", "tasks", "analysis", "results"},
    "cli": {"api", "robot", "gait", "ground", "model", "tasks", "terrain", "reward", "metrics",
            "optim", "experiments", "analysis", "provenance", "sim", "control", "render",
            "results"},
}
"""``analysis`` reads results files only (through ``results``); ``optim`` knows nothing of
robots; ``metrics`` knows nothing of the simulator; nothing below ``sim`` touches MuJoCo (checked
below); only ``render`` (and the command that calls it) touches GL (checked below)."""

NO_MUJOCO = ("robot", "signals", "optim", "terrain", "gait", "metrics", "reward", "ground",
             "analysis", "results")


GL_MODULES = ("OpenGL", "mujoco.egl", "mujoco.osmesa", "mujoco.glfw", "glfw")
"""Imports that open or pick a GL stack: only ``render`` may make them."""


def _unit(path: Path) -> str:
    rel = path.relative_to(SRC)
    return rel.parts[0].removesuffix(".py")


def _imports(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


MODULES = sorted(p for p in SRC.rglob("*.py") if _unit(p) not in ("__init__",))


def test_every_unit_has_a_rule() -> None:
    assert {_unit(p) for p in MODULES} <= set(ALLOWED)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(SRC)))
def test_imports_follow_the_arrows(path: Path) -> None:
    unit = _unit(path)
    for name in _imports(path):
        parts = name.split(".")
        if parts[0] == "tgpso" and len(parts) > 1:
            target = parts[1]
            ok = target in (unit, "extras", "tomlfile") or target in ALLOWED[unit]
            assert ok, f"{unit} imports {name}"
        elif parts[0] == "mujoco":
            assert unit not in NO_MUJOCO, f"{unit} imports {name}"
        if any(name == g or name.startswith(g + ".") for g in GL_MODULES):
            assert unit == "render", f"{unit} imports {name} (GL belongs to render)"


def test_only_render_touches_gl() -> None:
    """MuJoCo's ``Renderer`` (a GL context) is made in render/ alone."""
    for path in MODULES:
        if _unit(path) != "render":
            assert "Renderer(" not in path.read_text(), f"{path.relative_to(SRC)} renders"


def test_render_simulates_nothing() -> None:
    """Render reads recorded runs or asks ``tasks.walk`` for one; the evaluator and the
    simulator are the tasks' (``sim`` is not among render's units above)."""
    for path in MODULES:
        if _unit(path) == "render":
            assert "tgpso.tasks.evaluate" not in _imports(path), path.name


def test_the_package_face_imports_nothing_heavy() -> None:
    assert {n.split(".")[0] for n in _imports(SRC / "__init__.py")} <= {"__future__",
                                                                         "importlib", "typing"}


def test_only_cli_draws_progress() -> None:
    """The experiments report progress as plain data (``experiments/progress.py``); only the
    command line imports a display library to draw it."""
    for path in MODULES:
        if _unit(path) != "cli":
            assert "tqdm" not in {n.split(".")[0] for n in _imports(path)}, path.name


_LOADED = """
import sys
from tgpso.cli import build_parser
from tgpso.gait.params import GaitParams
from tgpso.ground import resolve_terrain
from tgpso.tasks import Evaluator

build_parser()
with Evaluator(resolve_terrain(sys.argv[1])) as evaluator:
    evaluator.evaluate([GaitParams(0.1, 0.05, 2.0)])
print(" ".join(m for m in ("numba", "scipy.stats", "scipy.optimize", "scipy.ndimage")
               if m in sys.modules))
"""


@pytest.mark.parametrize(("terrain", "heavy"), [("rock", ""), ("dry-sand", "numba")])
def test_the_command_line_and_a_walk_load_the_compiler_only_for_soil(terrain: str,
                                                                     heavy: str) -> None:
    """Starting ``tgpso`` and walking on rigid ground load neither numba (the soil engine's
    compiler) nor SciPy's statistics, optimisation or image modules: each costs a second or
    more of every command's start and of every worker's; soil loads numba, and only it."""
    out = subprocess.run([sys.executable, "-c", _LOADED, terrain], capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == heavy
