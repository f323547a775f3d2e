"""Sentences saying where our results agree with the paper and where not, computed from the numbers.

Every function takes the rows of the tables (as written to CSV) and returns Markdown sentences;
nothing here is a canned conclusion: change the numbers and the words change.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from tgpso.analysis.load import GAIT_COLUMNS, Comparison
from tgpso.analysis.paper import (
    PAPER_BEST_INDICATOR,
    PAPER_CONVERGENCE,
    PAPER_TABLE2,
    PAPER_TABLE3,
    display_name,
    leading_indicator,
)
from tgpso.analysis.statistics import inference as inf

__all__ = [
    "PAPER_TIE",
    "convergence_findings",
    "gait_findings",
    "indicator_findings",
    "leaders",
    "level_findings",
    "names",
    "number",
]

Row = Mapping[str, object]

PAPER_TIE = 5e-3
"""The paper prints rewards to two decimals: equal printed values are its ties."""
_GAIT_NAMES = {"step_length_m": ("L", "m"), "step_height_m": ("H", "m"),
               "step_frequency_hz": ("f", "Hz")}


def names(algorithms: Sequence[str]) -> str:
    """'A', 'A and B', 'A, B and C' of the display names."""
    shown = [display_name(a) for a in algorithms]
    return shown[0] if len(shown) == 1 else ", ".join(shown[:-1]) + " and " + shown[-1]


def number(row: Row, key: str) -> float:
    """A row's numeric field as float (NaN when absent or not a number)."""
    value = row.get(key)
    return float(value) if isinstance(value, (int, float)) else float("nan")


def leaders(scores: Mapping[str, float], tol: float, higher: bool = True) -> list[str]:
    """The keys within ``tol`` of the best score."""
    sign = 1.0 if higher else -1.0
    top = max(sign * v for v in scores.values())
    return [a for a, v in scores.items() if sign * v >= top - tol]


def _order(values: Mapping[str, float]) -> str:
    return " > ".join(sorted(values, key=lambda t: -values[t]))


def _terrain_test(groups: Sequence[np.ndarray], key: str) -> inf.TestResult:
    """Do the groups (one per terrain, each in seed order) differ?  Blocked by seed, since a
    seed gives the reference the same start and random stream on every terrain."""
    if len(groups) == 2:
        return inf.signed_rank(groups[0] - groups[1])
    return inf.friedman(groups, "gait", key)


def gait_findings(comparison: Comparison, table3: Sequence[Row], reference: str = "tgpso",
                  alpha: float = 0.05) -> list[str]:
    """Do the reference's optimum gaits differ between terrains?  Friedman test blocked by seed
    (paired signed-rank for two terrains), Holm over L, H and f."""
    terrains = comparison.terrains
    if reference not in comparison.algorithms or len(terrains) < 2:
        return []
    paper_terrains = [t for t in terrains if (t, reference) in PAPER_TABLE3]
    medians = {key: {str(r["terrain"]): number(r, key) for r in table3
                     if r["algorithm"] == reference} for key in GAIT_COLUMNS}
    tests: dict[str, inf.TestResult] = {}
    if len(comparison.seeds) >= 2:
        for key in GAIT_COLUMNS:
            groups = [np.asarray([r.best_value(key) for r in comparison.group(t, reference)])
                      for t in terrains]
            tests[key] = _terrain_test(groups, key)
    adjusted = dict(zip(tests, inf.holm([t.p_value for t in tests.values()]), strict=True))
    out = []
    for key in GAIT_COLUMNS:
        symbol, unit = _GAIT_NAMES[key]
        values = ", ".join(f"{t} {medians[key][t]:.3g} {unit}" for t in terrains)
        if key not in tests:
            text = (f"{display_name(reference)}'s optimum {symbol} per terrain ({values}); "
                    "one seed allows no test of a difference")
        else:
            p = float(adjusted[key])
            text = (f"{display_name(reference)}'s optimum {symbol} "
                    + ("differs" if p < alpha else "does not differ significantly")
                    + f" between terrains ({tests[key].method}, p = {tests[key].p_value:.3g}, "
                    f"Holm over L, H and f: {p:.3g}; median runs: {values})")
        if len(paper_terrains) >= 2:
            paper = {t: getattr(PAPER_TABLE3[(t, reference)], key) for t in paper_terrains}
            ours = {t: medians[key][t] for t in paper_terrains}
            same = _order(ours) == _order(paper)
            text += (f". Ordering of {symbol} (point estimates, the kind of claim the paper "
                     f"makes): ours {_order(ours)}, the paper's {_order(paper)} "
                     f"({'same' if same else 'different'})")
        out.append(text + ".")
    return out


def level_findings(table3: Sequence[Row], table2: Sequence[Row],
                   reference: str = "tgpso") -> list[str]:
    """How our reward levels and the reference's optimum metrics compare with the paper's."""
    out = []
    paired = [r for r in table3 if isinstance(r.get("paper_reward"), float)]
    if paired:
        diffs = np.asarray([number(r, "reward_minus_paper") for r in paired])
        low, high = paired[int(np.argmin(diffs))], paired[int(np.argmax(diffs))]
        word = "higher" if diffs.mean() > 0 else "lower"
        out.append(f"Our median rewards are on average {abs(diffs.mean()):.3f} {word} than the "
                   f"paper's over {len(paired)} cells (from {diffs.min():+.3f} for "
                   f"{display_name(str(low['algorithm']))} on {low['terrain']} to "
                   f"{diffs.max():+.3f} for {display_name(str(high['algorithm']))} on "
                   f"{high['terrain']}). Nothing here tests why: the paper gives no "
                   "normalisation constants, and no run with other constants was made, so no "
                   "cause is claimed.")
    for terrain in dict.fromkeys(str(r["terrain"]) for r in table3):
        cells = {str(r["algorithm"]): r for r in table3 if r["terrain"] == terrain}
        if reference not in cells or "fixed" not in cells:
            continue
        ours = number(cells[reference], "reward") / number(cells["fixed"], "reward") - 1.0
        text = (f"On {terrain}, {display_name(reference)} improves on the fixed gait by "
                f"{100 * ours:.1f}%")
        if (terrain, reference) in PAPER_TABLE3 and (terrain, "fixed") in PAPER_TABLE3:
            paper = (PAPER_TABLE3[(terrain, reference)].reward
                     / PAPER_TABLE3[(terrain, "fixed")].reward - 1.0)
            text += f" (paper: {100 * paper:.1f}%)"
        out.append(text + ".")
    for row in table2:
        terrain = str(row["terrain"])
        if terrain not in PAPER_TABLE2:
            continue
        parts = [f"{label} {number(row, key) * scale:.3g} vs "
                 f"{number(row, 'paper_' + key) * scale:.3g}"
                 f" ({number(row, key) / number(row, 'paper_' + key):.2g}x)"
                 for key, label, scale in (("speed_mps", "speed (m/s)", 1.0),
                                           ("com_z_std_m", "COM std (mm)", 1e3),
                                           ("cot", "COT", 1.0))]
        out.append(f"{display_name(reference)}'s optimum on {terrain}, ours vs the paper's: "
                   + "; ".join(parts) + ".")
    return out


def indicator_findings(comparison: Comparison) -> list[str]:
    """Per terrain: which method's best has the best median leading indicator, vs the paper."""
    out = []
    for terrain in comparison.terrains:
        indicator = leading_indicator(terrain)
        medians = {}
        for algorithm in comparison.algorithms:
            values = np.asarray([r.best_value(indicator.key)
                                 for r in comparison.group(terrain, algorithm)])
            if np.isfinite(values).any():
                medians[algorithm] = float(np.median(values[np.isfinite(values)]))
        if not medians:
            continue
        lead = leaders(medians, 0.0, indicator.higher_is_better)
        text = (f"On {terrain} the best median {indicator.label} is "
                f"{names(lead)}'s ({medians[lead[0]]:.3g})")
        paper = [a for a in PAPER_BEST_INDICATOR.get(terrain, ()) if a in medians]
        if paper:
            agrees = any(a in paper for a in lead)
            text += (f"; of the methods run, the paper names {names(paper)} best: "
                     + ("agrees" if agrees else "differs"))
        out.append(text + ".")
    return out


def _iteration_claim(span: tuple[int, int]) -> str:
    return str(span[0]) if span[0] == span[1] else f"{span[0]}-{span[1]}"


def convergence_findings(convergence: Sequence[Row], reference: str = "tgpso",
                         baseline: str = "pso") -> list[str]:
    """Convergence speed (to within 1% of the final best) against the paper's claims."""
    out = []
    for terrain in dict.fromkeys(str(r["terrain"]) for r in convergence):
        cells = {str(r["algorithm"]): r for r in convergence if r["terrain"] == terrain}
        if reference not in cells:
            continue
        ref = cells[reference]
        text = (f"On {terrain}, {display_name(reference)} gets within 1% of its final best "
                f"after a median of {number(ref, 'evals_to_1pct_median'):.0f} evaluations "
                f"(iteration {number(ref, 'iterations_to_1pct_median'):.0f})")
        if baseline in cells:
            base = cells[baseline]
            text += (f", {display_name(baseline)} after {number(base, 'evals_to_1pct_median'):.0f}"
                     f" (iteration {number(base, 'iterations_to_1pct_median'):.0f})")
        claims = PAPER_CONVERGENCE.get(terrain, {})
        if reference in claims:
            text += (f". The paper has {display_name(reference)} stable by iteration "
                     f"{_iteration_claim(claims[reference])}")
            if baseline in claims and baseline in cells:
                paper_faster = claims[reference][1] < claims[baseline][0]
                ours_faster = (number(ref, "evals_to_1pct_median")
                               < number(cells[baseline], "evals_to_1pct_median"))
                text += (f" and {display_name(baseline)} by {_iteration_claim(claims[baseline])}"
                         f" ({display_name(reference)} "
                         + ("faster" if paper_faster else "not faster") + "): "
                         + ("agrees" if paper_faster == ours_faster else "differs"))
        finals = {a: number(r, "final_best_fitness_median") for a, r in cells.items()}
        lowest = leaders(finals, 0.0, higher=False)
        text += (f". Lowest median final fitness: {names(lowest)} ({finals[lowest[0]]:.4f})")
        paper_final = {a: number(r, "paper_final_fitness") for a, r in cells.items()
                       if isinstance(r.get("paper_final_fitness"), float)}
        if paper_final:
            p_lowest = leaders(paper_final, 0.0, higher=False)
            text += (f"; the paper's lowest is {names(p_lowest)} ({paper_final[p_lowest[0]]:.3f})"
                     + (": agrees" if set(p_lowest) & set(lowest) else ": differs"))
        out.append(text + ".")
    return out
