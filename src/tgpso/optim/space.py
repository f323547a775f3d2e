"""The search box, its map to the unit cube, and the samplers that start a population.

Every optimizer works internally in the unit cube [0, 1]^d; ``Box`` maps to and from the
caller's coordinates (affine per axis).  Samplers draw only from the ``numpy.random.Generator``
they are given, so a run is reproduced by reproducing that generator's state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Box:
    """Axis-aligned search box ``lower[j] <= x[j] <= upper[j]`` with finite, ordered bounds."""

    lower: FloatArray
    upper: FloatArray

    def __post_init__(self) -> None:
        lo = np.asarray(self.lower, dtype=float).reshape(-1)
        hi = np.asarray(self.upper, dtype=float).reshape(-1)
        if lo.shape != hi.shape or lo.size == 0:
            raise ValueError(f"bounds: need as many lower as upper bounds (>= 1), got {lo} / {hi}")
        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise ValueError("bounds: every bound must be finite")
        if not np.all(hi > lo):
            raise ValueError(f"bounds: each lower bound must be below its upper bound: {lo} / {hi}")
        lo.setflags(write=False)
        hi.setflags(write=False)
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)

    @classmethod
    def from_bounds(cls, bounds: ArrayLike) -> Box:
        """Build from a ``(d, 2)`` array-like of ``(low, high)`` pairs (scipy's convention)."""
        arr = np.asarray(bounds, dtype=float)
        if arr.ndim != 2 or arr.shape[1] != 2:
            raise ValueError(f"bounds: expected d pairs (low, high), got shape {arr.shape}")
        return cls(arr[:, 0], arr[:, 1])

    @property
    def dim(self) -> int:
        return int(self.lower.size)

    @property
    def width(self) -> FloatArray:
        return self.upper - self.lower

    def as_pairs(self) -> list[list[float]]:
        """``[[low, high], ...]``: the JSON-friendly form ``from_bounds`` accepts."""
        return [[float(a), float(b)] for a, b in zip(self.lower, self.upper, strict=True)]

    def to_unit(self, x: ArrayLike) -> FloatArray:
        """Caller coordinates -> unit cube (not clipped)."""
        return (np.asarray(x, dtype=float) - self.lower) / self.width

    def from_unit(self, u: ArrayLike) -> FloatArray:
        """Unit cube -> caller coordinates, clipped so rounding never leaves the box."""
        x = self.lower + np.asarray(u, dtype=float) * self.width
        return np.clip(x, self.lower, self.upper)

    def origin_in_unit(self) -> FloatArray:
        """Where the caller's coordinate origin x = 0 lies in the unit cube (may be outside it).

        Needed by the algorithms whose update is not translation invariant (GWO, NGO): applying
        their equations to ``u - origin_in_unit()`` reproduces the published algorithm run in
        the caller's coordinates exactly, because those equations are invariant to per-axis
        scaling.
        """
        return -self.lower / self.width


def latin_hypercube(n: int, dim: int, rng: np.random.Generator) -> FloatArray:
    """``n`` points in [0, 1)^dim by Latin hypercube sampling (paper eq. 9).

    Each axis is cut into ``n`` equal strata and every stratum holds exactly one point:
    ``x_ij = (pi_j(i) + u_ij) / n`` with a random permutation ``pi_j`` and ``u_ij ~ U(0, 1)``.
    Implemented by ``scipy.stats.qmc.LatinHypercube``, seeded with one integer drawn from
    ``rng``.  (Handing it ``rng`` itself would make scipy *spawn* a child through the seed
    sequence, which ``rng.bit_generator.state`` does not record, breaking bit-for-bit resume.)
    """
    if n < 1 or dim < 1:
        raise ValueError(f"latin_hypercube: need n >= 1 and dim >= 1, got n={n}, dim={dim}")
    seed = int(rng.integers(0, 2**63 - 1))
    from scipy.stats import qmc  # here: scipy.stats costs seconds to import in every worker

    return np.asarray(qmc.LatinHypercube(d=dim, rng=seed).random(n), dtype=float)


def uniform(n: int, dim: int, rng: np.random.Generator) -> FloatArray:
    """``n`` independent uniform points in [0, 1)^dim (the classic random initialisation)."""
    return rng.random((n, dim))


def n_generations(budget: int, population: int) -> int:
    """Generations needed to spend ``budget`` evaluations, the last possibly partial."""
    return math.ceil(budget / population)
