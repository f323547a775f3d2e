"""The true sinkage of a sensed landing: simulator truth, for the judge and for a controller
given privileged access on purpose (the oracle of a comparison), never for one that senses
as the robot does."""

from __future__ import annotations

import numpy as np

from tgpso.control.sensing import SinkageEstimate
from tgpso.signals import Signals
from tgpso.sim.sensed import SensedSignals

__all__ = ["ORACLE_CHANNELS", "oracle_sinkage_m"]

ORACLE_CHANNELS = frozenset({"foot_pos_m", "ground_height_m"})
"""The privileged traces ``oracle_sinkage_m`` reads."""


def oracle_sinkage_m(signals: Signals | SensedSignals, estimate: SinkageEstimate,
                     first_sample: int = 0) -> float:
    """True sinkage (m) of the estimate's supporting feet at its contact instants, against the
    known ground plane (simulator truth: ``foot_pos_m`` and ``ground_height_m``).

    ``signals`` holds samples from ``first_sample`` on of the whole record (a sensed view
    must have been granted ``ORACLE_CHANNELS``).
    """
    feet = list(estimate.support_feet)
    foot_pos_m, ground_m = signals.foot_pos_m, signals.ground_height_m
    values = []
    for c in estimate.contact_samples:
        r = c - first_sample
        rows = [max(r - 1, 0), r]
        z = foot_pos_m[rows][:, feet, 2].mean(axis=0)
        surface = ground_m[rows][:, feet].mean(axis=0)
        values.append(float(np.mean(surface + signals.foot_radius_m - z)))
    return float(np.mean(values))
