"""Sentences saying where our results agree with the paper and where not, computed from the numbers.

Every function takes the rows of the tables (as written to CSV) and returns Markdown sentences;
nothing here is a canned conclusion: change the numbers and the words change.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from scipy import stats as sps

from tgpso.analysis.load import GAIT_COLUMNS, Comparison
from tgpso.analysis.paper import (
    PAPER_BEST_INDICATOR,
    PAPER_CONVERGENCE,
    PAPER_TABLE2,
    PAPER_TABLE3,
    display_name,
    leading_indicator,
)
from tgpso.analysis.stats import min_attainable_p

__all__ = [
    "TIE_TOL",
    "convergence_findings",
    "gait_findings",
    "indicator_findings",
    "level_findings",
    "ranking_findings",
    "seeds_needed",
    "significance_findings",
]

Row = Mapping[str, object]

TIE_TOL = 5e-4
"""Rewards closer than this (equal at three decimals) count as tied in our ranking."""
_PAPER_TIE = 5e-3
"""The paper prints rewards to two decimals: equal printed values are ties."""
_GAIT_NAMES = {"step_length_m": ("L", "m"), "step_height_m": ("H", "m"),
               "step_frequency_hz": ("f", "Hz")}


def _names(algorithms: Sequence[str]) -> str:
    names = [display_name(a) for a in algorithms]
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def _f(row: Row, key: str) -> float:
    value = row.get(key)
    return float(value) if isinstance(value, (int, float)) else float("nan")


def _plural(count: int, noun: str) -> str:
    return f"{count} {noun}" if count == 1 else f"{count} {noun}s"


def _leaders(scores: Mapping[str, float], tol: float, higher: bool = True) -> list[str]:
    sign = 1.0 if higher else -1.0
    top = max(sign * v for v in scores.values())
    return [a for a, v in scores.items() if sign * v >= top - tol]


def _rank_text(scores: Mapping[str, float], reference: str) -> str:
    lead = _leaders(scores, TIE_TOL)
    if reference not in lead:
        rank = 1 + sum(v > scores[reference] + TIE_TOL for v in scores.values())
        return (f"ranks {rank} of {len(scores)}; the highest is {_names(lead)}'s "
                f"({scores[lead[0]]:.3f})")
    ties = [a for a in lead if a != reference]
    return (f"is the highest of {len(scores)} methods"
            + (f" (tied with {_names(ties)})" if ties else ""))


def _paper_rank_text(paper: Mapping[str, float], reference: str, ours_top: bool) -> str:
    lead = _leaders(paper, _PAPER_TIE)
    paper_top = reference in lead
    ties = [a for a in lead if a != reference] if paper_top else []
    return (f"The paper has {display_name(reference)} {'highest' if paper_top else 'not highest'}"
            f" ({paper[reference]:.2f}" + (f", tied with {_names(ties)}" if ties else "")
            + "): " + ("agrees" if paper_top == ours_top else "differs"))


def ranking_findings(table3: Sequence[Row], reference: str = "tgpso") -> list[str]:
    """Per terrain: is the reference's median best reward the highest, here and in the paper?"""
    out = []
    for terrain in dict.fromkeys(str(r["terrain"]) for r in table3):
        ours = {str(r["algorithm"]): _f(r, "reward") for r in table3 if r["terrain"] == terrain}
        if reference not in ours:
            continue
        text = (f"**{terrain}**: {display_name(reference)}'s median best reward "
                f"({ours[reference]:.3f}) {_rank_text(ours, reference)}")
        paper = {a: PAPER_TABLE3[(terrain, a)].reward for a in ours
                 if (terrain, a) in PAPER_TABLE3}
        if reference in paper and len(paper) > 1:
            ours_top = reference in _leaders(ours, TIE_TOL)
            text += ". " + _paper_rank_text(paper, reference, ours_top)
        out.append(text + ".")
    return out


def seeds_needed(m: int, alpha: float = 0.05) -> int:
    """Fewest seeds for which m Holm-adjusted Wilcoxon comparisons can reach p < alpha."""
    n = 1
    while m * min_attainable_p(n) >= alpha:
        n += 1
    return n


def significance_findings(stats: Sequence[Row], alpha: float = 0.05) -> list[str]:
    """Per terrain: which comparisons are significant after Holm, and whether n could allow it."""
    out = []
    for terrain in dict.fromkeys(str(r["terrain"]) for r in stats):
        rows = [r for r in stats if r["terrain"] == terrain]
        ref = display_name(str(rows[0]["reference"]))
        parts = []
        for word in ("better", "worse", "no significant difference"):
            group = [r for r in rows if r["verdict"] == word]
            if not group:
                continue
            others = _names([str(r["other"]) for r in group])
            p_text = ", ".join(f"{_f(r, 'p_holm'):.3g}" for r in group)
            label = (f"significantly {word} than {others}" if word != "no significant difference"
                     else f"not significantly different from {others}")
            parts.append(f"{label} (Holm-adjusted p = {p_text})")
        text = f"**{terrain}**: {ref} is " + "; ".join(parts) + f" at alpha = {alpha:g}."
        n = int(max(_f(r, "n") for r in rows))
        m = len(rows)
        if m * min_attainable_p(n) >= alpha:
            text += (f" With {_plural(n, 'seed')} and {_plural(m, 'comparison')} no difference "
                     "can be significant "
                     f"(smallest attainable adjusted p = {min(1.0, m * min_attainable_p(n)):.3g})"
                     f"; at least {seeds_needed(m, alpha)} seeds are needed.")
        out.append(text)
    return out


def _kruskal(groups: Sequence[np.ndarray]) -> float:
    values = np.concatenate(groups)
    if len(groups) < 2 or np.ptp(values) == 0:
        return 1.0
    return float(sps.kruskal(*groups).pvalue)


def _order(values: Mapping[str, float]) -> str:
    return " > ".join(sorted(values, key=lambda t: -values[t]))


def gait_findings(comparison: Comparison, table3: Sequence[Row], reference: str = "tgpso",
                  alpha: float = 0.05) -> list[str]:
    """Do the reference's optimum gaits differ between terrains (Kruskal-Wallis over seeds)?"""
    terrains = comparison.terrains
    if reference not in comparison.algorithms or len(terrains) < 2:
        return []
    out = []
    paper_terrains = [t for t in terrains if (t, reference) in PAPER_TABLE3]
    for key in GAIT_COLUMNS:
        symbol, unit = _GAIT_NAMES[key]
        groups = [np.asarray([r.best_value(key) for r in comparison.group(t, reference)])
                  for t in terrains]
        medians = {str(r["terrain"]): _f(r, key) for r in table3 if r["algorithm"] == reference}
        values = ", ".join(f"{t} {medians[t]:.3g} {unit}" for t in terrains)
        if len(comparison.seeds) < 2:
            text = (f"{display_name(reference)}'s optimum {symbol} per terrain ({values}); "
                    "one seed allows no test of a difference")
        else:
            p = _kruskal(groups)
            text = (f"{display_name(reference)}'s optimum {symbol} "
                    + ("differs" if p < alpha else "does not differ significantly")
                    + f" between terrains (Kruskal-Wallis over seeds, p = {p:.3g}; median "
                    f"runs: {values})")
        if len(paper_terrains) >= 2:
            paper = {t: getattr(PAPER_TABLE3[(t, reference)], key) for t in paper_terrains}
            ours = {t: medians[t] for t in paper_terrains}
            same = _order(ours) == _order(paper)
            text += (f". Ordering of {symbol}: ours {_order(ours)}, the paper's {_order(paper)} "
                     f"({'same' if same else 'different'})")
        out.append(text + ".")
    return out


def level_findings(table3: Sequence[Row], table2: Sequence[Row],
                   reference: str = "tgpso") -> list[str]:
    """How our reward levels and the reference's optimum metrics compare with the paper's."""
    out = []
    paired = [r for r in table3 if isinstance(r.get("paper_reward"), float)]
    if paired:
        diffs = np.asarray([_f(r, "reward_minus_paper") for r in paired])
        low, high = paired[int(np.argmin(diffs))], paired[int(np.argmax(diffs))]
        word = "higher" if diffs.mean() > 0 else "lower"
        out.append(f"Our median rewards are on average {abs(diffs.mean()):.3f} {word} than the "
                   f"paper's over {len(paired)} cells (from {diffs.min():+.3f} for "
                   f"{display_name(str(low['algorithm']))} on {low['terrain']} to "
                   f"{diffs.max():+.3f} for {display_name(str(high['algorithm']))} on "
                   f"{high['terrain']}).")
    for terrain in dict.fromkeys(str(r["terrain"]) for r in table3):
        cells = {str(r["algorithm"]): r for r in table3 if r["terrain"] == terrain}
        if reference not in cells or "fixed" not in cells:
            continue
        ours = _f(cells[reference], "reward") / _f(cells["fixed"], "reward") - 1.0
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
        parts = [f"{label} {_f(row, key) * scale:.3g} vs {_f(row, 'paper_' + key) * scale:.3g}"
                 f" ({_f(row, key) / _f(row, 'paper_' + key):.2g}x)"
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
        lead = _leaders(medians, 0.0, indicator.higher_is_better)
        text = (f"On {terrain} the best median {indicator.label} is "
                f"{_names(lead)}'s ({medians[lead[0]]:.3g})")
        paper = [a for a in PAPER_BEST_INDICATOR.get(terrain, ()) if a in medians]
        if paper:
            agrees = any(a in paper for a in lead)
            text += (f"; of the methods run, the paper names {_names(paper)} best: "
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
                f"after a median of {_f(ref, 'evals_to_1pct_median'):.0f} evaluations "
                f"(iteration {_f(ref, 'iterations_to_1pct_median'):.0f})")
        if baseline in cells:
            base = cells[baseline]
            text += (f", {display_name(baseline)} after {_f(base, 'evals_to_1pct_median'):.0f}"
                     f" (iteration {_f(base, 'iterations_to_1pct_median'):.0f})")
        claims = PAPER_CONVERGENCE.get(terrain, {})
        if reference in claims:
            text += (f". The paper has {display_name(reference)} stable by iteration "
                     f"{_iteration_claim(claims[reference])}")
            if baseline in claims and baseline in cells:
                paper_faster = claims[reference][1] < claims[baseline][0]
                ours_faster = (_f(ref, "evals_to_1pct_median")
                               < _f(cells[baseline], "evals_to_1pct_median"))
                text += (f" and {display_name(baseline)} by {_iteration_claim(claims[baseline])}"
                         f" ({display_name(reference)} "
                         + ("faster" if paper_faster else "not faster") + "): "
                         + ("agrees" if paper_faster == ours_faster else "differs"))
        finals = {a: _f(r, "final_best_fitness_median") for a, r in cells.items()}
        lowest = _leaders(finals, 0.0, higher=False)
        text += (f". Lowest median final fitness: {_names(lowest)} ({finals[lowest[0]]:.4f})")
        paper_final = {a: _f(r, "paper_final_fitness") for a, r in cells.items()
                       if isinstance(r.get("paper_final_fitness"), float)}
        if paper_final:
            p_lowest = _leaders(paper_final, 0.0, higher=False)
            text += (f"; the paper's lowest is {_names(p_lowest)} ({paper_final[p_lowest[0]]:.3f})"
                     + (": agrees" if set(p_lowest) & set(lowest) else ": differs"))
        out.append(text + ".")
    return out
