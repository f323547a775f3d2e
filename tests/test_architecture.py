"""The layers of docs/ARCHITECTURE.md: every tgpso module imports only the layers it may.

The rules are read from the tables in ARCHITECTURE.md (the one statement of them), the imports
from the source (absolute and relative, also inside functions, and the ``tgpso`` module names
handed to ``importlib.import_module``), so an arrow that runs back up fails here before it
becomes a cycle or a pure function that needs a simulator.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

import pytest

import tgpso

SRC = Path(tgpso.__file__).parent
DOC = SRC.parents[1] / "docs" / "ARCHITECTURE.md"
FACE = "tgpso"
"""The unit of ``tgpso/__init__.py``, the package face."""

NO_MUJOCO = ("robot", "signals", "optim", "terrain", "gait", "metrics", "reward", "ground",
             "analysis", "results")
"""``analysis`` reads results files only; ``optim`` knows nothing of robots; ``metrics``
knows nothing of the simulator; nothing below ``sim`` touches MuJoCo."""

GL_MODULES = ("OpenGL", "mujoco.egl", "mujoco.osmesa", "mujoco.glfw", "glfw")
"""Imports that open or pick a GL stack: only ``render`` may make them."""


# --- the tables of ARCHITECTURE.md ---------------------------------------------------------

@dataclass(frozen=True)
class Rules:
    """The layer table: each unit's direct imports, the units every unit may import, and the
    modules allowed to import by name."""

    allowed: Mapping[str, frozenset[str]]
    """unit -> the units its row names (``anything``: every unit that does not name it)."""
    shared: Mapping[str, frozenset[str] | None]
    """unit -> the further units that may import it (None: every unit)."""
    dynamic: frozenset[str]
    """Modules (paths under src/tgpso) that may call ``importlib.import_module``."""

    @property
    def units(self) -> frozenset[str]:
        return frozenset(self.allowed)

    def closure(self, unit: str) -> frozenset[str]:
        """The units ``unit`` may import: its row's, and theirs in turn."""
        seen: set[str] = set()
        todo = list(self.allowed[unit])
        while todo:
            name = todo.pop()
            if name not in seen:
                seen.add(name)
                todo += self.allowed[name]
        return frozenset(seen)

    def may_import(self, unit: str, target: str) -> bool:
        if target == unit:
            return True
        importers = self.shared.get(target, frozenset())
        if importers is None or unit in importers:
            return True
        # a row naming a package brings its subpackages, except to a subpackage of it
        return any(target == name or (target.startswith(name + ".")
                                      and not unit.startswith(name + "."))
                   for name in self.closure(unit))


_NAME = re.compile(r"`([^`]+)`")


def _table(text: str, header: str) -> Iterator[list[str]]:
    """The cells of each body row of the markdown table whose header row starts ``header``."""
    lines = iter(text.splitlines())
    for line in lines:
        if line.startswith(header):
            break
    else:
        raise ValueError(f"ARCHITECTURE.md: no table {header!r}")
    next(lines)  # |---|---|
    for line in lines:
        if not line.startswith("|"):
            return
        yield [cell.strip() for cell in line.strip().strip("|").split("|")]


def parse_rules(text: str) -> Rules:
    """The layer table and the dynamic-import table of ARCHITECTURE.md's text."""
    rows: dict[str, str] = {}
    also: dict[str, str] = {}
    for cells in _table(text, "| unit | may import"):
        if len(cells) < 2:
            raise ValueError(f"ARCHITECTURE.md: a layer row needs 2 cells: {cells}")
        units = _NAME.findall(cells[0].split("(")[0])
        if not units:
            raise ValueError(f"ARCHITECTURE.md: a layer row names no unit: {cells}")
        for unit in units:
            if unit in rows:
                raise ValueError(f"ARCHITECTURE.md: two rows for {unit!r}")
            rows[unit] = cells[1]
            also[unit] = cells[2] if len(cells) > 2 else ""
    names = frozenset(rows)

    def named(cell: str, what: str) -> frozenset[str]:
        found = frozenset(_NAME.findall(cell))
        unknown = sorted(found - names)
        if unknown:
            raise ValueError(f"ARCHITECTURE.md: {what} names {unknown}, which have no row")
        return found

    allowed = {u: named(cell, u) for u, cell in rows.items() if not cell.startswith("anything")}
    for u, cell in rows.items():  # anything: every unit but those that build on it
        if cell.startswith("anything"):
            allowed[u] = names - {u} - {v for v, below in allowed.items() if u in below}
    shared = {u: None if cell.startswith("every unit") else named(cell, u)
              for u, cell in also.items() if cell}
    dynamic = frozenset(name for cells in _table(text, "| module | imports by name")
                        for name in _NAME.findall(cells[0]))
    return Rules(allowed, shared, dynamic)


RULES = parse_rules(DOC.read_text(encoding="utf-8"))


# --- the modules and their imports ---------------------------------------------------------

def _dotted(path: Path) -> str:
    """``tgpso.analysis.stats`` of src/tgpso/analysis/stats.py (a package: its name)."""
    parts = path.relative_to(SRC.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _unit_of(dotted: str, units: frozenset[str]) -> str | None:
    """The most specific unit holding module ``dotted`` (``tgpso``: the face)."""
    parts = dotted.split(".")[1:]
    for n in range(len(parts), 0, -1):
        if ".".join(parts[:n]) in units:
            return ".".join(parts[:n])
    return FACE if not parts and FACE in units else None


def _exists(dotted: str) -> bool:
    base = SRC.parent.joinpath(*dotted.split("."))
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def _absolute(path: Path, node: ast.ImportFrom) -> str:
    """The module a relative ``from`` import names, as seen from ``path``."""
    if node.level == 0:
        return node.module or ""
    package = _dotted(path).split(".")
    if path.name != "__init__.py":
        package = package[:-1]
    if node.level - 1 > len(package) - 1:
        raise ValueError(f"{path}: a relative import above the tgpso package")
    base = package[:len(package) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports(path: Path, tree: ast.AST | None = None) -> set[str]:
    """Every module ``path`` imports, as absolute dotted names."""
    tree = tree if tree is not None else ast.parse(path.read_text(encoding="utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            module = _absolute(path, node)
            for alias in node.names:  # `from pkg import submodule` imports the submodule
                full = f"{module}.{alias.name}"
                names.add(full if module.startswith("tgpso") and _exists(full) else module)
    return names


def _is_dynamic_import(node: ast.AST) -> bool:
    if not isinstance(node, ast.Call):
        return False
    func = node.func
    name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
    return name in ("import_module", "__import__")


_MODULE_TEXT = re.compile(r"tgpso(\.[A-Za-z_][A-Za-z0-9_]*)+\.?")


def named_modules(tree: ast.AST) -> set[str]:
    """``tgpso`` module names spelled as strings (whole constants, or an f-string's literal
    start, ``f"tgpso.cli.{name}"`` -> ``tgpso.cli``)."""
    found = set()
    for node in ast.walk(tree):
        text = None
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            text = node.value
        elif isinstance(node, ast.JoinedStr) and node.values:
            first = node.values[0]
            if isinstance(first, ast.Constant) and isinstance(first.value, str):
                text = first.value
        if text is not None and _MODULE_TEXT.fullmatch(text):
            found.add(text.rstrip("."))
    for node in ast.walk(tree):  # an f-string's parts are constants too: keep their whole
        if isinstance(node, ast.JoinedStr):
            for part in node.values[1:]:
                if isinstance(part, ast.Constant) and isinstance(part.value, str):
                    found.discard(part.value.rstrip("."))
    return found


MODULES = sorted(SRC.rglob("*.py"))


def _unit(path: Path) -> str:
    unit = _unit_of(_dotted(path), RULES.units)
    assert unit is not None, f"{path.relative_to(SRC)}: no row in ARCHITECTURE.md"
    return unit


def _package(path: Path) -> str | None:
    """A package face's own package (tgpso.analysis for analysis/__init__.py)."""
    return _dotted(path) if path.name == "__init__.py" else None


def _check(path: Path, name: str, how: str) -> None:
    unit = _unit(path)
    parts = name.split(".")
    if parts[0] == "tgpso":
        package = _package(path)
        if package is not None and package != "tgpso" and name.startswith(package + "."):
            return  # a package's face may import the whole package
        target = _unit_of(name, RULES.units)
        assert target is not None, f"{unit} {how} {name}, which no row holds"
        assert RULES.may_import(unit, target), f"{unit} {how} {name} ({target})"
    elif parts[0] == "mujoco":
        assert unit.split(".")[0] not in NO_MUJOCO, f"{unit} {how} {name}"
    if any(name == g or name.startswith(g + ".") for g in GL_MODULES):
        assert unit == "render", f"{unit} {how} {name} (GL belongs to render)"


# --- the tests ----------------------------------------------------------------------------

def test_every_module_has_a_row_and_every_row_a_module() -> None:
    for path in MODULES:
        _unit(path)
    for unit in RULES.units:
        dotted = "tgpso" if unit == FACE else f"tgpso.{unit}"
        assert _exists(dotted), f"ARCHITECTURE.md: a row for {unit!r}, which has no module"
    for module in RULES.dynamic:
        assert (SRC / module).is_file(), f"ARCHITECTURE.md: {module} imports by name: no file"


def test_the_layers_are_a_stack() -> None:
    """No unit reaches itself through the rows: the table has no cycle."""
    for unit in RULES.units:
        assert unit not in RULES.closure(unit), f"ARCHITECTURE.md: {unit} imports itself"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(SRC)))
def test_imports_follow_the_arrows(path: Path) -> None:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for name in imports(path, tree):
        _check(path, name, "imports")
    rel = path.relative_to(SRC).as_posix()
    if any(_is_dynamic_import(node) for node in ast.walk(tree)):
        assert rel in RULES.dynamic, (f"{rel} imports a module by name; list it in "
                                      "ARCHITECTURE.md's table of such modules")
        for name in named_modules(tree):
            _check(path, name, "imports by name")


def test_the_rules_refuse_what_they_should() -> None:
    """The parsed table says no where ARCHITECTURE.md does: upward, sideways, intra-package."""
    for unit, target in (("analysis", "experiments"), ("experiments", "landscape"),
                         ("analysis.statistics", "analysis.report"),
                         ("analysis.statistics", "analysis.figures"),
                         ("analysis.figures", "analysis.report"), ("analysis", "analysis.report"),
                         ("sim", "tasks"), ("tasks", "optim"), ("render", "experiments"),
                         ("landscape", "render"), ("optim", "robot")):
        assert not RULES.may_import(unit, target), (unit, target)
    for unit, target in (("analysis.report", "analysis.statistics"), ("landscape", "analysis"),
                         ("landscape", "analysis.report"), ("cli", "signals"),
                         ("experiments", "sim"), ("gait", "extras"), ("provenance", FACE)):
        assert RULES.may_import(unit, target), (unit, target)


def test_a_row_without_a_module_or_an_unknown_name_is_refused() -> None:
    text = DOC.read_text(encoding="utf-8")
    with pytest.raises(ValueError, match="no row"):
        parse_rules(text.replace("| `api` | `experiments` |", "| `api` | `experimentz` |"))
    with pytest.raises(ValueError, match="two rows"):
        parse_rules(text.replace("| `metrics` |", "| `metrics`, `gait` |"))
    with pytest.raises(ValueError, match="no table"):
        parse_rules("# nothing here\n")


def test_relative_imports_resolve_to_their_unit() -> None:
    writer = SRC / "analysis" / "report" / "writer.py"
    face = SRC / "analysis" / "__init__.py"
    source = "from . import notes\nfrom ..statistics import stats\nfrom ...sim import x\n"
    assert imports(writer, ast.parse(source)) == {"tgpso.analysis.report.notes",
                                                  "tgpso.analysis.statistics.stats",
                                                  "tgpso.sim"}
    assert imports(face, ast.parse("from .report import writer\n")) == {
        "tgpso.analysis.report.writer"}
    with pytest.raises(ValueError, match="above the tgpso package"):
        imports(writer, ast.parse("from .... import x\n"))


def test_a_module_named_at_run_time_is_checked() -> None:
    tree = ast.parse('import importlib\nLAZY = {"a": "tgpso.api"}\n'
                     'importlib.import_module(f"tgpso.cli.{name}")\n'
                     'DOC = "see tgpso.api for more"\n')
    assert any(_is_dynamic_import(node) for node in ast.walk(tree))
    assert named_modules(tree) == {"tgpso.api", "tgpso.cli"}
    assert not RULES.may_import("sim", _unit_of("tgpso.api", RULES.units) or "")


def test_only_render_touches_gl() -> None:
    """MuJoCo's ``Renderer`` (a GL context) is made in render/ alone."""
    for path in MODULES:
        if _unit(path).split(".")[0] != "render":
            assert "Renderer(" not in path.read_text(), f"{path.relative_to(SRC)} renders"


def test_render_simulates_nothing() -> None:
    """Render reads recorded runs or asks ``tasks.walk`` for one; the evaluator and the
    simulator are the tasks' (``sim`` is not among render's units above)."""
    for path in MODULES:
        if _unit(path) == "render":
            assert "tgpso.tasks.evaluate" not in imports(path), path.name


def test_the_package_face_imports_nothing_heavy() -> None:
    assert {n.split(".")[0] for n in imports(SRC / "__init__.py")} <= {"__future__",
                                                                       "importlib", "typing"}


def test_only_cli_draws_progress() -> None:
    """The experiments report progress as plain data (``experiments/progress.py``); only the
    command line imports a display library to draw it."""
    for path in MODULES:
        if _unit(path) != "cli":
            assert "tqdm" not in {n.split(".")[0] for n in imports(path)}, path.name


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
