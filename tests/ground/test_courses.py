"""Course specs: inline and TOML, presets and inline tables, start offsets, one-line errors."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from tgpso.ground.courses import parse_course


def test_inline_spec_with_start_offset() -> None:
    c = parse_course("rock:4,dry-sand:2.5,wet-loam:4@0.5")
    assert [g.name for g, _ in c.segments] == ["rock", "dry-sand", "wet-loam"]
    assert c.edges_m() == (0.5, 4.5, 7.0, 11.0) and c.stop_x_m == 11.0
    layout = c.layout()
    assert layout.patches[0].start_x_m == -math.inf and layout.patches[-1].stop_x_m == math.inf
    assert [p.ground.model for p in layout.patches] == ["spring-damper", "bekker-wong",
                                                        "bekker-wong"]


def test_toml_course_with_presets_files_and_inline_tables(tmp_path: Path) -> None:
    (tmp_path / "mud.toml").write_text(
        'model = "spring-damper"\nname = "mud"\nclass = "clay"\nstiffness = 5e5\n'
        'damping = 2000.0\nstatic_friction = 0.5\ndynamic_friction = 0.45\ndensity = 1500.0\n')
    path = tmp_path / "course.toml"
    path.write_text(
        'start_x_m = 1.0\n[[patch]]\nterrain = "rock"\nlength_m = 2\n'
        '[[patch]]\nterrain = "mud.toml"\nlength_m = 1.5\n'
        '[[patch]]\nlength_m = 3\n[patch.ground]\nmodel = "bekker-wong"\nname = "my-sand"\n'
        'class = "sand"\nn = 1.1\nkc = 990.0\nkphi = 1528430.0\ncohesion = 1040.0\n'
        'friction_angle = 28.0\nshear_modulus = 0.01\ndensity = 1700.0\n')
    c = parse_course(str(path))
    assert [g.name for g, _ in c.segments] == ["rock", "mud", "my-sand"]
    assert c.start_x_m == 1.0 and c.length_m == 6.5
    assert c.segments[2][0].terrain_class == "sand"


@pytest.mark.parametrize(("spec", "message"), [
    ("rock", "not TERRAIN:LENGTH_M"),
    ("rock:4,,sand:2", "not TERRAIN:LENGTH_M"),
    ("granite:4", "unknown terrain 'granite'"),
    ("rock:0", "positive length"),
    ("rock:-2,sand:1", "positive length"),
    ("rock:abc", "is not a number"),
    ("rock:4@x", "is not a number"),
    ("rock:inf", "must be finite"),
    ("missing.toml", "not found"),
])
def test_bad_specs_are_one_line_errors(spec: str, message: str) -> None:
    with pytest.raises(ValueError, match=message) as info:
        parse_course(spec)
    assert "\n" not in str(info.value)


def test_bad_toml_courses(tmp_path: Path) -> None:
    path = tmp_path / "c.toml"
    for text, message in [
        ("[[patch]]\nterrain = 'rock'\n", "length_m must be a number"),
        ("[[patch]]\nterrain = 'rock'\nlength_m = 0\n", "must be positive"),
        ("speed = 1\n", "unknown key"),
        ("start_x_m = 0\n", "at least one"),
        ("[[patch]]\nlength_m = 1\n", "exactly one of terrain"),
        ("[[patch]]\nterrain = 'rock'\nlength_m = 1\ncolor = 'red'\n", "unknown key"),
        ("[[patch\n", "not valid TOML"),
    ]:
        path.write_text(text)
        with pytest.raises(ValueError, match=message):
            parse_course(str(path))


def test_a_soil_patch_takes_a_surface_and_its_plane_follows_the_patches_before(
        tmp_path: Path) -> None:
    path = tmp_path / "hill.toml"
    path.write_text('[[patch]]\nterrain = "rock"\nlength_m = 2\n'
                    '[patch.surface]\nslope_deg = 5.0\n'
                    '[[patch]]\nterrain = "dry-sand"\nlength_m = 3\n'
                    '[patch.surface]\nslope_deg = -8.0\ncross_slope_deg = 2.0\n')
    c = parse_course(str(path))
    sand = c.segments[1][0]
    assert sand.model == "bekker-wong" and sand.surface.slope_deg == -8.0
    assert c.as_dict()["patches"][1]["surface"]["cross_slope_deg"] == 2.0
    shapes = c.layout().shapes()
    assert shapes[1].z_ref_m == pytest.approx(shapes[0].end_height_m())
