"""Which strategies walk a course: the default gait table, the fixed gait, and the rivals a
comparison (``tgpso course --compare``) walks beside the strategy asked for.

Each is a ``tgpso.control.Controller``: ``adaptive`` (and a gait table file) the
``AdaptiveController`` of its table; ``fixed`` and every rival a ``GaitSchedule`` of one gait
that runs the same ground detector without acting on it, so its detection is scored too.

A comparison walks the same course on the same settled simulator, with the same sensing,
thresholds and debouncing, and scores every walk alike (``tasks.course``); beside the strategy
asked for it walks

- the paper's fixed gait everywhere (``fixed``; left out when that is the strategy asked for);
- each class's gait of the table everywhere (``rock-optimum``, ``sand-optimum``,
  ``clay-optimum``),

so the adaptive walk is measured against every single gait its table holds.  The rows come in
that order after the strategy's own (``comparison_rows``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from tgpso.control.adaptive import AdaptiveController, AdaptiveSettings
from tgpso.control.gait_table import SOIL_GAITS, TABLE1_GAITS, GaitTable
from tgpso.control.protocol import Controller
from tgpso.control.scheduled import GaitSchedule
from tgpso.gait.families import TRIPOD, GaitFamily
from tgpso.gait.params import FIXED_GAIT
from tgpso.ground.courses import Course
from tgpso.robot import DEFAULT_ROBOT, RobotGeometry
from tgpso.sim.simulator import Simulator
from tgpso.tasks.course import CourseResult, CourseSettings, walk_controller
from tgpso.tasks.course_records import comparison_row
from tgpso.terrain.classify import TerrainClass

__all__ = ["FIXED", "FIXED_TABLE", "RIVAL_CLASSES", "comparison_rows", "default_table",
           "fixed_controller", "has_soil", "rival_tables", "strategy_controller",
           "walk_rivals"]

FIXED = "fixed"
"""The fixed-gait strategy's name."""
FIXED_TABLE = GaitTable.uniform(FIXED_GAIT, "fixed gait everywhere: L 0.18 m, H 0.07 m, "
                                "f 1.0 Hz (the paper's 'Based', SPEC 2)")
"""``--strategy fixed``: the paper's fixed gait on every class."""
RIVAL_CLASSES = tuple(TerrainClass)
"""The classes whose gait a comparison walks everywhere, in this order."""


def has_soil(course: Course) -> bool:
    """Whether any patch of ``course`` is deformable soil (no rigid contact)."""
    return any(not g.uses_rigid_contact for g, _ in course.segments)


def default_table(course: Course) -> GaitTable:
    """The built-in table for the course's ground family: soil if it has soil, else Table 1."""
    return SOIL_GAITS if has_soil(course) else TABLE1_GAITS


def rival_tables(table: GaitTable, strategy: str) -> list[tuple[str, GaitTable]]:
    """(name, table) of every rival of ``strategy`` (walking with ``table``), in row order."""
    rivals = [] if strategy == FIXED else [(FIXED, GaitTable.uniform(FIXED_GAIT,
                                                                    "fixed gait everywhere"))]
    return rivals + [(f"{c}-optimum", GaitTable.uniform(table.gait_for(c),
                                                        f"{c} optimum everywhere"))
                     for c in RIVAL_CLASSES]


def fixed_controller(table: GaitTable, adaptive: AdaptiveSettings,
                     family: GaitFamily = TRIPOD) -> GaitSchedule:
    """One gait everywhere (``table`` must be uniform) in ``family``, sensing with
    ``adaptive`` for the record and never switching."""
    if not table.is_uniform:
        raise ValueError(f"fixed gait: the table ({table.source}) has more than one gait")
    return GaitSchedule(table.gait_for(TerrainClass.ROCK), detection=adaptive,
                        source=table.source, family=family)


def strategy_controller(strategy: str, table: GaitTable, adaptive: AdaptiveSettings,
                        family: GaitFamily = TRIPOD) -> Controller:
    """The controller of a built-in strategy: ``fixed`` walks ``table``'s one gait, any other
    name the adaptive controller of ``table``; either in ``family``."""
    if strategy == FIXED:
        return fixed_controller(table, adaptive, family)
    return AdaptiveController(table, adaptive, family=family)


def walk_rivals(sim: Simulator, course: Course, table: GaitTable, adaptive: AdaptiveSettings,
                settings: CourseSettings, strategy: str,
                robot: RobotGeometry = DEFAULT_ROBOT,
                family: GaitFamily = TRIPOD) -> list[CourseResult]:
    """Walk every rival of ``strategy`` on ``sim`` (the strategy's own simulator), in
    ``family``."""
    return [walk_controller(sim, course, fixed_controller(rival, adaptive, family), settings,
                            name, robot)
            for name, rival in rival_tables(table, strategy)]


def comparison_rows(result: CourseResult, rivals: Sequence[CourseResult]) -> list[dict[str, Any]]:
    """The comparison table: the strategy's row, then its rivals' (``comparison_row``)."""
    return [comparison_row(r) for r in (result, *rivals)]
