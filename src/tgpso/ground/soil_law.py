"""The Bekker-Wong foot-soil force law, per foot and step: pure, compiled with numba.

One function, ``soil_step``, called every physics step for each foot (or bevameter plate)
over a deformable patch, by the MuJoCo callback (``tgpso.sim.soil_engine``) and directly by
the tests.  Units SI; z is depth below the undisturbed surface (m), positive down.

Normal (Bekker 1956; Wong, *Theory of Ground Vehicles*, 4th ed., 2008, ch. 2):
    fresh soil   p = (kc / b + kphi) z^n             (b = pad radius, as Wong for circles)
    footprint    p = max(0, p(z_prev) - k_u (z_prev - z))   for z < z_prev
where z_prev is the deepest the soil under the pad has been pressed (its footprint): loading
past it is plastic and deepens the footprint, unloading and re-loading follow the stiff elastic
line of slope k_u back up to it (Wong's unloading-reloading model with a constant k_u).

Footprint memory: a footprint is a disc (centre, depth).  The depth the pad meets is the
footprint's depth times the pad's area overlap with it, a(s) = overlap(s, b) / (pi b^2) for a
centre distance s: a foot landing in its own footprint meets it whole (a = 1); a foot that
drags sideways while loaded meets fresh soil at its leading edge, so the remembered depth
under it falls with the overlap and the soil resists it again (no free trench); the footprint
moves with the pad whenever the pad presses past it.  When a pad lifts clear, its footprint
stays where it is.

Tangential (Janosi & Hanamoto 1961; Mohr-Coulomb): tau = (c + p tan phi)(1 - exp(-|j| / K))
against the shear displacement j, the pad's horizontal travel since touch-down (a vector, so
moving back unloads it).  Bulldozing (Wong, ch. 2, after Bekker's passive earth pressure): a
pad sunk by z moving horizontally pushes a soil wedge; Rankine's passive resistance per unit
width, R = 0.5 gamma z^2 N_phi + 2 c z sqrt(N_phi) with N_phi = tan^2(45 deg + phi / 2), over
the pad's diameter, opposes the horizontal velocity (smoothed by tanh(|v| / 1 cm/s)).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tgpso.ground.soil_state import (
    CONTACT,
    FB,
    FN,
    FP_DEPTH,
    FP_X,
    FP_Y,
    FT,
    J_X,
    J_Y,
    PARAM_NAMES,
    PREV_X,
    PREV_Y,
    READY,
    SINK,
    STATE_NAMES,
    STATE_WIDTH,
)

__all__ = [
    "PARAM_NAMES",
    "STATE_NAMES",
    "STATE_WIDTH",
    "footprint_overlap",
    "soil_step",
]

_GRAVITY = 9.81
_BULLDOZE_V0 = 0.01


@njit(cache=True)
def footprint_overlap(distance_m: float, radius_m: float) -> float:
    """Area fraction of a disc of radius r covered by an equal disc whose centre is s away."""
    s = distance_m / (2.0 * radius_m)
    if s >= 1.0:
        return 0.0
    return (2.0 / math.pi) * (math.acos(s) - s * math.sqrt(1.0 - s * s))


@njit(cache=True)
def _pressure(prm: np.ndarray, radius_m: float, z: float) -> float:
    if z <= 0.0:
        return 0.0
    return (prm[1] / radius_m + prm[2]) * z ** prm[0]


@njit(cache=True)
def soil_step(prm: np.ndarray, radius_m: float, x: float, y: float, depth_m: float,
              dt_s: float, state: np.ndarray, force: np.ndarray) -> None:
    """Advance one pad's soil state by a step and write the soil's force on it.

    prm: parameters (``PARAM_NAMES``); radius_m: pad radius b; (x, y): pad centre (m, world);
    depth_m: pad sole depth below the undisturbed surface (m, > 0 in the soil); state:
    ``STATE_WIDTH`` floats, zeros before the first call; force: out, (3,) world force (N).
    """
    if state[READY] == 0.0:
        state[READY], state[PREV_X], state[PREV_Y] = 1.0, x, y
    dx, dy = x - state[PREV_X], y - state[PREV_Y]
    state[PREV_X], state[PREV_Y] = x, y
    force[0] = force[1] = force[2] = 0.0
    state[SINK] = depth_m
    if depth_m <= 0.0:
        state[CONTACT] = state[FN] = state[FT] = state[FB] = state[J_X] = state[J_Y] = 0.0
        return
    area = math.pi * radius_m * radius_m
    s = math.hypot(x - state[FP_X], y - state[FP_Y])
    z_prev = state[FP_DEPTH] * footprint_overlap(s, radius_m)
    if depth_m >= z_prev:  # fresh soil or past the footprint: plastic, the footprint deepens
        p = _pressure(prm, radius_m, depth_m)
        state[FP_X], state[FP_Y], state[FP_DEPTH] = x, y, depth_m
    else:  # inside the footprint: the elastic unloading-reloading line
        p = max(0.0, _pressure(prm, radius_m, z_prev) - prm[7] * (z_prev - depth_m))
    if state[CONTACT] == 0.0:  # touch-down: shear displacement counts from here
        state[CONTACT], state[J_X], state[J_Y] = 1.0, 0.0, 0.0
    else:
        state[J_X] += dx
        state[J_Y] += dy
    fn = p * area
    j = math.hypot(state[J_X], state[J_Y])
    fx = fy = shear = bulldoze = 0.0
    if j > 0.0:
        tau = (prm[3] + p * prm[4]) * (1.0 - math.exp(-j / prm[5]))
        shear = area * tau
        fx, fy = -shear * state[J_X] / j, -shear * state[J_Y] / j
    v = math.hypot(dx, dy) / dt_s
    if v > 0.0:
        gamma = prm[6] * _GRAVITY
        per_width = 0.5 * gamma * depth_m * depth_m * prm[8] + 2.0 * prm[3] * depth_m * math.sqrt(
            prm[8])
        bulldoze = 2.0 * radius_m * per_width * math.tanh(v / _BULLDOZE_V0)
        fx -= bulldoze * dx / (v * dt_s)
        fy -= bulldoze * dy / (v * dt_s)
    force[0], force[1], force[2] = fx, fy, fn
    state[FN], state[FT], state[FB] = fn, shear, bulldoze
