"""The soil engine: force grounds' forces inside MuJoCo's own step, compiled, GIL-free.

MuJoCo has no soil.  Every time MuJoCo computes passive forces (``mjcb_passive``, set once per
process to a numba ``cfunc``: in every ``mj_step`` and every ``mj_forward``), the callback finds
the model and data it was called for in two tables, and for each pad body (the feet, or a
bevameter plate) over a force ground's patch runs that ground's force law and writes the force
into the body's ``xfrc_applied`` (with the torque of its lever arm from the body's centre to
the sole).  Being a C function pointer, the callback runs inside ``mujoco.rollout``'s threads
without the GIL, so soil rollouts scale over threads like rigid ones.

Force laws are looked up by the ground's ``model`` key (``FORCE_LAWS``; the ground gives its
parameter row, ``ground.base.ForceGround.force_params``), never by its class.  Each patch's
surface (``ground.soil_surface``: level, an inclined plane, or a plane with relief) gives the
height and gradient under each pad: the pad's depth is measured from the surface along its
normal, the law presses along the normal and shears in the tangent plane, and the law keeps
positions in the surface's (x, y) coordinates.  A flat patch at z = 0 takes the level law's
path: the floating-point operations of before.

The soil state lives in the MuJoCo state: the activations of force-free "state actuators"
(integrators with zero gain and zero control) that the scene adds, written by the callback.
So ``mujoco.rollout`` starts each rollout from the state it is given, returns the soil state
with every step's state (recording), and a closed-loop run continues it exactly.

Advancing the state is apart from computing the force.  The state records the simulated time
of the step it was last advanced in (its ``ready`` column: 1 + that time, 0 before the first).
The first call at a new time advances it (the law's step) and applies the force; every further
call at that time (a renderer's or a user's ``mj_forward``, at any pose) only computes the
force from the state (``soil_force_on``) and leaves the state as it is.  MuJoCo moves time
only by integrating a step, and ``mj_step`` computes passive forces once (Euler, implicit,
implicitfast; the scene refuses RK4 with soil), so every step advances the soil once, and a
``mj_forward`` between steps does not move footprints.  (The one call that cannot be told
from a step is the first at a new time: an ``mj_forward`` right after a step advances the
soil as the next step would, at the data's pose, and that step then does not advance it
again.)

Loud failures: only registered MjData get soil forces (make them with
``tgpso.sim.mjdata.new_data(scene)``: the simulator, the settling and the bevameter do); an
MjData of a soil model the engine knows but the data it does not raises ``mujoco.FatalError``
from inside the step (``mju_error``; in a threaded ``mujoco.rollout`` MuJoCo ends the process
with the message), and ``check_data`` (called before each rollout) raises a RuntimeError if
the installed passive callback is not the engine's or a data is not registered.  Models and
data unregister when they are freed.
"""

from __future__ import annotations

import ctypes
import hashlib
import math
import threading
import weakref
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from numba import carray, cfunc, njit, types
from numba.core import config as numba_config
from numba.extending import intrinsic

from tgpso.ground import soil_law, soil_state, soil_surface
from tgpso.ground.base import ForceGround, GroundModel
from tgpso.ground.bekker_wong import BEKKER_WONG
from tgpso.ground.soil_law import PARAM_WIDTH, STATE_WIDTH, soil_force_on, soil_step, soil_step_on
from tgpso.ground.soil_state import READY
from tgpso.ground.soil_surface import LEVEL, SURFACE_WIDTH, surface_at, surface_row
from tgpso.sim.mjdata import SoilScene, has_soil

__all__ = ["FORCE_LAWS", "MAX_DATA", "MAX_MODELS", "ForceLaw", "check_data", "force_law",
           "is_registered", "register_data"]

MAX_MODELS = 64
MAX_DATA = 512


@dataclass(frozen=True)
class ForceLaw:
    """A force ground's law as the engine runs it: its number in the compiled dispatch, the
    state it keeps per pad and the width of its parameter row."""

    law_id: int
    state_width: int
    param_width: int


FORCE_LAWS: dict[str, ForceLaw] = {
    BEKKER_WONG: ForceLaw(1, STATE_WIDTH, PARAM_WIDTH),  # ground.soil_law.soil_step_on
}
"""Ground model key -> its force law.  A second force ground adds its key here, its numba law
beside ``soil_law`` and one branch to ``_pad_force`` (law 0: rigid ground, no force)."""
_MAX_PARAMS = max(law.param_width for law in FORCE_LAWS.values())
_HEAD = 5  # nbody, n_pads, n_patches, act_offset, dt
_PAD = 3  # body id, pad radius, sole offset (body centre to sole, m)
_SURF = 3  # where a patch's surface row starts: after x0, x1, law
_HOFF = _SURF + SURFACE_WIDTH  # the offset of its relief heights in the config
_PRM = _HOFF + 1  # where its parameter row starts
_PATCH = _PRM + _MAX_PARAMS

_MODELS = np.zeros((MAX_MODELS, 3), dtype=np.int64)  # model address, config address, length
_DATAS = np.zeros((MAX_DATA, 6), dtype=np.int64)  # data, model row, xpos, xfrc, act, time
_KEEP: dict[int, Any] = {}
_LOCK = threading.Lock()
_INSTALLED: list[Any] = []
_UNKNOWN = np.frombuffer(
    b"soil engine: an MjData of a soil model that the engine does not know (make it with "
    b"tgpso.sim.mjdata.new_data(scene)): it would get no soil force\x00", dtype=np.uint8).copy()


def force_law(ground: GroundModel) -> ForceLaw | None:
    """The force law of ``ground`` (None: a rigid-contact ground), by its model key."""
    if ground.uses_rigid_contact:
        return None
    law = FORCE_LAWS.get(ground.model)
    if law is None or not isinstance(ground, ForceGround):
        raise ValueError(f"soil engine: ground {ground.name!r} (model {ground.model!r}) applies "
                         "its own forces but no force law is registered for its model "
                         f"(force laws: {', '.join(FORCE_LAWS)})")
    return law


def _pointer_cast(dtype: Any) -> Any:
    """A numba intrinsic turning an int64 address into a typed pointer (for ``carray``)."""
    pointer = types.CPointer(dtype)

    @intrinsic
    def cast(typingctx: Any, addr: Any) -> Any:
        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            return builder.inttoptr(args[0], context.get_value_type(pointer))

        return pointer(types.int64), codegen

    return cast


_f64ptr = _pointer_cast(types.float64)
_i64ptr = _pointer_cast(types.int64)


@intrinsic
def _voidptr(typingctx: Any, addr: Any) -> Any:
    sig = types.voidptr(types.int64)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.inttoptr(args[0], context.get_value_type(types.voidptr))

    return sig, codegen


@intrinsic
def _address(typingctx: Any, ptr: Any) -> Any:
    sig = types.int64(types.voidptr)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.ptrtoint(args[0], context.get_value_type(types.int64))

    return sig, codegen


def _apply_soil(cfg: np.ndarray, xpos: np.ndarray, xfrc: np.ndarray, act: np.ndarray,
                time_s: float) -> None:
    """Soil forces on every pad body of one model's data (see the module docstring)."""
    n_pads, n_patches = int(cfg[1]), int(cfg[2])
    act_offset, dt = int(cfg[3]), cfg[4]
    stamp = 1.0 + time_s  # the state's ``ready`` once advanced in the step at time_s
    force = np.zeros(3)
    for i in range(n_pads):
        row = _HEAD + _PAD * i
        body, radius, sole = int(cfg[row]), cfg[row + 1], cfg[row + 2]
        x, y, z = xpos[3 * body], xpos[3 * body + 1], xpos[3 * body + 2]
        depth = -1.0
        prm = cfg[_HEAD:_HEAD + PARAM_WIDTH]  # replaced below when the pad is over soil
        level = True
        px, py, gx, gy = x, y, 0.0, 0.0
        for k in range(n_patches):
            p = _HEAD + _PAD * n_pads + _PATCH * k
            if cfg[p] <= x < cfg[p + 1]:
                if cfg[p + 2] > 0.0:
                    prm = cfg[p + _PRM:p + _PATCH]
                    surf = cfg[p + _SURF:p + _HOFF]
                    if surf[0] == LEVEL:
                        depth = sole - z  # surface at z = 0: depth of the sole below it
                    else:
                        level = False
                        start = int(cfg[p + _HOFF])
                        size = int(surf[9]) * int(surf[10])
                        h, gx, gy = surface_at(surf, cfg[start:start + size], x, y)
                        nz = 1.0 / math.sqrt(1.0 + gx * gx + gy * gy)
                        above = (z - h) * nz  # the centre's height over the tangent plane
                        depth = sole - above  # of the sole, along the normal
                        px, py = x + above * gx * nz, y + above * gy * nz  # under the centre
                break
        state = act[act_offset + STATE_WIDTH * i:act_offset + STATE_WIDTH * (i + 1)]
        if state[READY] == stamp:  # advanced at this time already: the force, nothing moves
            soil_force_on(prm, radius, px, py, gx, gy, depth, state, force)
        elif level:
            soil_step(prm, radius, x, y, depth, dt, state, force)
            state[READY] = stamp
        else:
            soil_step_on(prm, radius, px, py, gx, gy, depth, dt, state, force)
            state[READY] = stamp
        f = 6 * body
        xfrc[f], xfrc[f + 1], xfrc[f + 2] = force[0], force[1], force[2]
        if level:  # the force acts at the sole, `sole` below the body centre: torque = r x F
            xfrc[f + 3], xfrc[f + 4], xfrc[f + 5] = sole * force[1], -sole * force[0], 0.0
        else:  # at the sole, `sole` from the centre against the normal: r = -sole n
            nz = 1.0 / math.sqrt(1.0 + gx * gx + gy * gy)
            nx, ny = -gx * nz, -gy * nz
            xfrc[f + 3] = -sole * (ny * force[2] - nz * force[1])
            xfrc[f + 4] = -sole * (nz * force[0] - nx * force[2])
            xfrc[f + 5] = -sole * (nx * force[1] - ny * force[0])


def _law_stamp() -> str:
    """A digest of the soil law's source: numba's cache of a function notices changes to its
    own file only, so the compiled engine is cached under the law it was compiled with."""
    digest = hashlib.sha256()
    for module in (soil_law, soil_state, soil_surface):
        digest.update(Path(str(module.__file__)).read_bytes())
    return digest.hexdigest()[:16]


def _compile_apply_soil() -> Any:
    """``_apply_soil`` jitted, its on-disk cache in a folder named by the law's digest (a
    changed law compiles afresh instead of running a stale cache; an unwritable folder falls
    back to numba's own locations)."""
    saved = getattr(numba_config, "CACHE_DIR")  # noqa: B009 (set at numba's import)
    setattr(numba_config, "CACHE_DIR", str(  # noqa: B010
        Path(__file__).resolve().parent / "__pycache__" / f"soil-law-{_law_stamp()}"))
    try:
        return njit(cache=True)(_apply_soil)
    finally:
        setattr(numba_config, "CACHE_DIR", saved)  # noqa: B010


apply_soil = _compile_apply_soil()


def _mju_error() -> Any:
    """MuJoCo's ``mju_error`` (a message, no format arguments), callable from compiled code."""
    folder = Path(str(mujoco.__file__)).parent
    library = next(iter(sorted(folder.glob("libmujoco.so*")) or sorted(folder.glob(
        "libmujoco*.dylib")) or sorted(folder.glob("mujoco*.dll"))), None)
    if library is None:
        raise RuntimeError(f"soil engine: MuJoCo's library not found in {folder}")
    error = ctypes.CDLL(str(library)).mju_error
    error.argtypes = [ctypes.c_void_p]
    error.restype = None
    return error


def _callback() -> Any:
    models_addr = _MODELS.ctypes.data
    datas_addr = _DATAS.ctypes.data
    message = _UNKNOWN.ctypes.data
    error = _mju_error()

    @cfunc(types.void(types.voidptr, types.voidptr))  # type: ignore[misc]
    def passive(m: Any, d: Any) -> None:  # pragma: no cover - runs inside MuJoCo
        models = carray(_i64ptr(models_addr), (MAX_MODELS, 3))
        datas = carray(_i64ptr(datas_addr), (MAX_DATA, 6))
        ma: int = _address(m)  # type: ignore[call-arg]
        da: int = _address(d)  # type: ignore[call-arg]
        row = -1
        for i in range(MAX_MODELS):
            if models[i, 0] == ma:
                row = i
                break
        if row < 0:
            return  # not a soil model (or one no data of which was ever registered)
        for j in range(MAX_DATA):
            if datas[j, 0] == da and datas[j, 1] == row:
                cfg = carray(_f64ptr(models[row, 1]), (models[row, 2],))
                nbody = int(cfg[0])
                xpos = carray(_f64ptr(datas[j, 2]), (3 * nbody,))
                xfrc = carray(_f64ptr(datas[j, 3]), (6 * nbody,))
                act = carray(_f64ptr(datas[j, 4]), (int(cfg[3]) + STATE_WIDTH * int(cfg[1]),))
                time = carray(_f64ptr(datas[j, 5]), (1,))
                apply_soil(cfg, xpos, xfrc, act, time[0])
                return
        error(_voidptr(message))  # type: ignore[call-arg]

    return passive


def _install() -> None:
    if not _INSTALLED:
        passive = _callback()
        mujoco.set_mjcb_passive(passive.ctypes)
        _INSTALLED.append(passive)  # keep the compiled function alive


def _config(scene: SoilScene) -> np.ndarray:
    m = scene.model
    layout = scene.layout
    pads = [[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name), radius, sole]
            for name, radius, sole in scene.pads]
    shapes = layout.shapes() if not layout.is_flat else (None,) * len(layout.patches)
    patches: list[list[float]] = []
    heights: list[np.ndarray] = []
    tail = _HEAD + _PAD * len(pads) + _PATCH * len(layout.patches)
    for p, shape in zip(layout.patches, shapes, strict=True):
        law = force_law(p.ground)
        params = np.zeros(_MAX_PARAMS)
        surface, grid = surface_row(None)
        if law is not None:
            row = np.asarray(p.ground.force_params(), dtype=np.float64)  # type: ignore[attr-defined]
            if row.shape != (law.param_width,):
                raise ValueError(f"soil engine: ground {p.ground.name!r} gives "
                                 f"{row.size} force parameters, its law reads {law.param_width}")
            params[:row.size] = row
            surface, grid = surface_row(shape)
        offset = tail + sum(h.size for h in heights)
        heights.append(grid)
        patches.append([p.start_x_m, p.stop_x_m, float(law.law_id if law else 0), *surface,
                        float(offset), *params])
    head = [m.nbody, len(pads), len(patches), scene.soil_act_offset, m.opt.timestep]
    return np.array([*head, *np.ravel(pads), *np.ravel(patches), *np.concatenate(
        [np.zeros(0), *heights])], dtype=np.float64)


def _model_row(scene: SoilScene) -> int:
    address = scene.model._address
    rows = np.flatnonzero(_MODELS[:, 0] == address)
    if rows.size:
        return int(rows[0])
    free = np.flatnonzero(_MODELS[:, 0] == 0)
    if not free.size:
        raise RuntimeError(f"soil engine: more than {MAX_MODELS} soil models alive")
    row = int(free[0])
    cfg = _config(scene)
    _KEEP[address] = cfg
    _MODELS[row] = (address, cfg.ctypes.data, cfg.size)
    weakref.finalize(scene.model, _forget_model, address)
    return row


def _forget_model(address: int) -> None:
    with _LOCK:
        rows = np.flatnonzero(_MODELS[:, 0] == address)
        for row in rows:
            _DATAS[_DATAS[:, 1] == row] = 0
            _MODELS[row] = 0
        _KEEP.pop(address, None)


def _forget_data(address: int) -> None:
    with _LOCK:
        _DATAS[_DATAS[:, 0] == address] = 0


def _time_address(data: mujoco.MjData) -> int:
    """Where ``data.time`` lives (mjData keeps ``time`` just before ``energy``), checked."""
    address = int(data.energy.ctypes.data) - 8
    saved = data.time
    try:
        for probe in (0.123456789, -7.25):
            data.time = probe
            if ctypes.c_double.from_address(address).value != probe:
                raise RuntimeError("soil engine: cannot find the simulated time in MuJoCo's "
                                   f"mjData (MuJoCo {mujoco.__version__})")
    finally:
        data.time = saved
    return address


def register_data(scene: SoilScene, data: mujoco.MjData) -> None:
    """Give ``data`` (of ``scene.model``) soil forces; a no-op for a scene without soil."""
    if not has_soil(scene):
        return
    time_address = _time_address(data)
    with _LOCK:
        _install()
        row = _model_row(scene)
        free = np.flatnonzero(_DATAS[:, 0] == 0)
        if not free.size:
            raise RuntimeError(f"soil engine: more than {MAX_DATA} soil MjData alive")
        _DATAS[int(free[0])] = (data._address, row, data.xpos.ctypes.data,
                                data.xfrc_applied.ctypes.data, data.act.ctypes.data,
                                time_address)
    weakref.finalize(data, _forget_data, data._address)


def is_registered(scene: SoilScene, data: mujoco.MjData) -> bool:
    """Whether ``data`` gets ``scene``'s soil forces (registered with its model)."""
    rows = np.flatnonzero(_MODELS[:, 0] == scene.model._address)
    return bool(rows.size) and bool(np.any(
        (_DATAS[:, 0] == data._address) & (_DATAS[:, 1] == int(rows[0]))))


def check_data(scene: SoilScene, datas: list[mujoco.MjData]) -> None:
    """RuntimeError unless MuJoCo's passive callback is the engine's and every data is
    registered with ``scene``'s model: called before each rollout of a soil scene."""
    if not _INSTALLED:
        raise RuntimeError("soil engine: not installed (make soil MjData with "
                           "tgpso.sim.mjdata.new_data)")
    installed = mujoco.get_mjcb_passive()
    try:
        address = ctypes.cast(installed, ctypes.c_void_p).value if installed is not None else None
    except ctypes.ArgumentError:  # a Python callable
        address = None
    if address != _INSTALLED[0].address:
        raise RuntimeError("soil engine: MuJoCo's passive callback (mjcb_passive) was replaced "
                           f"({installed!r}): soil would get no force; leave mjcb_passive to "
                           "the soil engine")
    for data in datas:
        if not is_registered(scene, data):
            raise RuntimeError("soil engine: an MjData not registered with this soil scene "
                               "(make it with tgpso.sim.mjdata.new_data(scene))")
