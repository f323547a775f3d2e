"""Benchmark functions: known optimum value and location, customary boxes, any dimension."""

from __future__ import annotations

import numpy as np
import pytest

from tgpso.optim import FUNCTIONS, get_function

BOXES = {
    "sphere": (-100, 100), "rosenbrock": (-30, 30), "rastrigin": (-5.12, 5.12),
    "ackley": (-32, 32), "griewank": (-600, 600), "schwefel": (-500, 500),
    "styblinski-tang": (-5, 5),
}
OPTIMA_PER_DIM = {"schwefel": -418.9828872724337, "styblinski-tang": -39.16616570377141}


def test_all_functions_present_with_customary_boxes() -> None:
    assert set(FUNCTIONS) == set(BOXES)
    for name, (lo, hi) in BOXES.items():
        b = get_function(name).bounds(4)
        assert b.shape == (4, 2) and np.all(b[:, 0] == lo) and np.all(b[:, 1] == hi)


@pytest.mark.parametrize("dim", [2, 3, 10])
@pytest.mark.parametrize("name", list(BOXES))
def test_known_optimum_is_the_minimum(name: str, dim: int) -> None:
    f = get_function(name)
    xstar = f.optimum_x(dim)
    fstar = f.optimum_value(dim)
    assert fstar == pytest.approx(OPTIMA_PER_DIM.get(name, 0.0) * dim, abs=1e-9)
    assert f(xstar) == pytest.approx(fstar, abs=1e-12)
    rng = np.random.default_rng(0)
    lo, hi = f.bounds(dim).T
    samples = lo + rng.random((2000, dim)) * (hi - lo)
    assert np.all(f(samples) >= fstar - 1e-9)
    near = xstar + rng.normal(scale=1e-4 * (hi - lo), size=(200, dim))
    assert np.all(f(near) >= fstar - 1e-9)


def test_single_point_and_batch_agree() -> None:
    f = get_function("rastrigin")
    x = np.array([[0.5, -1.0, 2.0], [0.0, 0.0, 0.0]])
    assert f(x)[0] == f(x[0])
    assert isinstance(f(x[0]), float) and f(x).shape == (2,)


def test_bad_dimensions_and_names() -> None:
    with pytest.raises(ValueError, match="rosenbrock"):
        get_function("rosenbrock").bounds(1)
    with pytest.raises(ValueError):
        get_function("sphere").bounds(0)
    with pytest.raises(ValueError, match="choose from"):
        get_function("nope")
