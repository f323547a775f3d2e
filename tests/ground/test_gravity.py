"""Gravity is a property of the ground: every model carries ``gravity_mps2`` (default Earth),
validated, recorded, described and read from terrain files; the soil weighs what it weighs
there (bulldozing); the lunar and Mars presets lie in their own gravity."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from tgpso.ground import (
    LUNAR_GRAVITY_MPS2,
    MARS_GRAVITY_MPS2,
    SOIL_PRESETS,
    STANDARD_GRAVITY_MPS2,
    TERRAIN_PRESETS,
    GroundModel,
    load_terrain_toml,
)
from tgpso.ground.bekker_wong import default_unloading_pa_per_m
from tgpso.ground.soil_law import PARAM_NAMES, STATE_NAMES, STATE_WIDTH, soil_step

SPRING = """name = "moon-rock"
stiffness = 3.0e7
damping = 1.8e4
static_friction = 0.55
dynamic_friction = 0.52
density = 1800.0
"""
SOIL = """name = "my-regolith"
model = "bekker-wong"
class = "sand"
n = 1.0
kc = 1400.0
kphi = 820000.0
cohesion = 170.0
friction_angle = 35.0
shear_modulus = 0.018
density = 1600.0
"""


def test_every_ground_has_a_gravity_earth_unless_it_says_otherwise() -> None:
    assert STANDARD_GRAVITY_MPS2 == 9.81
    gravities = {name: g.gravity_mps2 for name, g in TERRAIN_PRESETS.items()}
    assert gravities == {"rock": 9.81, "rock-exact": 9.81, "sand": 9.81, "clay": 9.81,
                         "dry-sand": 9.81, "wet-loam": 9.81, "clayey-soil": 9.81,
                         "mars-simulant": MARS_GRAVITY_MPS2, "lunar-soil": LUNAR_GRAVITY_MPS2}
    assert (LUNAR_GRAVITY_MPS2, MARS_GRAVITY_MPS2) == (1.62, 3.71)
    for name, ground in TERRAIN_PRESETS.items():
        assert ground.as_dict().get("gravity_mps2", 9.81) == ground.gravity_mps2, name
        assert ("gravity_mps2" in ground.as_dict()) == (ground.gravity_mps2 != 9.81), name
        assert ("m/s^2" in ground.describe()) == (ground.gravity_mps2 != 9.81), name
    assert "g = 1.62 m/s^2" in SOIL_PRESETS["lunar-soil"].describe()
    # the interface lists it: a ground with everything else but no gravity is no GroundModel
    rock = TERRAIN_PRESETS["rock"]
    members = ("model", "uses_rigid_contact", "state_per_foot", "name", "note", "terrain_class",
               "as_dict", "describe", "contact_pair_xml", "sensor_rows", "foot_force_n",
               "surface")
    without = type("NoGravity", (), {k: getattr(rock, k) for k in members})
    assert not isinstance(without(), GroundModel)
    assert isinstance(type("WithGravity", (without,), {"gravity_mps2": 9.81})(), GroundModel)


@pytest.mark.parametrize("name", ["sand", "dry-sand"])
@pytest.mark.parametrize("bad", [0.0, -9.81, math.nan, math.inf, True, "9.81"])
def test_gravity_is_validated(name: str, bad: object) -> None:
    with pytest.raises(ValueError, match="gravity_mps2 must be a finite number > 0"):
        dataclasses.replace(TERRAIN_PRESETS[name], gravity_mps2=bad)


def test_terrain_files_read_gravity(tmp_path: Path) -> None:
    (tmp_path / "r.toml").write_text(SPRING + "gravity_mps2 = 1.62\n")
    rock = load_terrain_toml(tmp_path / "r.toml")
    assert rock.gravity_mps2 == 1.62 and isinstance(rock.gravity_mps2, float)
    (tmp_path / "e.toml").write_text(SPRING)
    assert load_terrain_toml(tmp_path / "e.toml").gravity_mps2 == 9.81
    (tmp_path / "s.toml").write_text(SOIL + "gravity_mps2 = 1.62\n")
    soil = load_terrain_toml(tmp_path / "s.toml")
    assert soil.gravity_mps2 == 1.62 and soil.as_dict()["gravity_mps2"] == 1.62
    # the default k_u is chosen at the static sinkage under the robot's weight there
    assert soil.unloading_pa_per_m == default_unloading_pa_per_m(1.0, 1400.0, 820000.0, 1.62)
    mars = SOIL_PRESETS["mars-simulant"]
    assert default_unloading_pa_per_m(mars.n, mars.kc, mars.kphi, MARS_GRAVITY_MPS2) == (
        pytest.approx(mars.unloading_pa_per_m, rel=0.02))
    for soil in SOIL_PRESETS.values():  # every preset's k_u is that choice, to 2 digits
        ku = default_unloading_pa_per_m(soil.n, soil.kc, soil.kphi, soil.gravity_mps2)
        assert soil.unloading_pa_per_m == pytest.approx(ku, rel=0.05), soil.name


@pytest.mark.parametrize("text", [SPRING, SOIL])
@pytest.mark.parametrize(("value", "match"), [
    ("0.0", "gravity_mps2 must be a finite number > 0"),
    ("-1.62", "gravity_mps2 must be a finite number > 0"),
    ('"moon"', "gravity_mps2 must be a number"),
])
def test_bad_gravity_in_a_file_is_one_clear_line(tmp_path: Path, text: str, value: str,
                                                  match: str) -> None:
    path = tmp_path / "g.toml"
    path.write_text(text + f"gravity_mps2 = {value}\n")
    with pytest.raises(ValueError, match=match) as info:
        load_terrain_toml(path)
    assert "\n" not in str(info.value) and str(path) in str(info.value)


def test_the_soil_weighs_what_it_weighs_in_its_gravity() -> None:
    # Rankine's passive wedge: the 0.5 gamma z^2 N_phi term scales with gamma = rho g
    assert PARAM_NAMES[-1] == "gravity_mps2"
    lunar = SOIL_PRESETS["lunar-soil"]
    earth = dataclasses.replace(lunar, gravity_mps2=9.81)
    assert lunar.params()[-1] == 1.62
    np.testing.assert_array_equal(lunar.params()[:-1], earth.params()[:-1])
    bulldoze = STATE_NAMES.index("bulldozing_force_n")
    z, b = 0.02, 0.08
    got = []
    for soil in (earth, lunar):
        state, force = np.zeros(STATE_WIDTH), np.zeros(3)
        for x in (0.0, 0.001):  # touch down, then 1 m/s sideways (tanh saturated)
            soil_step(soil.params(), b, x, 0.0, z, 1e-3, state, force)
        got.append(state[bulldoze])
    n_phi = math.tan(math.pi / 4 + math.radians(lunar.friction_angle_deg) / 2) ** 2
    mobilised = 1.0 - math.exp(-0.001 / lunar.shear_modulus_m)  # travel 1 mm against K
    weight_term = 2 * b * 0.5 * lunar.density_kg_per_m3 * z * z * n_phi * mobilised
    assert got[0] - got[1] == pytest.approx(weight_term * (9.81 - 1.62), rel=1e-9)
