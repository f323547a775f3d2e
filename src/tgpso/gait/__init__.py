"""Pure-NumPy gait: parameters and bounds (``params``), gait families (tripod, tetrapod, ripple,
wave: ``families``), their foot trajectories and open-loop joint targets (``trajectory``), leg
IK/FK (``kinematics``), a phase-carrying oscillator for gait and family changes while walking
(``oscillator``), and gait sampling over the box (``sampling``)."""

from tgpso.gait.families import FAMILIES, FAMILY_NAMES, TRIPOD, GaitFamily, gait_family
from tgpso.gait.kinematics import UnreachableFootError
from tgpso.gait.oscillator import CycleTargets, GaitOscillator
from tgpso.gait.params import BOUNDS, FIXED_GAIT, GaitParams
from tgpso.gait.sampling import sample_gaits
from tgpso.gait.trajectory import (
    joint_targets_at_phase_rad,
    joint_targets_rad,
    joint_targets_rad_batch,
    nominal_joint_angles_rad,
)

__all__ = [
    "BOUNDS",
    "FAMILIES",
    "FAMILY_NAMES",
    "FIXED_GAIT",
    "TRIPOD",
    "CycleTargets",
    "GaitFamily",
    "GaitOscillator",
    "GaitParams",
    "UnreachableFootError",
    "gait_family",
    "joint_targets_at_phase_rad",
    "joint_targets_rad",
    "joint_targets_rad_batch",
    "nominal_joint_angles_rad",
    "sample_gaits",
]
