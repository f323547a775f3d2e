"""Test primitives for small samples of run results, all from SciPy, all deterministic.

- ``mann_whitney``: two independent samples (runs of different methods share no randomness).
  Exact null distribution when there are no ties; with ties an exact permutation test over
  every split of the pooled values (SciPy's ``PermutationMethod``), randomised with a fixed seed
  only beyond ``MAX_EXACT_SPLITS`` splits.
- ``sign_test``: one sample against a known constant (the fixed gait is deterministic: its
  reward has no spread over seeds, so it is a number, not a sample).  Exact binomial.
- ``signed_rank``: paired differences, for groups that truly share their randomness (TGPSO and
  its no-reseed ablation with the same seed are identical until the first re-seed).  Exact.
- ``tost``: equivalence within +/- margin as two one-sided tests of the same family shifted by
  the margin (Wellek's non-parametric TOST under a location-shift model); p = the larger one.
- ``cliffs_delta`` (P(X > Y) - P(X < Y), in [-1, 1]) and percentile-bootstrap intervals with a
  generator seeded from the comparison's name, so a report is byte-identical on every run.
- What the seed count allows: the smallest attainable p of each test, and the smallest
  |Cliff's delta| a Mann-Whitney test of n1 x n2 runs can declare at a given level.
"""

from __future__ import annotations

import math
import warnings
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import scipy  # scipy.stats loads on first use (seconds): not when a command only imports this

__all__ = [
    "BOOTSTRAP_RESAMPLES",
    "BOOTSTRAP_SEED",
    "MAX_EXACT_SPLITS",
    "TestResult",
    "bootstrap_ci",
    "cliffs_delta",
    "friedman",
    "holm",
    "keyed_rng",
    "mann_whitney",
    "min_p_mann_whitney",
    "min_p_sign",
    "sign_test",
    "signed_rank",
    "smallest_detectable_delta",
    "smallest_detectable_sign",
    "tost",
]

MAX_EXACT_SPLITS = 20_000
"""Permutation tests enumerate every split up to this many (8 vs 8 runs: 12,870); beyond,
``PERMUTATION_RESAMPLES`` random splits (p no smaller than 1 / (resamples + 1))."""
PERMUTATION_RESAMPLES = 49_999
BOOTSTRAP_RESAMPLES = 4_999
BOOTSTRAP_SEED = 20251011
"""Root of every bootstrap/permutation generator; each comparison adds its own key."""

Alternative = str
Array = np.ndarray


@dataclass(frozen=True)
class TestResult:
    """A test's statistic, p-value and the name of the exact procedure that produced it."""

    statistic: float
    p_value: float
    method: str


def keyed_rng(*key: str) -> np.random.Generator:
    """A generator fixed by ``key`` (e.g. terrain and method): independent of run order."""
    words = [zlib.crc32(k.encode("utf-8")) for k in key]
    return np.random.default_rng(np.random.SeedSequence([BOOTSTRAP_SEED, *words]))


def holm(p_values: Sequence[float]) -> np.ndarray:
    """Holm-Bonferroni adjusted p-values (step-down, monotone, capped at 1), in input order."""
    p = np.asarray(p_values, dtype=float)
    if p.ndim != 1:
        raise ValueError("holm: expected a 1-D sequence of p-values")
    if np.any(np.isnan(p)) or np.any((p < 0) | (p > 1)):
        raise ValueError(f"holm: p-values must lie in [0, 1], got {p.tolist()}")
    m = p.size
    order = np.argsort(p, kind="stable")
    scaled = (m - np.arange(m)) * p[order]
    adjusted = np.empty(m)
    adjusted[order] = np.minimum(np.maximum.accumulate(scaled), 1.0)
    return adjusted


def _samples(*samples: Sequence[float] | Array) -> list[Array]:
    out = [np.asarray(s, dtype=float).reshape(-1) for s in samples]
    if any(s.size == 0 or not np.all(np.isfinite(s)) for s in out):
        raise ValueError("need non-empty samples of finite numbers")
    return out


def mann_whitney(x: Sequence[float] | Array, y: Sequence[float] | Array,
                 alternative: Alternative = "two-sided") -> TestResult:
    """Mann-Whitney U of x against y (U counts pairs with x > y, ties 1/2); exact p."""
    x, y = _samples(x, y)
    if np.unique(np.concatenate([x, y])).size == x.size + y.size:
        result = scipy.stats.mannwhitneyu(x, y, alternative=alternative, method="exact")
        return TestResult(float(result.statistic), float(result.pvalue),
                          "Mann-Whitney U, exact")
    splits = math.comb(x.size + y.size, x.size)
    if splits <= MAX_EXACT_SPLITS:
        method = scipy.stats.PermutationMethod(n_resamples=np.inf)
        name = "Mann-Whitney U, exact permutation (ties)"
    else:
        method = scipy.stats.PermutationMethod(n_resamples=PERMUTATION_RESAMPLES,
                                       rng=keyed_rng("mann-whitney", str(x.size), str(y.size)))
        name = f"Mann-Whitney U, permutation ({PERMUTATION_RESAMPLES} resamples, ties)"
    result = scipy.stats.mannwhitneyu(x, y, alternative=alternative, method=method)
    return TestResult(float(result.statistic), float(result.pvalue), name)


def sign_test(x: Sequence[float] | Array, constant: float,
              alternative: Alternative = "two-sided") -> TestResult:
    """Exact sign test of x against a constant (values equal to it are dropped); the statistic
    is the number of values above it."""
    (x,) = _samples(x)
    above, below = int(np.sum(x > constant)), int(np.sum(x < constant))
    if above + below == 0:
        return TestResult(0.0, 1.0, "sign test, exact (every value equals the constant)")
    result = scipy.stats.binomtest(above, above + below, 0.5, alternative=alternative)
    return TestResult(float(above), float(result.pvalue), "sign test, exact")


def signed_rank(differences: Sequence[float] | Array,
                alternative: Alternative = "two-sided") -> TestResult:
    """Exact Wilcoxon signed-rank test of paired differences (zeros dropped)."""
    (d,) = _samples(differences)
    d = d[d != 0]
    if d.size == 0:
        return TestResult(0.0, 1.0, "Wilcoxon signed-rank, exact (every difference is zero)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # exact with ties in |d| warns; the p is still exact
        result = scipy.stats.wilcoxon(d, alternative=alternative, method="exact")
    return TestResult(float(result.statistic), float(result.pvalue),
                      "Wilcoxon signed-rank, exact")


def tost(kind: str, x: Sequence[float] | Array, other: Sequence[float] | Array | float,
         margin: float) -> TestResult:
    """Equivalence of x and ``other`` within +/- margin: p = max of the two one-sided tests
    (shift <= -margin rejected by x + margin > other; shift >= margin by x - margin < other).

    ``kind`` is ``"independent"`` (Mann-Whitney), ``"constant"`` (sign test against the number
    ``other``) or ``"paired"`` (signed-rank of x - other, paired by position).
    """
    if not (math.isfinite(margin) and margin > 0):
        raise ValueError(f"tost: margin must be a positive number, got {margin!r}")
    (xa,) = _samples(x)
    if kind == "independent":
        (ya,) = _samples(other)  # type: ignore[arg-type]
        low = mann_whitney(xa + margin, ya, "greater")
        high = mann_whitney(xa - margin, ya, "less")
    elif kind == "constant":
        low = sign_test(xa + margin, float(other), "greater")  # type: ignore[arg-type]
        high = sign_test(xa - margin, float(other), "less")  # type: ignore[arg-type]
    elif kind == "paired":
        d = xa - _samples(other)[0]  # type: ignore[arg-type]
        low, high = signed_rank(d + margin, "greater"), signed_rank(d - margin, "less")
    else:
        raise ValueError(f"tost: unknown kind {kind!r}")
    worse = low if low.p_value >= high.p_value else high
    return TestResult(worse.statistic, worse.p_value, f"TOST of two one-sided {low.method}")


def cliffs_delta(x: Array, y: Array, axis: int = -1) -> Array:
    """Cliff's delta P(X > Y) - P(X < Y) over all pairs; vectorised over leading axes."""
    xa, ya = np.moveaxis(np.asarray(x), axis, -1), np.moveaxis(np.asarray(y), axis, -1)
    return np.sign(xa[..., :, None] - ya[..., None, :]).mean(axis=(-2, -1))


def bootstrap_ci(samples: Sequence[Array], statistic: Callable[..., Array], *, paired: bool,
                 rng: np.random.Generator, level: float = 0.95) -> tuple[float, float]:
    """Percentile-bootstrap interval (samples resampled independently unless ``paired``);
    (NaN, NaN), reported as unavailable, when a sample has fewer than 2 values (resampling one
    value gives no interval)."""
    if any(np.asarray(s).size < 2 for s in samples):
        return math.nan, math.nan
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # degenerate (constant) resamples warn; the CI is exact
        result = scipy.stats.bootstrap(tuple(samples), statistic, n_resamples=BOOTSTRAP_RESAMPLES,
                               paired=paired, vectorized=True, method="percentile",
                               confidence_level=level, rng=rng)
    ci = result.confidence_interval
    return float(ci.low), float(ci.high)


def min_p_mann_whitney(n1: int, n2: int) -> float:
    """Smallest two-sided exact Mann-Whitney p with n1 and n2 runs (complete separation)."""
    return min(1.0, 2.0 / math.comb(n1 + n2, n1))


def min_p_sign(n: int) -> float:
    """Smallest two-sided exact sign (or signed-rank) p with n non-tied values."""
    return 1.0 if n < 1 else min(1.0, 2.0 / 2.0**n)


def _samples_with_u(u: int, n1: int, n2: int) -> tuple[Array, Array]:
    """Tie-free samples whose U (pairs with x > y) is exactly u."""
    beats, left = [], u
    for _ in range(n1):
        beats.append(min(n2, left))
        left -= beats[-1]
    return np.asarray(beats, dtype=float) - 0.5, np.arange(n2, dtype=float)


def smallest_detectable_delta(n1: int, n2: int, level: float) -> float | None:
    """Smallest |Cliff's delta| whose two-sided exact Mann-Whitney p is <= ``level``
    (None when even complete separation cannot reach it)."""
    total = n1 * n2
    for u in range(math.ceil(total / 2), total + 1):
        x, y = _samples_with_u(u, n1, n2)
        if scipy.stats.mannwhitneyu(x, y, method="exact").pvalue <= level:
            return 2.0 * u / total - 1.0
    return None


def smallest_detectable_sign(n: int, level: float) -> int | None:
    """Fewest of n values on one side of the constant for a two-sided sign-test p <= level."""
    for k in range(math.ceil(n / 2), n + 1):
        if scipy.stats.binomtest(k, n, 0.5).pvalue <= level:
            return k
    return None


def _friedman_statistic(*samples: Array, axis: int = -1) -> Array:
    return np.asarray(scipy.stats.friedmanchisquare(*samples, axis=axis).statistic)


def friedman(groups: Sequence[Sequence[float] | Array], *key: str) -> TestResult:
    """Friedman test of k >= 3 groups blocked by position (group j's i-th value and group l's
    i-th value share block i, e.g. a seed): permutation p (values permuted within each block,
    generator fixed by ``key``), since the chi-square approximation is poor for few blocks."""
    samples = _samples(*groups)
    if len(samples) < 3 or len({s.size for s in samples}) != 1:
        raise ValueError("friedman: need at least three groups of equal length")
    stacked = np.vstack(samples)
    if np.all(stacked == stacked[:1]):
        return TestResult(0.0, 1.0, "Friedman, blocked by seed (every block constant)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # blocks that are constant make the statistic nan
        result = scipy.stats.permutation_test(tuple(samples), _friedman_statistic,
                                      permutation_type="samples", vectorized=True,
                                      n_resamples=PERMUTATION_RESAMPLES // 10,
                                      alternative="greater", rng=keyed_rng("friedman", *key))
    p = float(result.pvalue)
    return TestResult(float(result.statistic), p if math.isfinite(p) else 1.0,
                      f"Friedman, blocked by seed (permutation, {PERMUTATION_RESAMPLES // 10} "
                      "resamples)")
