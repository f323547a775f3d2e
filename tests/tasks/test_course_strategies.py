"""The design of a course comparison: which strategies walk beside the one asked for."""

from __future__ import annotations

from tgpso.control.gait_table import SOIL_GAITS, TABLE1_GAITS
from tgpso.gait.params import FIXED_GAIT
from tgpso.ground.courses import parse_course
from tgpso.tasks.course_strategies import FIXED, FIXED_TABLE, default_table, rival_tables


def test_the_rivals_are_the_fixed_gait_and_each_class_optimum_everywhere() -> None:
    rivals = rival_tables(TABLE1_GAITS, "adaptive")
    assert [name for name, _ in rivals] == ["fixed", "rock-optimum", "sand-optimum",
                                            "clay-optimum"]
    assert all(table.is_uniform for _, table in rivals)
    assert rivals[0][1].gait_for("clay") == FIXED_GAIT
    assert rivals[2][1].gait_for("rock") == TABLE1_GAITS.gait_for("sand")
    # the fixed strategy is not its own rival
    assert [name for name, _ in rival_tables(FIXED_TABLE, FIXED)] == [
        "rock-optimum", "sand-optimum", "clay-optimum"]


def test_the_default_table_follows_the_ground_family() -> None:
    assert default_table(parse_course("rock:1,sand:1")) is TABLE1_GAITS
    assert default_table(parse_course("rock:1,dry-sand:1")) is SOIL_GAITS
