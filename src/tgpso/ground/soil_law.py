"""The Bekker-Wong foot-soil force law, per foot and step: pure, compiled with numba.

One function, ``soil_step_on``, called every physics step for each foot (or bevameter plate)
over a deformable patch, by the MuJoCo callback (``tgpso.sim.soil_engine``) and directly by
the tests; ``soil_step`` is it on level ground, ``soil_force_on`` the force alone, leaving the
state as it is.  Units SI; z is depth below the undisturbed surface (m), positive down, along
the surface's normal.

On any surface (the surface z = h(x, y) with the gradient (gx, gy) under the pad; the engine
measures the depth from the tangent plane there, ``tgpso.ground.soil_surface``): the law is
the level law in the surface's own frame.  Positions (the pad, its print, the last step's) are
the surface's (x, y) coordinates; lengths and dot products of steps in them are taken on the
surface, |(dx, dy, gx dx + gy dy)|; the pressure-sinkage force acts along the normal
n = (-gx, -gy, 1) / |.|, shear and bulldozing along the travel's direction in the tangent
plane.  On a plane this is exactly the level law turned into the plane (tested); over relief it
is that law in the tangent plane under the pad.  Level ground, (gx, gy) = (0, 0), runs the
floating-point operations of the level law and nothing else.

Normal (Bekker 1956; Wong, *Theory of Ground Vehicles*, 4th ed., 2008, ch. 2):
    fresh soil   p = (kc / b + kphi) z^n             (b = pad radius, as Wong for circles)
    footprint    p = max(0, p(D) - k_u (D - z))      for z < D
where D is the depth the soil was pressed to (its footprint): loading past it is plastic and
deepens the footprint, unloading and re-loading follow the stiff elastic line of slope k_u
back up to it (Wong's unloading-reloading model with a constant k_u).

Footprint memory: a footprint is a disc (centre, depth D) of the pad's radius.  A pad whose
centre is s from it lies over it with the fraction a(s) = overlap(s, b) / (pi b^2) of its
area and over fresh soil with the rest, the crescent outside it.  The part inside meets the
footprint (the elastic line, or the Bekker curve past D), the crescent fresh soil:
    Fn = pi b^2 [a p_inside(z) + (1 - a) p(z)].
So a foot landing in its own footprint meets it whole (a = 1); a foot dragged out of it
meets fresh-soil pressure only on its leading crescent, and more of it the further it goes
(a pad that has left the print, a = 0, meets fresh soil whole).  The footprint moves to the
pad whenever the whole pad yields, i.e. it presses past D (the crescent, being fresh, always
yields), or when the pad has left it; otherwise it stays (of the two discs, the old print and
the pad at depth z < D, it is the one that forgets less pressed soil).  When a pad lifts
clear, its footprint stays where it is.

Tangential (Janosi & Hanamoto 1961; Mohr-Coulomb): the shear strength of each part of the
pad is tau_max = min(c, p) + p tan phi at that part's pressure p, and the shear force is
    F_t = pi b^2 [a tau_max(p_inside) + (1 - a) tau_max(p)] (1 - exp(-|j| / K))
against the shear displacement j.  Cohesion acts only where the pad presses on the soil:
over the whole of a part that presses with at least c (every loaded pad: the textbook
(c + p tan phi)), over the share p / c of it below that, so a pad carrying no normal load
(in its footprint above the elastic line's zero) feels no shear at all, and the shear goes
to zero continuously with the load.  j is the pad's horizontal travel since touch-down, a
vector; a step against it (the slip direction reverses by more than 90 degrees) starts a new
shear history: the soil yields, j restarts from that step, and the force in the new direction
builds from zero along the Janosi curve.
Bulldozing (Wong, ch. 2, after Bekker's passive earth pressure): a pad sunk by z moving
horizontally pushes a soil wedge; Rankine's passive resistance per unit width,
R = 0.5 gamma z^2 N_phi + 2 c z sqrt(N_phi) with N_phi = tan^2(45 deg + phi / 2) and
gamma = rho g (the ground's gravity), over the pad's diameter, opposes the pad's travel j and
is mobilised along it like the shear, R (1 - exp(-|j| / K)) min(1, Fn / (pi b^2 p(z)))
(passive earth pressure develops with the wall's displacement, and a pad pushes a wedge only
as far as it bears on the soil: fully on fresh soil, not at all once it has unloaded in its
print; Wong gives no law for a pad, and K is the soil's own displacement scale).  Soil
presets version 1 smoothed it by tanh(|v| / 1 cm/s) of the last step's velocity: a damper of
R / (1 cm/s), up to 19 kN s/m, far too stiff for an explicit force at dt = 1 ms, which
chattered (a pad's velocity changed sign in 22 % of wet-loam steps) and moved wet-loam speeds
by 2-3.5 % per halving of dt.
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
    PARAM_WIDTH,
    PREV_X,
    PREV_Y,
    READY,
    SINK,
    STATE_NAMES,
    STATE_WIDTH,
)

__all__ = [
    "PARAM_NAMES",
    "PARAM_WIDTH",
    "STATE_NAMES",
    "STATE_WIDTH",
    "footprint_overlap",
    "shear_strength_pa",
    "soil_force_on",
    "soil_step",
    "soil_step_on",
]



@njit(cache=True)
def footprint_overlap(distance_m: float, radius_m: float) -> float:
    """Area fraction of a disc of radius r covered by an equal disc whose centre is s away."""
    s = distance_m / (2.0 * radius_m)
    if s >= 1.0:
        return 0.0
    return (2.0 / math.pi) * (math.acos(s) - s * math.sqrt(1.0 - s * s))


@njit(cache=True)
def shear_strength_pa(cohesion_pa: float, tan_phi: float, pressure_pa: float) -> float:
    """Mohr-Coulomb strength of soil the pad presses with ``pressure_pa``: min(c, p) + p tan phi
    (cohesion only over the pressed share of the area, all of it from p = c up)."""
    if pressure_pa <= 0.0:
        return 0.0
    return min(cohesion_pa, pressure_pa) + pressure_pa * tan_phi


@njit(cache=True)
def _pressure(prm: np.ndarray, radius_m: float, z: float) -> float:
    if z <= 0.0:
        return 0.0
    return (prm[1] / radius_m + prm[2]) * z ** prm[0]


@njit(cache=True)
def _length(a: float, b: float, gx: float, gy: float, level: bool) -> float:
    """Length on the surface of the step (a, b) in its (x, y) coordinates, where its gradient is
    (gx, gy): |(a, b, a gx + b gy)| (math.hypot on level ground)."""
    if level:
        return math.hypot(a, b)
    c = a * gx + b * gy
    return math.sqrt(a * a + b * b + c * c)


@njit(cache=True)
def _dot(a: float, b: float, c: float, d: float, gx: float, gy: float, level: bool) -> float:
    """Dot product on the surface of the steps (a, b) and (c, d) (see ``_length``)."""
    if level:
        return a * c + b * d
    return a * c + b * d + (a * gx + b * gy) * (c * gx + d * gy)


@njit(cache=True)
def _forces(prm: np.ndarray, radius_m: float, depth_m: float, inside: float, p_in: float,
            fresh: float, jx: float, jy: float, gx: float, gy: float, level: bool,
            force: np.ndarray) -> tuple[float, float, float]:
    """The soil's force on a pad at depth_m (> 0) with the share ``inside`` of it over its
    print (pressure p_in there, fresh soil's elsewhere) and shear travel (jx, jy): written to
    ``force`` (world), returned as (normal, shear, bulldozing) magnitudes."""
    area = math.pi * radius_m * radius_m
    fn = area * (inside * p_in + (1.0 - inside) * fresh)
    j = _length(jx, jy, gx, gy, level)
    jz = jx * gx + jy * gy  # the travel's rise along the surface
    fx = fy = fz = shear = bulldoze = 0.0
    if j > 0.0:
        c, tan_phi = prm[3], prm[4]
        strength = (inside * shear_strength_pa(c, tan_phi, p_in)
                    + (1.0 - inside) * shear_strength_pa(c, tan_phi, fresh))
        shear = area * strength * (1.0 - math.exp(-j / prm[5]))
        fx, fy = -shear * jx / j, -shear * jy / j
        if not level:
            fz = -shear * jz / j
    if j > 0.0:  # the wedge's passive resistance, mobilised by the same travel as the shear
        gamma = prm[6] * prm[9]
        per_width = 0.5 * gamma * depth_m * depth_m * prm[8] + 2.0 * prm[3] * depth_m * math.sqrt(
            prm[8])
        bearing = min(1.0, fn / (area * fresh))  # the wedge acts as far as the pad presses
        bulldoze = 2.0 * radius_m * per_width * (1.0 - math.exp(-j / prm[5])) * bearing
        fx -= bulldoze * jx / j
        fy -= bulldoze * jy / j
        if not level:
            fz -= bulldoze * jz / j
    if level:
        force[0], force[1], force[2] = fx, fy, fn
    else:  # the pressure-sinkage force along the normal
        nz = 1.0 / math.sqrt(1.0 + gx * gx + gy * gy)
        force[0], force[1], force[2] = fx - fn * gx * nz, fy - fn * gy * nz, fz + fn * nz
    return fn, shear, bulldoze


@njit(cache=True)
def _print_pressure(prm: np.ndarray, radius_m: float, depth_m: float, print_depth: float
                    ) -> float:
    """Pressure over the print of depth D at depth z < D: its elastic unloading-reloading line."""
    return max(0.0, _pressure(prm, radius_m, print_depth) - prm[7] * (print_depth - depth_m))


@njit(cache=True)
def soil_force_on(prm: np.ndarray, radius_m: float, x: float, y: float, gx: float, gy: float,
                  depth_m: float, state: np.ndarray, force: np.ndarray) -> None:
    """The force ``soil_step_on`` would apply at this pose, from ``state`` as it is and
    without changing it (not even its last forces): a second evaluation at a simulated time
    the state was already advanced at (an ``mj_forward`` between steps).  The print is met as
    it lies (past its depth, fresh soil), the shear travel is the state's."""
    level = gx == 0.0 and gy == 0.0
    force[0] = force[1] = force[2] = 0.0
    if depth_m <= 0.0:
        return
    inside = footprint_overlap(_length(x - state[FP_X], y - state[FP_Y], gx, gy, level),
                               radius_m)
    fresh = _pressure(prm, radius_m, depth_m)
    print_depth = state[FP_DEPTH]
    p_in = fresh
    if not (depth_m >= print_depth or inside == 0.0):
        p_in = _print_pressure(prm, radius_m, depth_m, print_depth)
    touching = state[CONTACT] != 0.0
    _forces(prm, radius_m, depth_m, inside, p_in, fresh, state[J_X] if touching else 0.0,
            state[J_Y] if touching else 0.0, gx, gy, level, force)


@njit(cache=True)
def soil_step(prm: np.ndarray, radius_m: float, x: float, y: float, depth_m: float,
              dt_s: float, state: np.ndarray, force: np.ndarray) -> None:
    """Advance one pad's soil state by a step and write the soil's force on it (level ground).

    prm: parameters (``PARAM_NAMES``); radius_m: pad radius b; (x, y): pad centre (m, world);
    depth_m: pad sole depth below the undisturbed surface (m, > 0 in the soil); state:
    ``STATE_WIDTH`` floats, zeros before the first call; force: out, (3,) world force (N).
    """
    soil_step_on(prm, radius_m, x, y, 0.0, 0.0, depth_m, dt_s, state, force)


@njit(cache=True)
def soil_step_on(prm: np.ndarray, radius_m: float, x: float, y: float, gx: float, gy: float,
                 depth_m: float, dt_s: float, state: np.ndarray, force: np.ndarray) -> None:
    """``soil_step`` on a surface z = h(x, y) whose gradient under the pad is (gx, gy).

    The surface's own coordinates are (x, y), the horizontal position of a point of it (the
    surface is the graph of h): the pad centre (its sole's centre on the surface), the
    footprints and the previous position are stored in them, and lengths in them (the
    footprint's distance, the shear travel) are measured on the surface, with the gradient
    under the pad.  depth_m is the sole's depth below the surface along its normal
    n = (-gx, -gy, 1) / |.|; the pressure-sinkage force acts along n, shear and bulldozing
    in the tangent plane against the travel.  (gx, gy) = (0, 0) is level ground: exactly the
    floating-point operations of the level law.
    """
    level = gx == 0.0 and gy == 0.0
    if state[READY] == 0.0:
        state[READY], state[PREV_X], state[PREV_Y] = 1.0, x, y
    dx, dy = x - state[PREV_X], y - state[PREV_Y]
    state[PREV_X], state[PREV_Y] = x, y
    force[0] = force[1] = force[2] = 0.0
    state[SINK] = depth_m
    if depth_m <= 0.0:
        state[CONTACT] = state[FN] = state[FT] = state[FB] = state[J_X] = state[J_Y] = 0.0
        return
    inside = footprint_overlap(_length(x - state[FP_X], y - state[FP_Y], gx, gy, level),
                               radius_m)
    fresh = _pressure(prm, radius_m, depth_m)  # the crescent outside the print: fresh soil
    print_depth = state[FP_DEPTH]
    if depth_m >= print_depth or inside == 0.0:  # the whole pad yields: the print follows it
        p_in = fresh
        state[FP_X], state[FP_Y], state[FP_DEPTH] = x, y, depth_m
    else:  # the part over the print: its elastic unloading-reloading line
        p_in = _print_pressure(prm, radius_m, depth_m, print_depth)
    if state[CONTACT] == 0.0:  # touch-down: shear displacement counts from here
        state[CONTACT], state[J_X], state[J_Y] = 1.0, 0.0, 0.0
    elif _dot(dx, dy, state[J_X], state[J_Y], gx, gy, level) < 0.0:  # the slip reverses
        state[J_X], state[J_Y] = dx, dy  # a new shear history
    else:
        state[J_X] += dx
        state[J_Y] += dy
    fn, shear, bulldoze = _forces(prm, radius_m, depth_m, inside, p_in, fresh, state[J_X],
                                  state[J_Y], gx, gy, level, force)
    state[FN], state[FT], state[FB] = fn, shear, bulldoze
