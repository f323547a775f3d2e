"""Surfaces: validation, TOML tables, the heights of a layout, and the scene built on them."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tgpso.ground import TERRAIN_PRESETS, GroundLayout, load_terrain_toml
from tgpso.ground.courses import course_from_toml
from tgpso.ground.relief import RELIEF_START_M, STEPS_START_M, relief_grid
from tgpso.ground.surface import FLAT, Surface, surface_from_table

ROCK = TERRAIN_PRESETS["rock"]


def test_flat_is_the_default_and_changes_no_record() -> None:
    assert ROCK.surface == FLAT and FLAT.is_flat
    assert "surface" not in ROCK.as_dict() and "surface" not in ROCK.describe()
    sloped = replace(ROCK, surface=Surface(slope_deg=10.0))
    assert sloped.as_dict()["surface"]["slope_deg"] == 10.0
    assert "slope 10 deg" in sloped.describe()


@pytest.mark.parametrize(("values", "words"), [
    ({"roughness_rms_m": -0.01}, "roughness_rms_m must be in"),
    ({"slope_deg": 31.0}, r"slope_deg must be within \+-30"),
    ({"cross_slope_deg": -45.0}, "cross_slope_deg must be within"),
    ({"roughness_wavelength_m": 0.0}, "roughness_wavelength_m must be > 0"),
    ({"step_run_m": 0.01}, "step_run_m must be >="),
    ({"seed": -1}, "seed must be an integer"),
    ({"obstacle_density": math.nan}, "must be a finite number"),
])
def test_bad_values_are_one_line_errors(values: dict[str, float], words: str) -> None:
    with pytest.raises(ValueError, match=words) as info:
        Surface(**values)  # type: ignore[arg-type]
    assert "\n" not in str(info.value)


def test_surface_table_names_the_file_and_unknown_keys() -> None:
    with pytest.raises(ValueError, match=r"x.toml: unknown surface key.*slope;"):
        surface_from_table({"slope": 3}, "x.toml")
    assert surface_from_table({"slope_deg": 5, "seed": 2}, "x") == Surface(5.0, seed=2)


def test_terrain_file_and_course_patch_carry_a_surface(tmp_path: Path) -> None:
    terrain = tmp_path / "hill.toml"
    terrain.write_text('name = "hill"\nstiffness = 3e7\ndamping = 18000\nstatic_friction = 0.55\n'
                       'dynamic_friction = 0.52\ndensity = 1800\nclass = "rock"\n'
                       '[surface]\nslope_deg = 8.0\n')
    assert load_terrain_toml(terrain).surface == Surface(slope_deg=8.0)
    course = tmp_path / "course.toml"
    course.write_text('[[patch]]\nterrain = "hill.toml"\nlength_m = 2\n'
                      '[[patch]]\nterrain = "rock"\nlength_m = 2\n'
                      '[patch.surface]\nroughness_rms_m = 0.01\nseed = 4\n')
    c = course_from_toml(course)
    assert [g.surface for g, _ in c.segments] == [Surface(slope_deg=8.0),
                                                  Surface(roughness_rms_m=0.01, seed=4)]
    assert "surface" in c.as_dict()["patches"][0]


def test_soil_takes_a_surface_and_records_it_only_when_not_flat() -> None:
    from tgpso.ground import SOIL_PRESETS

    sand = SOIL_PRESETS["dry-sand"]
    hill = replace(sand, surface=Surface(slope_deg=5.0))
    assert hill.as_dict()["surface"] == Surface(slope_deg=5.0).as_dict()
    assert "surface" not in sand.as_dict() and "slope 5 deg" in hill.describe()
    assert "surface" not in sand.describe()


def test_slope_heights_rise_along_x_and_patches_join() -> None:
    hill = replace(ROCK, surface=Surface(slope_deg=10.0))
    uniform = GroundLayout.uniform(hill)
    x = np.array([-1.0, 0.0, 2.0])
    np.testing.assert_allclose(uniform.surface_height_m(x), x * math.tan(math.radians(10)))
    course = GroundLayout.from_lengths([(ROCK, 1.0), (hill, 2.0), (ROCK, 1.0)])
    h = course.surface_height_m(np.array([0.5, 1.0, 2.0, 3.0 - 1e-12, 3.5]))
    rise = 2.0 * math.tan(math.radians(10))
    np.testing.assert_allclose(h, [0.0, 0.0, rise / 2, rise, rise], atol=1e-9)
    assert GroundLayout.uniform(ROCK).is_flat and not course.is_flat


def test_roughness_is_band_limited_seeded_and_of_its_rms() -> None:
    s = Surface(roughness_rms_m=0.02, roughness_wavelength_m=0.3, seed=7)
    a, b = relief_grid(s, 1.0, 9.0), relief_grid(replace(s, seed=8), 1.0, 9.0)
    assert np.array_equal(a.heights_m, relief_grid(Surface(**s.as_dict()), 1.0, 9.0).heights_m)
    assert not np.array_equal(a.heights_m, b.heights_m)
    middle = a.heights_m[:, (a.heights_m.shape[1] // 4):(3 * a.heights_m.shape[1] // 4)]
    assert 0.015 < float(np.std(middle)) < 0.025
    assert np.all(a.heights_m[:, 0] == 0.0) and np.all(a.heights_m[:, -1] == 0.0)  # fades
    # band-limited: neighbouring samples are correlated (white noise: sqrt(2) x the rms)
    d = np.diff(a.heights_m, axis=1)
    assert float(np.std(d)) < 0.8 * float(np.std(middle))


def test_steps_and_obstacles_lie_ahead_of_the_start() -> None:
    steps = GroundLayout.uniform(replace(ROCK, surface=Surface(step_height_m=0.1,
                                                               step_run_m=0.5)))
    x = np.array([0.0, STEPS_START_M - 0.05, STEPS_START_M + 0.05, STEPS_START_M + 0.55, 20.0])
    np.testing.assert_allclose(steps.surface_height_m(x), [0, 0, 0.1, 0.2, 1.7], atol=1e-12)
    np.testing.assert_allclose(steps.level_m(x, np.zeros(5)), [0, 0, 0.1, 0.2, 1.7], atol=1e-12)
    blocks = relief_grid(Surface(obstacle_height_m=0.1, obstacle_density=2.0, seed=1),
                         RELIEF_START_M, 9.0)
    assert 0.05 <= blocks.heights_m.max() <= 0.1 and np.mean(blocks.heights_m > 0) > 0.01
    pad = blocks.at(*np.meshgrid(np.linspace(-0.9, 0.9, 50), np.linspace(-0.9, 0.9, 50)))
    assert np.all(pad == 0.0)  # nothing under the standing robot
