"""The ask/tell contract every optimizer follows.

``ask()`` returns the next batch of candidates (rows, in the caller's coordinates); the caller
evaluates them however it likes and hands the losses back with ``tell(x, f)``.  Optimizers
minimise.  The evaluation budget is exact: the last batch holds only what still fits.  All
randomness comes from the ``numpy.random.Generator`` passed in (the optimizer draws from it, so
do not share it), and ``state_dict()`` / ``load_state_dict()`` resume a run bit for bit.

Subclasses work in the unit cube and implement four methods: ``_propose`` (the next full
generation), ``_observe`` (take its losses; say whether an iteration ended), ``_get_state`` and
``_set_state`` (their own JSON-safe state).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from tgpso.optim import serialize as ser
from tgpso.optim.space import Box, FloatArray

STATE_FORMAT = 1


def check_int(what: str, value: Any, minimum: int) -> int:
    """``value`` as an int >= ``minimum`` or a ValueError naming ``what``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{what} must be an integer, got {value!r}")
    if value < minimum:
        raise ValueError(f"{what} must be at least {minimum}, got {value}")
    return int(value)


def check_real(what: str, value: Any, low: float = -math.inf, high: float = math.inf) -> float:
    """``value`` as a finite float in [low, high] or a ValueError naming ``what``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{what} must be a number, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and low <= v <= high):
        raise ValueError(f"{what} must be a finite number in [{low:g}, {high:g}], got {value!r}")
    return v


def check_categories(who: str, categories: Any, dim: int) -> int:
    """The number of levels of a categorical last axis: 0 (none) or >= 2, beside at least one
    continuous axis; ValueError naming ``who`` otherwise."""
    n = check_int(f"{who}: categories", categories, 0)
    if n == 1 or (n and dim < 2):
        raise ValueError(f"{who}: a categorical axis needs >= 2 levels beside >= 1 continuous "
                         f"axis, got {n} levels in {dim} dimensions")
    return n


def category_levels(u: FloatArray, categories: int) -> FloatArray:
    """Unit-cube values [0, 1) of a categorical axis -> its levels k / (n - 1), k = floor(u n):
    in the caller's box [0, n - 1] the level k sits at (about) k; read it with ``round``."""
    k = np.minimum(np.floor(np.asarray(u, dtype=float) * categories), categories - 1)
    return k / (categories - 1)


def frame_origin(who: str, frame: str, box: Box) -> FloatArray:
    """The coordinate origin, in the unit cube, about which an origin-scaled update (GWO, NGO)
    works: the problem's own origin (``frame="problem"``, as published) or the cube's corner
    (``frame="unit"``)."""
    if frame not in ("problem", "unit"):
        raise ValueError(f"{who} optimizer: frame must be 'problem' or 'unit', got {frame!r}")
    return box.origin_in_unit() if frame == "problem" else np.zeros(box.dim)


class Optimizer(ABC):
    """Ask/tell minimiser over a box, with an exact evaluation budget.

    Args:
        bounds: ``(d, 2)`` array-like of ``(low, high)`` pairs, or a ``Box``.
        population: candidates per generation (the batch size of ``ask``).
        budget: total objective evaluations; ``ask`` never exceeds it.
        rng: the only source of randomness; the optimizer advances it.
    """

    name: ClassVar[str] = "optimizer"
    min_population: ClassVar[int] = 1
    evaluations_per_agent: ClassVar[int] = 1
    """Evaluations each population member costs per iteration (NGO's two phases: 2)."""
    takes_categorical: ClassVar[bool] = False
    """Whether the optimizer searches a categorical last axis natively (``categories=``)."""

    def __init__(
        self,
        bounds: ArrayLike | Box,
        *,
        population: int = 20,
        budget: int = 600,
        rng: np.random.Generator,
    ) -> None:
        self.box = bounds if isinstance(bounds, Box) else Box.from_bounds(bounds)
        who = f"{self.name} optimizer"
        self.population = check_int(f"{who}: population", population, self.min_population)
        self.budget = check_int(f"{who}: budget", budget, 1)
        if self.budget < self.population:
            raise ValueError(
                f"{self.name} optimizer: budget ({self.budget}) must be at least the population "
                f"({self.population})"
            )
        if not isinstance(rng, np.random.Generator):
            raise TypeError("rng must be a numpy.random.Generator, e.g. np.random.default_rng(0)")
        self.rng = rng
        self._evaluations = 0
        self._best_u: FloatArray | None = None
        self._best_f = math.inf
        self._history_iteration: list[float] = []
        self._history_evaluation: list[float] = []
        self._pending: FloatArray | None = None

    # ---- the contract -----------------------------------------------------------------------
    def ask(self) -> FloatArray:
        """The next batch, shape ``(k, d)`` with ``1 <= k <= population``, inside the bounds.

        Asking again before ``tell`` returns the same pending batch.
        """
        if self._pending is None:
            reason = self.stop()
            if reason is not None:
                raise RuntimeError(f"{self.name} optimizer: ask() after the run stopped ({reason})")
            u = np.asarray(self._propose(), dtype=float)
            remaining = self.budget - self._evaluations
            if u.ndim != 2 or u.shape[1] != self.dim or len(u) < 1:  # a bug, not bad input
                raise RuntimeError(f"{self.name} optimizer: proposed batch has shape {u.shape}")
            self._pending = np.clip(u[:remaining], 0.0, 1.0)
        return self.box.from_unit(self._pending)

    def tell(self, x: ArrayLike, f: ArrayLike) -> None:
        """Report the losses ``f`` of the batch ``x`` returned by the last ``ask``.

        NaN losses (failed evaluations) rank as +inf.
        """
        if self._pending is None:
            raise RuntimeError(f"{self.name} optimizer: tell() without a pending ask()")
        expected = self.box.from_unit(self._pending)
        xa = np.asarray(x, dtype=float)
        if xa.shape != expected.shape or not np.array_equal(xa, expected):
            raise ValueError(f"{self.name} optimizer: tell() needs the batch the last ask() gave")
        fa = np.asarray(f, dtype=float).reshape(-1)
        if fa.shape != (len(expected),):
            raise ValueError(
                f"{self.name} optimizer: tell() got {fa.size} losses for {len(expected)} points"
            )
        fa = np.where(np.isnan(fa), np.inf, fa)
        u, self._pending = self._pending, None
        self._record(u, fa)
        ended = self._observe(u, fa)
        if ended or self._evaluations >= self.budget:
            self._history_iteration.append(self._best_f)
            self._after_iteration()

    def stop(self) -> str | None:
        """Why the run has stopped, or None while it is running."""
        if self._evaluations >= self.budget:
            return f"budget exhausted ({self._evaluations} evaluations)"
        return None

    # ---- read-only results ------------------------------------------------------------------
    @property
    def dim(self) -> int:
        return self.box.dim

    @property
    def evaluations(self) -> int:
        return self._evaluations

    @property
    def iterations(self) -> int:
        """Iterations finished; iteration 0 is the initial population, a final partial counts."""
        return len(self._history_iteration)

    @property
    def best_x(self) -> FloatArray | None:
        return None if self._best_u is None else self.box.from_unit(self._best_u)

    @property
    def best_value(self) -> float:
        return self._best_f

    @property
    def history_iteration(self) -> FloatArray:
        """Best loss so far after each iteration."""
        return np.array(self._history_iteration, dtype=float)

    @property
    def history_evaluation(self) -> FloatArray:
        """Best loss so far after each evaluation."""
        return np.array(self._history_evaluation, dtype=float)

    # ---- checkpointing ----------------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume, as plain JSON-safe Python (see ``serialize``)."""
        return {
            "format": STATE_FORMAT,
            "algorithm": self.name,
            "bounds": self.box.as_pairs(),
            "population": self.population,
            "budget": self.budget,
            "rng": ser.rng_state(self.rng),
            "evaluations": self._evaluations,
            "best_u": ser.encode_optional(self._best_u),
            "best_f": ser.encode_floats(self._best_f),
            "history_iteration": ser.encode_floats(self._history_iteration),
            "history_evaluation": ser.encode_floats(self._history_evaluation),
            "pending": ser.encode_optional(self._pending),
            "algorithm_state": self._get_state(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Resume from ``state_dict()`` output; settings must match this instance's."""
        if state.get("format") != STATE_FORMAT or state.get("algorithm") != self.name:
            raise ValueError(
                f"{self.name} optimizer: state is for {state.get('algorithm')!r} "
                f"(format {state.get('format')!r})"
            )
        mine = (self.box.as_pairs(), self.population, self.budget)
        theirs = (state["bounds"], state["population"], state["budget"])
        if mine != theirs:
            raise ValueError(f"{self.name} optimizer: state has bounds/population/budget {theirs}")
        ser.set_rng_state(self.rng, state["rng"])
        self._evaluations = int(state["evaluations"])
        self._best_u = ser.decode_optional(state["best_u"])
        self._best_f = float(ser.decode_floats(state["best_f"]))
        self._history_iteration = ser.decode_floats(state["history_iteration"]).tolist()
        self._history_evaluation = ser.decode_floats(state["history_evaluation"]).tolist()
        pending = ser.decode_optional(state["pending"])
        self._pending = None if pending is None else pending.reshape(-1, self.dim)
        self._set_state(state["algorithm_state"])

    # ---- for subclasses ---------------------------------------------------------------------
    def _record(self, u: FloatArray, f: FloatArray) -> None:
        for ui, fi in zip(u, f, strict=True):
            if self._best_u is None or fi < self._best_f:
                self._best_f, self._best_u = float(fi), ui.copy()
            self._history_evaluation.append(self._best_f)
        self._evaluations += len(f)

    def _after_iteration(self) -> None:
        """Called after each iteration's best value is recorded (TGPSO watches for stagnation)."""
        return None

    @abstractmethod
    def _propose(self) -> FloatArray:
        """The next full generation in the unit cube; the base class truncates to the budget."""

    @abstractmethod
    def _observe(self, u: FloatArray, f: FloatArray) -> bool:
        """Take the losses of the first ``len(f)`` proposed points; True if an iteration ended."""

    @abstractmethod
    def _get_state(self) -> dict[str, Any]:
        """This algorithm's own state, JSON-safe."""

    @abstractmethod
    def _set_state(self, state: dict[str, Any]) -> None:
        """Inverse of ``_get_state``; called after the base state (incl. rng) is restored."""
