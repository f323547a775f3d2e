"""The surface the soil presses on: heights and gradients of planes and relief, and the soil
law on an inclined plane (the level law turned into the plane's frame)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tgpso.ground import SOIL_PRESETS, GroundLayout
from tgpso.ground.generator import family_surface
from tgpso.ground.soil_law import STATE_NAMES, STATE_WIDTH, soil_step, soil_step_on
from tgpso.ground.soil_surface import LEVEL, PLANE, RELIEF, surface_at, surface_row
from tgpso.ground.surface import Surface

SAND = SOIL_PRESETS["dry-sand"]
B = 0.08
FP_DEPTH = STATE_NAMES.index("footprint_depth")


def _surface(layout: GroundLayout, k: int) -> tuple[np.ndarray, np.ndarray]:
    return surface_row(layout.shapes()[k])


def _at(row: np.ndarray, heights: np.ndarray, x: float, y: float) -> np.ndarray:
    return np.array(surface_at(row, heights, x, y))


@pytest.mark.parametrize("surface", [
    Surface(slope_deg=10.0), Surface(slope_deg=-7.0, cross_slope_deg=4.0),
    family_surface("rough", 0.5, 3), family_surface("mixed", 0.6, 2),
    family_surface("steps", 0.5, 1)], ids=["slope", "cross", "rough", "mixed", "steps"])
def test_the_soil_sees_the_surface_the_layout_reports_and_its_gradient(surface: Surface) -> None:
    layout = GroundLayout.uniform(replace(SAND, surface=surface))
    row, heights = _surface(layout, 0)
    assert row[0] == (RELIEF if surface.has_relief else PLANE)
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-1.5, 9.5, 400), rng.uniform(-2.3, 2.3, 400)
    got = np.array([_at(row, heights, a, b) for a, b in zip(x, y, strict=True)])
    np.testing.assert_allclose(got[:, 0], layout.surface_height_m(x, y), rtol=0, atol=1e-12)
    e = 1e-7  # the gradient of the bilinear patch: central differences inside a cell
    for a, b, (_, gx, gy) in zip(x, y, got, strict=True):
        hx = (_at(row, heights, a + e, b)[0] - _at(row, heights, a - e, b)[0]) / (2 * e)
        hy = (_at(row, heights, a, b + e)[0] - _at(row, heights, a, b - e)[0]) / (2 * e)
        if abs(hx - gx) > 1e-5 or abs(hy - gy) > 1e-5:  # only where a cell edge lies within e
            assert not surface.has_relief or min(abs(a - round(a / 0.02) * 0.02),
                                                 abs(b - round(b / 0.02) * 0.02)) < 2e-3
    if not surface.has_relief:
        a_tan = math.tan(math.radians(surface.slope_deg))
        b_tan = math.tan(math.radians(surface.cross_slope_deg))
        np.testing.assert_allclose(got[:, 1:], np.tile([a_tan, b_tan], (400, 1)), rtol=1e-12)


def test_a_flat_patch_at_z_0_is_level_and_a_flat_patch_off_it_is_a_plane() -> None:
    assert surface_row(None)[0][0] == LEVEL
    assert _surface(GroundLayout.uniform(SAND), 0)[0][0] == LEVEL
    hill = replace(SAND, surface=Surface(slope_deg=10.0))
    course = GroundLayout.from_lengths([(hill, 3.0), (SAND, 2.0)], start_x_m=-1.0)
    row, heights = _surface(course, 1)
    assert row[0] == PLANE and row[2] == pytest.approx(2.0 * math.tan(math.radians(10.0)))
    assert _at(row, heights, 2.5, 0.7)[0] == pytest.approx(
        float(course.surface_height_m(np.array([2.5]), np.array([0.7]))[0]), abs=1e-12)


def test_the_law_on_a_plane_is_the_level_law_turned_into_the_plane() -> None:
    """On the plane z = a x (a = tan 10 deg) the surface's coordinates (x, y) are isometric to
    level ones (x sqrt(1 + a^2), y): the same walk gives the same normal, shear and bulldozing
    forces, the normal one along the plane's normal and the others in it."""
    a = math.tan(math.radians(10.0))
    stretch = math.sqrt(1 + a * a)
    t_x = np.array([1.0, 0.0, a]) / stretch
    t_y = np.array([0.0, 1.0, 0.0])
    n = np.array([-a, 0.0, 1.0]) / stretch
    rng = np.random.default_rng(4)
    level, slope = np.zeros(STATE_WIDTH), np.zeros(STATE_WIDTH)
    f_level, f_slope = np.zeros(3), np.zeros(3)
    x = y = 0.0
    depth = -0.002
    prm = SAND.params()
    for _ in range(400):
        x += rng.normal(0.0, 0.002)
        y += rng.normal(0.0, 0.001)
        depth += rng.normal(0.0001, 0.0015)
        soil_step(prm, B, x * stretch, y, depth, 1e-3, level, f_level)
        soil_step_on(prm, B, x, y, a, 0.0, depth, 1e-3, slope, f_slope)
        turned = f_level[0] * t_x + f_level[1] * t_y + f_level[2] * n
        np.testing.assert_allclose(f_slope, turned, rtol=1e-9, atol=1e-9)
        assert slope[FP_DEPTH] == pytest.approx(level[FP_DEPTH], rel=1e-12)
    assert level[FP_DEPTH] > 0.005  # the walk pressed prints and sheared them


def test_the_level_law_is_the_surface_law_with_no_gradient() -> None:
    rng = np.random.default_rng(5)
    a_state, b_state = np.zeros(STATE_WIDTH), np.zeros(STATE_WIDTH)
    fa, fb = np.zeros(3), np.zeros(3)
    for _ in range(300):
        x, y, z = rng.normal(0, 0.02), rng.normal(0, 0.02), rng.normal(0.01, 0.01)
        soil_step(SAND.params(), B, x, y, z, 1e-3, a_state, fa)
        soil_step_on(SAND.params(), B, x, y, 0.0, 0.0, z, 1e-3, b_state, fb)
        assert np.array_equal(fa, fb) and np.array_equal(a_state, b_state)
