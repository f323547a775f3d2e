"""Adapters for what a user would pick instead: CMA-ES (``cma``) and Optuna's TPE (``optuna``).

Both are optional extras, imported only when an adapter builds its backend; a missing package
raises ``MissingDependencyError`` (an ImportError) saying what to install.

Neither library's internal state is JSON, so these adapters checkpoint by *replay*: the state is
the generator's state at construction plus every loss told so far, and ``load_state_dict``
rebuilds the backend and replays the run (asks are deterministic given the generator, so the
resumed run is bit for bit the uninterrupted one).  A digest of all asked points guards the
replay: if a different library version proposes differently, loading fails loudly.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from tgpso.extras import MissingDependencyError as MissingDependencyError
from tgpso.extras import require as _require
from tgpso.optim import serialize as ser
from tgpso.optim.base import Optimizer, check_categories, check_real
from tgpso.optim.space import Box, FloatArray

_BIG = 1e300  # stands in for +inf losses (failed evaluations): both libraries rank, not scale


def require(module: str, extra: str, algorithm: str) -> ModuleType:
    """Import ``module`` or raise MissingDependencyError naming the extra to install."""
    return _require(module, extra, f"optimizer {algorithm!r}")


def _finite(f: FloatArray) -> list[float]:
    return np.clip(np.nan_to_num(f, nan=_BIG, posinf=_BIG, neginf=-_BIG), -_BIG, _BIG).tolist()


class ReplayOptimizer(Optimizer):
    """Base for adapters whose backend is checkpointed by replaying the told losses."""

    module: str = ""
    extra: str = ""

    def __init__(
        self,
        bounds: ArrayLike | Box,
        *,
        population: int = 20,
        budget: int = 600,
        rng: np.random.Generator,
    ) -> None:
        super().__init__(bounds, population=population, budget=budget, rng=rng)
        require(self.module, self.extra, self.name)  # fail at construction, not mid-run
        self._initial_rng = ser.rng_state(self.rng)
        self._told: list[list[float]] = []
        self._digest = ""
        self._backend: Any = None

    @abstractmethod
    def _build(self) -> Any:
        """A fresh backend; may draw from ``self.rng``."""

    @abstractmethod
    def _backend_ask(self) -> FloatArray:
        """The backend's next generation in the unit cube, shape (population, dim)."""

    @abstractmethod
    def _backend_tell(self, f: FloatArray) -> None:
        """Losses of the first ``len(f)`` points of the last generation."""

    def _propose(self) -> FloatArray:
        if self._backend is None:
            self._backend = self._build()
        u = np.asarray(self._backend_ask(), dtype=float)
        self._digest = ser.digest(self._digest, u)
        return u

    def _observe(self, u: FloatArray, f: FloatArray) -> bool:
        self._told.append(f.tolist())
        self._backend_tell(f)
        return True

    def _get_state(self) -> dict[str, Any]:
        return {
            "initial_rng": self._initial_rng,
            "told": [ser.encode_floats(f) for f in self._told],
            "digest": self._digest,
        }

    def _set_state(self, state: dict[str, Any]) -> None:
        saved_rng = ser.rng_state(self.rng)
        self._initial_rng = state["initial_rng"]
        ser.set_rng_state(self.rng, self._initial_rng)
        self._backend, self._told, self._digest = None, [], ""
        for told in state["told"]:
            f = ser.decode_floats(told).reshape(-1)
            self._propose()
            self._observe(np.empty((0, self.dim)), f)
        if self._pending is not None:
            self._propose()
        if self._digest != state["digest"] or ser.rng_state(self.rng) != saved_rng:
            raise RuntimeError(
                f"{self.name} optimizer: replaying the checkpoint proposed different points; "
                f"was it written with another version of {self.module!r}?"
            )


class _GeneratorRandn:
    """pycma's ``randn(lam, N)`` option served by our Generator (never the global np.random)."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def __call__(self, *shape: int) -> FloatArray:
        return self.rng.standard_normal(shape)


class CMAES(ReplayOptimizer):
    """CMA-ES (Hansen & Ostermeier 2001) through pycma, in the unit cube.

    Start: mean uniform at random in the box, ``sigma0 = 0.25`` of the box width (pycma's advice:
    about a quarter of the domain), popsize = ``population``, box handled by pycma's
    ``BoundTransform``.  If pycma's own termination criteria fire before the budget is spent
    it restarts from a new random mean (same popsize) until the budget is used.  A final partial
    generation is evaluated but not told to pycma (it needs whole generations).
    """

    name = "cma"
    min_population = 3
    module = "cma"
    extra = "cma"

    def __init__(
        self,
        bounds: ArrayLike | Box,
        *,
        population: int = 20,
        budget: int = 600,
        rng: np.random.Generator,
        sigma0: float = 0.25,
        options: dict[str, Any] | None = None,
    ) -> None:
        super().__init__(bounds, population=population, budget=budget, rng=rng)
        self.sigma0 = check_real("cma optimizer: sigma0", sigma0, 1e-9, 1.0)
        self.options = dict(options or {})
        self.restarts: list[str] = []
        self._last: list[Any] = []

    def _new_es(self) -> Any:
        cma = require("cma", "cma", self.name)
        opts = {
            "popsize": self.population,
            "bounds": [0.0, 1.0],
            "randn": _GeneratorRandn(self.rng),
            "seed": math.nan,  # "do nothing" with numpy's global generator
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
            **self.options,
        }
        return cma.CMAEvolutionStrategy(self.rng.random(self.dim), self.sigma0, opts)

    def _build(self) -> Any:
        self.restarts = []
        return self._new_es()

    def _backend_ask(self) -> FloatArray:
        reasons = self._backend.stop()
        if reasons:
            self.restarts.append(", ".join(sorted(map(str, reasons))))
            self._backend = self._new_es()
        self._last = self._backend.ask()
        return np.array(self._last, dtype=float)

    def _backend_tell(self, f: FloatArray) -> None:
        if len(f) == len(self._last):
            self._backend.tell(self._last, _finite(f))


class TPE(ReplayOptimizer):
    """Optuna's Tree-structured Parzen Estimator (Bergstra et al. 2011) with Optuna's defaults.

    Each of the ``d`` coordinates is a float parameter on [0, 1]; the sampler's seed is drawn from
    ``rng``.  A generation of ``population`` trials is asked before any is told, so within a
    generation the trials are independent draws from the same model (run ``population=1`` for
    classic one-at-a-time TPE).  Building the backend sets Optuna's logging to WARNING.

    With ``categories=n`` the last axis is categorical: Optuna's ``CategoricalDistribution``
    over the levels 0 .. n-1 (TPE's categorical Parzen estimator), returned as k / (n - 1) in
    the unit cube (about k in a caller's box [0, n - 1]).
    """

    name = "tpe"
    module = "optuna"
    extra = "optuna"
    takes_categorical = True

    def __init__(
        self,
        bounds: ArrayLike | Box,
        *,
        population: int = 20,
        budget: int = 600,
        rng: np.random.Generator,
        sampler_options: dict[str, Any] | None = None,
        categories: int = 0,
    ) -> None:
        super().__init__(bounds, population=population, budget=budget, rng=rng)
        self.categories = check_categories(f"{self.name} optimizer", categories, self.dim)
        self.sampler_options = dict(sampler_options or {})
        self._names: list[str] = []
        self._dists: dict[str, Any] = {}
        self._trials: list[Any] = []

    def _build(self) -> Any:
        optuna = require("optuna", "optuna", self.name)
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        seed = int(self.rng.integers(0, 2**32 - 1))
        sampler = optuna.samplers.TPESampler(seed=seed, **self.sampler_options)
        n_float = self.dim - (1 if self.categories else 0)
        self._names = [f"x{j}" for j in range(n_float)]
        dist = optuna.distributions.FloatDistribution(0.0, 1.0)
        self._dists = dict.fromkeys(self._names, dist)
        if self.categories:
            self._dists["category"] = optuna.distributions.CategoricalDistribution(
                list(range(self.categories)))
        return optuna.create_study(direction="minimize", sampler=sampler)

    def _backend_ask(self) -> FloatArray:
        self._trials = [self._backend.ask(self._dists) for _ in range(self.population)]
        rows = [[t.params[n] for n in self._names] for t in self._trials]
        if self.categories:
            levels = self.categories - 1
            rows = [[*r, t.params["category"] / levels] for r, t in zip(rows, self._trials,
                                                                         strict=True)]
        return np.array(rows, dtype=float)

    def _backend_tell(self, f: FloatArray) -> None:
        for trial, value in zip(self._trials, _finite(f), strict=False):
            self._backend.tell(trial, value)
