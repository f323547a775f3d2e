"""Spreading gaits over the search box (for surveys, benchmarks and grids)."""

from __future__ import annotations

import numpy as np

from tgpso.gait.params import BOUNDS, GaitParams

__all__ = ["sample_gaits"]


def sample_gaits(n: int, seed: int = 0) -> list[GaitParams]:
    """n gaits spread over the search box by a scrambled Latin hypercube (seeded)."""
    from scipy.stats import qmc  # here: scipy.stats costs seconds to import in every worker

    lo, hi = np.array(BOUNDS).T
    x = qmc.scale(qmc.LatinHypercube(d=3, rng=np.random.default_rng(seed)).random(n), lo, hi)
    return [GaitParams.from_tuple(row.tolist()) for row in x]
