"""Layout of the per-foot soil state and the soil parameter row (no numba: cheap to import).

The soil law (``tgpso.ground.soil_law``, compiled) reads and writes rows of this layout; the
ground model, the bevameter and the render overlays only name its columns, so importing them
does not load the compiler.
"""

from __future__ import annotations

__all__ = ["PARAM_NAMES", "PARAM_WIDTH", "STATE_NAMES", "STATE_WIDTH"]

PARAM_NAMES = ("n", "kc", "kphi", "cohesion_pa", "tan_phi", "shear_modulus_m", "density",
               "unloading_pa_per_m", "n_phi", "gravity_mps2")
"""Layout of the parameter row ``soil_step`` reads (``BekkerWong.params``)."""
PARAM_WIDTH = len(PARAM_NAMES)
STATE_NAMES = ("ready", "prev_x", "prev_y", "footprint_x", "footprint_y", "footprint_depth",
               "shear_x", "shear_y", "in_contact", "normal_force_n", "sinkage_m",
               "shear_force_n", "bulldozing_force_n")
"""Per-foot state, carried from step to step (and recorded): see ``soil_step``.  Positions are
in the surface's (x, y) coordinates (``soil_step_on``); ``ready`` is 0 before the first step,
then the soil engine's stamp, 1 + the simulated time (s) of the step that last advanced it."""
STATE_WIDTH = len(STATE_NAMES)
(READY, PREV_X, PREV_Y, FP_X, FP_Y, FP_DEPTH, J_X, J_Y, CONTACT, FN, SINK, FT,
 FB) = range(STATE_WIDTH)
