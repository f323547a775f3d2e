"""The soil engine: force laws by model key, loud failures, the state advanced once per step,
and soil on inclined and lifted surfaces."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import ClassVar

import mujoco
import numpy as np
import pytest

from tgpso.gait.params import GaitParams
from tgpso.ground import SOIL_PRESETS, TERRAIN_PRESETS, GroundLayout
from tgpso.ground.base import ForceGround
from tgpso.ground.generator import family_surface
from tgpso.ground.soil_law import STATE_NAMES, STATE_WIDTH
from tgpso.ground.surface import Surface
from tgpso.model.scene import build_scene
from tgpso.sim import Simulator, soil_engine
from tgpso.sim.diagnostics import walk_warnings
from tgpso.sim.mjdata import new_data
from tgpso.tasks import Evaluator

SAND = SOIL_PRESETS["dry-sand"]
HILL = replace(SAND, name="sand-hill", surface=Surface(slope_deg=10.0))
SINK = STATE_NAMES.index("sinkage_m")
FN = STATE_NAMES.index("normal_force_n")
FOOTPRINT = [STATE_NAMES.index(k) for k in ("footprint_x", "footprint_y", "footprint_depth")]
GAIT = GaitParams(0.18, 0.07, 1.0)


def _soil_state(sim: Simulator) -> np.ndarray:
    return sim.scene.ground_state(sim.initial_state[None])[0].reshape(-1, STATE_WIDTH)


@dataclass(frozen=True)
class _Renamed(type(SAND)):  # type: ignore[misc]
    """Bekker-Wong soil under another model key: the engine knows no law for it."""

    model: ClassVar[str] = "mystery-soil"


def test_force_laws_are_found_by_model_key_not_by_class() -> None:
    assert soil_engine.force_law(TERRAIN_PRESETS["rock"]) is None
    assert soil_engine.force_law(SAND) is soil_engine.FORCE_LAWS["bekker-wong"]
    assert isinstance(SAND, ForceGround)
    stranger = _Renamed(**{f.name: getattr(SAND, f.name) for f in fields(SAND)})
    assert isinstance(stranger, type(SAND))  # a Bekker-Wong class, but not its key
    with pytest.raises(ValueError, match=r"model 'mystery-soil'.*no force law"):
        soil_engine.force_law(stranger)
    with pytest.raises(ValueError, match="no force law"):
        build_scene_and_data(stranger)


def build_scene_and_data(ground: object) -> mujoco.MjData:
    scene = build_scene(ground)  # type: ignore[arg-type]
    return new_data(scene)


def test_an_mjdata_the_engine_does_not_know_raises_instead_of_getting_no_soil() -> None:
    with Simulator(SAND) as sim:
        model = sim.scene.model
        stranger = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, stranger, 0)
        with pytest.raises(mujoco.FatalError, match="does not know"):
            mujoco.mj_step(model, stranger)
        with pytest.raises(mujoco.FatalError, match="does not know"):
            mujoco.mj_forward(model, stranger)
        known = new_data(sim.scene)  # a registered one steps
        mujoco.mj_resetDataKeyframe(model, known, 0)
        mujoco.mj_step(model, known)
    rigid = build_scene(TERRAIN_PRESETS["rock"])  # a model without soil: not the engine's
    data = mujoco.MjData(rigid.model)
    mujoco.mj_step(rigid.model, data)


def test_the_callback_is_checked_before_each_rollout() -> None:
    with Simulator(SAND) as sim:
        control = np.tile(sim.initial_state[1 + 7:1 + sim.scene.model.nq], (50, 1))
        sim.open_loop_one(control)
        ours = soil_engine._INSTALLED[0]
        try:
            mujoco.set_mjcb_passive(None)
            with pytest.raises(RuntimeError, match="was replaced"):
                sim.open_loop_one(control)
            with pytest.raises(RuntimeError, match="was replaced"):
                sim.open_loop(control[None])
        finally:
            mujoco.set_mjcb_passive(ours.ctypes)
        out = sim.open_loop_one(control)
        assert np.isfinite(out.state).all()
        with pytest.raises(RuntimeError, match="not registered"):
            soil_engine.check_data(sim.scene, [mujoco.MjData(sim.scene.model)])


def _stepped(scene: object, steps: int, probe: bool) -> np.ndarray:
    model = scene.model  # type: ignore[attr-defined]
    data = new_data(scene)  # type: ignore[arg-type]
    mujoco.mj_resetDataKeyframe(model, data, 0)
    for k in range(steps):
        if probe and k == steps // 2:
            mujoco.mj_forward(model, data)  # as the step would: the soil at this time
            before = data.act.copy()
            qpos = data.qpos.copy()
            data.qpos[2] -= 0.03  # a renderer's or a user's pose: 3 cm deeper, shifted
            data.qpos[0] += 0.02
            mujoco.mj_forward(model, data)
            mujoco.mj_forward(model, data)
            assert np.array_equal(data.act, before), "mj_forward moved the soil state"
            data.qpos[:] = qpos
            mujoco.mj_forward(model, data)
        mujoco.mj_step(model, data)
    return data.act.copy()


def test_mj_forward_does_not_move_footprints() -> None:
    """A step advances the soil once; an mj_forward at a time it has been advanced at, at
    any pose, computes the force and leaves the state: the walk is that of plain steps."""
    scene = build_scene(SAND)
    plain = _stepped(scene, 600, probe=False)
    probed = _stepped(scene, 600, probe=True)
    assert np.array_equal(plain, probed)
    assert plain.reshape(-1, STATE_WIDTH)[-6:, FOOTPRINT[2]].min() > 0.005  # pressed in


def test_standing_on_a_soil_slope_sinks_along_the_normal_as_on_level_soil() -> None:
    """On 10 degrees of dry sand each foot carries m g cos(10 deg) / 6 along the normal on
    average: the mean sinkage along the normal is within a few per cent of level sand's,
    and the soil carries the robot's weight (normal and shear together)."""
    with Simulator(SAND) as flat, Simulator(HILL) as hill:
        assert flat.settle_failure is None and hill.settle_failure is None
        level = _soil_state(flat)[:, SINK]
        slope = _soil_state(hill)[:, SINK]
        n = SAND.n
        assert slope.mean() == pytest.approx(level.mean() * math.cos(math.radians(10)) ** (
            1 / n), rel=0.05)
        normal = _soil_state(hill)[:, FN].sum()
        weight = float(-hill.scene.model.opt.gravity[2]) * float(
            sum(hill.scene.model.body_mass))
        assert normal == pytest.approx(weight * math.cos(math.radians(10)), rel=0.03)


def test_soil_lifted_off_z_0_by_the_patches_before_it_is_pressed_from_its_plane() -> None:
    """A sand slope after a rock patch lies 0.35 m below z = 0 where it starts (the layout
    passes through the origin): standing on it is standing on the uniform sand slope."""
    course = GroundLayout.from_lengths([(TERRAIN_PRESETS["rock"], 1.0), (HILL, 10.0)],
                                       start_x_m=-3.0)
    with Simulator(course) as lifted, Simulator(HILL) as uniform:
        assert lifted.scene.layout.shapes()[1].z_ref_m == pytest.approx(
            -2.0 * math.tan(math.radians(10)))
        np.testing.assert_allclose(_soil_state(lifted)[:, SINK],
                                   _soil_state(uniform)[:, SINK], rtol=1e-6)


def test_rough_soil_walks_without_a_mujoco_warning() -> None:
    rough = replace(SAND, name="rough-sand", surface=family_surface("rough", 0.5, 1))
    with Evaluator(rough) as ev:
        control, _ = ev.control(GAIT)
        assert walk_warnings(ev.sim.scene, control, ev.settings.protocol.settle_s) == {}
        result = ev.evaluate_one(GAIT)
    assert result.outcome in ("walked", "stuck")
