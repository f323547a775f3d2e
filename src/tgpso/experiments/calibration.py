"""Calibration by simulation: sinkage thresholds from the reference terrains, and a survey of
the search box that the reward's normalisation constants are set from (SPEC sections 4-5).

The survey is a scrambled Latin-hypercube sample of (L, H, f); for each reference terrain it
reports percentiles of the raw metrics the constants normalise, so a frozen constant can be
checked against (and re-derived from) measurement at any time.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from tgpso.gait.params import FIXED_GAIT, GaitParams
from tgpso.gait.sampling import sample_gaits
from tgpso.ground import resolve_terrain
from tgpso.tasks import Evaluation, Evaluator, EvaluatorSettings
from tgpso.terrain.classify import TerrainClass, Thresholds, classify
from tgpso.terrain.thresholds import thresholds_from_reference

REFERENCE_TERRAINS: tuple[str, ...] = tuple(c.value for c in TerrainClass)
"""The presets that define the classes: each class's reference preset bears its name."""
WALKING_SPEED_MPS = 0.1
"""Gaits slower than this do not count as walking for the COT percentiles (SPEC section 5)."""
PERCENTILES = (1, 5, 10, 25, 50, 75, 90, 95, 99)


def reference_sinkage_m(
    settings: EvaluatorSettings | None = None,
    gaits: Sequence[GaitParams] = (FIXED_GAIT,),
    terrains: Sequence[str] = REFERENCE_TERRAINS,
    nthread: int = 2,
) -> dict[str, float]:
    """Median over ``gaits`` of the mean stance sinkage (m) on each reference terrain, keyed
    by the class each stands for (``terrains``: one terrain per class, rock to clay)."""
    out: dict[str, float] = {}
    for cls, name in zip(TerrainClass, terrains, strict=True):
        ground = resolve_terrain(name)
        if ground.terrain_class not in (None, cls):
            raise ValueError(f"calibrate: {name} stands for {ground.terrain_class}, not {cls}")
        with Evaluator(ground, settings, nthread=nthread) as ev:
            values = [r.metrics.sinkage_m for r in ev.evaluate(gaits) if r.metrics is not None]
        if not values:
            raise ValueError(f"calibrate: every reference evaluation failed on {name}")
        out[cls] = float(np.median(values))
    return out


def calibrate_thresholds(
    settings: EvaluatorSettings | None = None,
    gaits: Sequence[GaitParams] = (FIXED_GAIT,),
    nthread: int = 2,
    references: Sequence[str] = REFERENCE_TERRAINS,
) -> tuple[Thresholds, dict[str, float]]:
    """Thresholds at the geometric means of the measured reference sinkages."""
    refs = reference_sinkage_m(settings, gaits, references, nthread=nthread)
    label = ", ".join(f"{k} ({n}) {v * 1e3:.4f} mm"
                      for (k, v), n in zip(refs.items(), references, strict=True))
    gait_text = "fixed gait" if tuple(gaits) == (FIXED_GAIT,) else f"{len(gaits)} gaits"
    return thresholds_from_reference(refs, source=f"tgpso calibrate ({gait_text}): {label}"), refs


def survey_box(
    n_gaits: int,
    seed: int = 0,
    settings: EvaluatorSettings | None = None,
    terrains: Sequence[str] = REFERENCE_TERRAINS,
    nthread: int = 2,
) -> dict[str, list[Evaluation]]:
    """Evaluate one Latin-hypercube sample of the box on each terrain (same gaits on all)."""
    gaits = sample_gaits(n_gaits, seed)
    settings = settings or EvaluatorSettings()
    # the survey scores with the simulated terrain's weights; the raw metrics do not depend on it
    settings = replace(settings, weights_from="true")
    out = {}
    for name in terrains:
        with Evaluator(resolve_terrain(name), settings, nthread=nthread) as ev:
            out[name] = ev.evaluate(gaits)
    return out


def _percentiles(values: np.ndarray) -> dict[str, float]:
    values = values[np.isfinite(values)]
    if values.size == 0:
        return {}
    return {f"p{p}": float(np.percentile(values, p)) for p in PERCENTILES}


def suggested_constants(summary: Mapping[str, Any]) -> dict[str, float]:
    """Normalisation constants read off a survey (pooled over its terrains by the median):
    sigma_max at the p95 of walking gaits' sigma_z (the sigma term then spans about
    exp(-1.2)..exp(-0.05)), COT_min at the p1 and COT_max at the p90 of walking gaits' COT."""
    def pooled(key: str, sub: str) -> float:
        return float(np.median([v[key][sub] for v in summary.values() if v[key]]))

    return {
        "sigma_max_m": pooled("com_z_std_walking_m", "p95"),
        "cot_min": pooled("cot_walking", "p1"),
        "cot_max": pooled("cot_walking", "p90"),
    }


def classification_accuracy(
    survey: Mapping[str, Sequence[Evaluation]], thresholds: Thresholds
) -> dict[str, float]:
    """Fraction of each terrain's surveyed gaits whose sinkage classifies as its class."""
    out = {}
    for name, results in survey.items():
        ok = [r for r in results if r.metrics is not None]
        truth = resolve_terrain(name).terrain_class
        hits = [classify(r.metrics.sinkage_m, thresholds) == truth for r in ok]  # type: ignore[union-attr]
        out[name] = float(np.mean(hits)) if hits else float("nan")
    return out


def summarise_survey(survey: Mapping[str, Sequence[Evaluation]]) -> dict[str, Any]:
    """Percentiles of the normalised metrics and of the reward terms, per terrain."""
    summary: dict[str, Any] = {}
    for name, results in survey.items():
        ok = [r for r in results if r.metrics is not None]
        col = {k: np.array([getattr(r.metrics, k) for r in ok]) for k in (
            "speed_mps", "com_z_std_m", "cot", "support_margin", "force_balance_cv",
            "sinkage_m")}
        walking = col["speed_mps"] > WALKING_SPEED_MPS
        terms = {k: np.array([getattr(r.reward, k) for r in ok]) for k in (
            "speed_score", "stability_score", "stability_sigma_term", "efficiency_score",
            "reward")}
        summary[name] = {
            "n": len(results),
            "failed": len(results) - len(ok),
            "walking": int(walking.sum()),
            "violations": int(sum(bool(r.reward.violations) for r in ok)),
            "metrics": {k: _percentiles(v) for k, v in col.items()},
            "cot_walking": _percentiles(col["cot"][walking]),
            "com_z_std_walking_m": _percentiles(col["com_z_std_m"][walking]),
            "terms_walking": {k: _percentiles(v[walking]) for k, v in terms.items()},
        }
    return summary
