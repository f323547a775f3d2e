"""Benchmark functions for verifying the optimizers: any dimension, known optimum, customary box.

Forms and boxes follow the benchmark tables of the GWO paper (Mirjalili et al. 2014, F1 sphere,
F5 Rosenbrock, F8 Schwefel 2.26, F9 Rastrigin, F10 Ackley, F11 Griewank), so results compare
with the algorithms' own papers; Styblinski-Tang is Styblinski & Tang (1990).  Every function
takes points as rows, shape (n, d) (or one point, shape (d,)), and returns losses, shape (n,)
(or a float).  The box is the same interval in every dimension.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from tgpso.optim.space import FloatArray

_SCHWEFEL_X = 420.96874635998205  # stationary point of -x sin(sqrt|x|), solved numerically
_STYBLINSKI_X = -2.903534027771177  # root of 4x^3 - 32x + 5 = 0 (the global minimum)


def sphere(x: FloatArray) -> FloatArray:
    """sum x_j^2."""
    return np.sum(x**2, axis=-1)


def rastrigin(x: FloatArray) -> FloatArray:
    """10 d + sum (x_j^2 - 10 cos(2 pi x_j))."""
    return 10.0 * x.shape[-1] + np.sum(x**2 - 10.0 * np.cos(2.0 * np.pi * x), axis=-1)


def rosenbrock(x: FloatArray) -> FloatArray:
    """sum_{j<d} 100 (x_{j+1} - x_j^2)^2 + (x_j - 1)^2."""
    head, tail = x[..., :-1], x[..., 1:]
    return np.sum(100.0 * (tail - head**2) ** 2 + (head - 1.0) ** 2, axis=-1)


def ackley(x: FloatArray) -> FloatArray:
    """-20 exp(-0.2 sqrt(mean x^2)) - exp(mean cos(2 pi x)) + 20 + e."""
    a = -20.0 * np.exp(-0.2 * np.sqrt(np.mean(x**2, axis=-1)))
    b = -np.exp(np.mean(np.cos(2.0 * np.pi * x), axis=-1))
    return a + b + 20.0 + math.e


def griewank(x: FloatArray) -> FloatArray:
    """1 + sum x_j^2 / 4000 - prod cos(x_j / sqrt(j)), j = 1..d."""
    j = np.arange(1, x.shape[-1] + 1)
    return 1.0 + np.sum(x**2, axis=-1) / 4000.0 - np.prod(np.cos(x / np.sqrt(j)), axis=-1)


def schwefel(x: FloatArray) -> FloatArray:
    """sum -x_j sin(sqrt|x_j|) (Schwefel 2.26; minimum -418.9829 d)."""
    return np.sum(-x * np.sin(np.sqrt(np.abs(x))), axis=-1)


def styblinski_tang(x: FloatArray) -> FloatArray:
    """0.5 sum (x_j^4 - 16 x_j^2 + 5 x_j) (minimum -39.16617 d)."""
    return 0.5 * np.sum(x**4 - 16.0 * x**2 + 5.0 * x, axis=-1)


@dataclass(frozen=True)
class BenchmarkFunction:
    """A test function with its customary box ``[low, high]^d`` and its global minimiser
    ``x* = (optimum_coordinate, ...)``."""

    name: str
    fn: Callable[[FloatArray], FloatArray]
    low: float
    high: float
    optimum_coordinate: float
    min_dim: int = 1

    def check_dim(self, dim: int) -> int:
        if isinstance(dim, bool) or not isinstance(dim, (int, np.integer)) or dim < self.min_dim:
            raise ValueError(f"{self.name}: dimension must be an integer >= {self.min_dim}, "
                             f"got {dim!r}")
        return int(dim)

    def __call__(self, x: ArrayLike) -> FloatArray | float:
        xa = np.asarray(x, dtype=float)
        if xa.ndim not in (1, 2) or xa.shape[-1] < self.min_dim:
            raise ValueError(f"{self.name}: expected points of dimension >= {self.min_dim} as "
                             f"rows, got shape {xa.shape}")
        out = self.fn(xa)
        return float(out) if xa.ndim == 1 else np.asarray(out, dtype=float)

    def bounds(self, dim: int) -> FloatArray:
        """The search box as ``(dim, 2)`` (low, high) pairs."""
        return np.tile([self.low, self.high], (self.check_dim(dim), 1))

    def optimum_x(self, dim: int) -> FloatArray:
        return np.full(self.check_dim(dim), self.optimum_coordinate)

    def optimum_value(self, dim: int) -> float:
        return float(self.fn(self.optimum_x(dim)[None, :])[0])


FUNCTIONS: dict[str, BenchmarkFunction] = {
    f.name: f
    for f in (
        BenchmarkFunction("sphere", sphere, -100.0, 100.0, 0.0),
        BenchmarkFunction("rastrigin", rastrigin, -5.12, 5.12, 0.0),
        BenchmarkFunction("rosenbrock", rosenbrock, -30.0, 30.0, 1.0, min_dim=2),
        BenchmarkFunction("ackley", ackley, -32.0, 32.0, 0.0),
        BenchmarkFunction("griewank", griewank, -600.0, 600.0, 0.0),
        BenchmarkFunction("schwefel", schwefel, -500.0, 500.0, _SCHWEFEL_X),
        BenchmarkFunction("styblinski-tang", styblinski_tang, -5.0, 5.0, _STYBLINSKI_X),
    )
}


def get_function(name: str) -> BenchmarkFunction:
    """The benchmark function called ``name`` (see ``FUNCTIONS``)."""
    try:
        return FUNCTIONS[name]
    except KeyError:
        raise ValueError(
            f"unknown test function {name!r}; choose from: {', '.join(FUNCTIONS)}"
        ) from None
