"""How much a soil result moves with the soil and robot parameters nobody measured: the pure
part of ``tgpso sensitivity`` (the plausible ranges, the variants, the band, the tables).

Three parameters are chosen, not measured (``tgpso.ground.presets``, ``tgpso.robot``):

- ``K``   Janosi's shear deformation modulus ``BekkerWong.shear_modulus_m``;
- ``k_u`` the unloading-reloading slope ``BekkerWong.unloading_pa_per_m``;
- ``pad`` the foot pad radius the soil presses on, ``RobotGeometry.leg.pad_radius_m``.

Each is set, one at a time, to the low and the high end of its plausible range
(``plausible_range``; the rules and where each comes from are ``SHEAR_MODULUS_RULES``,
``UNLOADING_RULE`` and ``PAD_RULE`` below), everything else nominal (``make_variants``:
``dataclasses.replace`` on the soil or the robot).  ``sensitivity_run`` evaluates the nominal
gait under each variant and re-optimises it there; ``band`` is the min-max of the re-optimised
reward over the variants, beside the nominal's.  Nothing here simulates.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import Any

from tgpso.ground import BekkerWong, GroundModel
from tgpso.robot import RobotGeometry

__all__ = [
    "FIELDS",
    "NOMINAL",
    "PAD_RULE",
    "PARAMETERS",
    "SHEAR_MODULUS_FALLBACK",
    "SHEAR_MODULUS_RULES",
    "SOIL_TYPES",
    "UNLOADING_RULE",
    "ParameterRange",
    "RangeRule",
    "Variant",
    "band",
    "make_variants",
    "markdown_table",
    "parse_parameters",
    "plausible_range",
    "plausible_ranges",
    "soil_of",
    "text_table",
]

PARAMETERS = ("K", "k_u", "pad")
"""The uncertain parameters, in the order they are reported."""
NOMINAL = "nominal"
"""The parameter name of the unchanged configuration."""
FIELDS: Mapping[str, str] = MappingProxyType({
    "K": "shear_modulus_m", "k_u": "unloading_pa_per_m", "pad": "pad_radius_m"})
"""Each parameter's field: on the ``BekkerWong`` soil (K, k_u) or on ``RobotGeometry.leg``."""
_UNITS: Mapping[str, str] = MappingProxyType({"K": "m", "k_u": "Pa/m", "pad": "m"})


@dataclass(frozen=True)
class RangeRule:
    """How a parameter's plausible range is found: given ``bounds`` (low, high) in the
    parameter's unit, or the nominal divided and multiplied by ``factor``, or the nominal
    times 1 -+ ``fraction``.  Exactly one of the three."""

    source: str
    """Where the range comes from, and what of it was verified."""
    bounds: tuple[float, float] | None = None
    factor: float | None = None
    fraction: float | None = None

    def __post_init__(self) -> None:
        given = [x is not None for x in (self.bounds, self.factor, self.fraction)]
        if sum(given) != 1:
            raise ValueError("range rule: give exactly one of bounds, factor, fraction")
        if self.bounds is not None and not 0 < self.bounds[0] < self.bounds[1]:
            raise ValueError(f"range rule: need 0 < low < high, got {self.bounds}")
        if self.factor is not None and not self.factor > 1:
            raise ValueError(f"range rule: factor must exceed 1, got {self.factor}")
        if self.fraction is not None and not 0 < self.fraction < 1:
            raise ValueError(f"range rule: fraction must lie in (0, 1), got {self.fraction}")

    def range_for(self, nominal: float) -> tuple[float, float]:
        """(low, high) for a parameter whose nominal value is ``nominal`` (> 0)."""
        if self.bounds is not None:
            return self.bounds
        if self.factor is not None:
            return nominal / self.factor, nominal * self.factor
        assert self.fraction is not None
        return nominal * (1.0 - self.fraction), nominal * (1.0 + self.fraction)

    def describe(self) -> str:
        if self.bounds is not None:
            return f"{self.bounds[0]:g}-{self.bounds[1]:g}"
        if self.factor is not None:
            return f"nominal x/ {self.factor:g}"
        return f"nominal +- {100 * (self.fraction or 0):g} %"


# ---- the ranges and where they come from -------------------------------------------------------
# Janosi's K.  Verified only through secondary sources: two public documents quoting Wong,
# *Theory of Ground Vehicles* (3rd ed. 2001, sec. 2.4.3; 4th ed. 2008, ch. 2; one via Altair's
# summary of Wong), agree on K about 1 cm for firm sandy terrain, 2.5 cm for loose sand and
# 0.6 cm for clay at maximum compaction; Wong's book itself was not read.  Public SCM code
# (Project Chrono's soft/mid/hard soils, a public transcription of Wong's terrain table) uses
# 1-2 cm for sands and sandy loams, there chosen, not measured.  So: a sand spans firm to loose
# sand, 1-2.5 cm; a sandy loam is given the sand range (chosen: the quoted passage names no loam
# value); a clay has one value and no range, so it, and every soil not in SOIL_TYPES (the Mars
# simulant and the lunar soil among them: no range found), is varied by x/ 2 about its nominal.
_WONG_K = ("Wong, Theory of Ground Vehicles (3rd ed. 2001 sec. 2.4.3; 4th ed. 2008 ch. 2), as "
           "quoted by two public secondary sources (the book itself not read): K about 1 cm for "
           "firm sandy terrain, 2.5 cm for loose sand, 0.6 cm for clay at maximum compaction")
SHEAR_MODULUS_RULES: Mapping[str, RangeRule] = MappingProxyType({
    "sand": RangeRule(f"{_WONG_K}; a sand: firm to loose sand", bounds=(0.010, 0.025)),
    "sandy loam": RangeRule(f"{_WONG_K}; a sandy loam: given the sand range (chosen, no loam "
                            "value quoted)", bounds=(0.010, 0.025)),
    "clay": RangeRule(f"{_WONG_K}; a clay: one value, no range, so x/ 2 about the nominal "
                      "(documented factor)", factor=2.0),
})
"""Plausible range of K by soil type."""
SHEAR_MODULUS_FALLBACK = RangeRule(
    "no range of K found for this soil: x/ 2 about the nominal (documented factor)",
    factor=2.0)
"""K of a soil whose type is not in ``SOIL_TYPES``."""
SOIL_TYPES: Mapping[str, str] = MappingProxyType({
    "dry-sand": "sand", "wet-loam": "sandy loam", "clayey-soil": "clay"})
"""Soil type of each soil preset that has one in ``SHEAR_MODULUS_RULES`` (by name: a user
terrain file of the same name is taken to be that soil)."""

# The unloading-reloading slope.  Wong gives it as k_u = k0 + Au z_u (z_u the sinkage where
# unloading begins) with measured k0, Au for sandy loam, clay and other terrains; those values
# were searched for (docs, pages, code) and not found in any public source, so none is used.
# What was found: SCM codes' "elastic stiffness" of 4e7-4e8 Pa/m (Chrono's soft/mid/hard soils,
# chosen there), and one unidentified public fit of k0 + Au z (about 1e8 + 3e9 z Pa/m) for a test
# site's sands: both spans reach about an order of magnitude, about what x/ 5 spans here.  The
# presets' k_u is itself chosen (20 p / z at the reference pad's static sinkage), so: x/ 5.
UNLOADING_RULE = RangeRule(
    "Wong's k_u = k0 + Au z_u values not found in any searchable source: x/ 5 about the "
    "nominal (documented factor; SCM codes' chosen 4e7-4e8 Pa/m span about as much)",
    factor=5.0)
"""Plausible range of the unloading-reloading slope k_u (every soil)."""

# The foot pad: a design choice of this model (tgpso.robot.LegGeometry.pad_radius_m), not a
# soil property; +-25 % is the brief's span of plausible pads for the robot's feet.
PAD_RULE = RangeRule("the pad radius is a design choice (robot.py): +-25 % about it",
                     fraction=0.25)
"""Plausible range of the foot pad radius."""


def soil_of(terrain: GroundModel) -> BekkerWong:
    """``terrain`` as a deformable soil, or ValueError (one line) when it is not one."""
    if not isinstance(terrain, BekkerWong):
        raise ValueError(f"sensitivity: {terrain.name} is not a deformable soil")
    return terrain


def parse_parameters(text: str) -> tuple[str, ...]:
    """'K,pad' -> ('K', 'pad') in the order of ``PARAMETERS`` (ValueError naming a bad one)."""
    names = [p.strip() for p in text.split(",") if p.strip()]
    bad = [p for p in names if p not in PARAMETERS]
    if bad or not names:
        raise ValueError(f"--parameters: expected a comma-separated subset of "
                         f"{','.join(PARAMETERS)}, got {text!r}")
    return tuple(p for p in PARAMETERS if p in names)


@dataclass(frozen=True)
class ParameterRange:
    """One parameter's nominal value and plausible range on one soil and robot."""

    parameter: str
    field: str
    nominal: float
    low: float
    high: float
    rule: RangeRule

    def to_dict(self) -> dict[str, Any]:
        return {"parameter": self.parameter, "field": self.field, "unit": _UNITS[self.parameter],
                "nominal": self.nominal, "low": self.low, "high": self.high,
                "rule": self.rule.describe(), "source": self.rule.source}


def _nominal(parameter: str, soil: BekkerWong, robot: RobotGeometry) -> float:
    if parameter == "pad":
        return float(robot.leg.pad_radius_m)
    return float(getattr(soil, FIELDS[parameter]))


def _rule(parameter: str, soil: BekkerWong) -> RangeRule:
    if parameter == "K":
        kind = SOIL_TYPES.get(soil.name)
        return SHEAR_MODULUS_RULES[kind] if kind is not None else SHEAR_MODULUS_FALLBACK
    return UNLOADING_RULE if parameter == "k_u" else PAD_RULE


def plausible_range(parameter: str, soil: BekkerWong, robot: RobotGeometry) -> ParameterRange:
    """The plausible range of ``parameter`` for this soil and robot."""
    if parameter not in PARAMETERS:
        raise ValueError(f"sensitivity: unknown parameter {parameter!r}")
    rule, nominal = _rule(parameter, soil), _nominal(parameter, soil, robot)
    low, high = rule.range_for(nominal)
    return ParameterRange(parameter, FIELDS[parameter], nominal, float(low), float(high), rule)


def plausible_ranges(soil: BekkerWong, robot: RobotGeometry,
                     parameters: Sequence[str] = PARAMETERS) -> list[ParameterRange]:
    return [plausible_range(p, soil, robot) for p in parameters]


@dataclass(frozen=True)
class Variant:
    """One configuration: the soil and the robot with at most one parameter changed."""

    parameter: str
    """One of ``PARAMETERS``, or ``NOMINAL``."""
    end: str
    """'low' or 'high' (``NOMINAL`` for the nominal)."""
    value: float | None
    """The parameter's value here (None for the nominal)."""
    soil: BekkerWong
    robot: RobotGeometry

    @property
    def label(self) -> str:
        return NOMINAL if self.parameter == NOMINAL else f"{self.parameter} {self.end}"

    @property
    def key(self) -> tuple[BekkerWong, RobotGeometry]:
        """What is simulated: equal keys give equal results (computed once)."""
        return self.soil, self.robot


def _changed(parameter: str, value: float, soil: BekkerWong,
             robot: RobotGeometry) -> tuple[BekkerWong, RobotGeometry]:
    if parameter == "pad":
        return soil, replace(robot, leg=replace(robot.leg, pad_radius_m=value))
    if parameter == "K":
        return replace(soil, shear_modulus_m=value), robot
    return replace(soil, unloading_pa_per_m=value), robot


def make_variants(soil: BekkerWong, robot: RobotGeometry,
                  parameters: Sequence[str] = PARAMETERS) -> list[Variant]:
    """The nominal, then each parameter at the low and the high end of its range."""
    out = [Variant(NOMINAL, NOMINAL, None, soil, robot)]
    for r in plausible_ranges(soil, robot, parameters):
        for end, value in (("low", r.low), ("high", r.high)):
            out.append(Variant(r.parameter, end, value, *_changed(r.parameter, value, soil,
                                                                   robot)))
    return out


# ---- the band ----------------------------------------------------------------------------------
def _span(values: Sequence[float]) -> dict[str, Any] | None:
    finite = [v for v in values if isinstance(v, (int, float)) and math.isfinite(v)]
    if not finite:
        return None
    return {"min": min(finite), "max": max(finite), "spread": max(finite) - min(finite),
            "count": len(finite)}


def _reward(entry: Mapping[str, Any], which: str) -> float:
    """The reward of ``which`` ('nominal_gait' or 'reoptimised') of a variant's result; NaN
    when the variant could not be run."""
    part = entry.get(which)
    if entry.get("error") or not isinstance(part, Mapping):
        return math.nan
    value = part.get("reward")
    return float(value) if isinstance(value, (int, float)) else math.nan


def band(entries: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The band of a sensitivity: min-max over the variants (not the nominal) of the
    re-optimised reward and of the nominal gait's reward, overall and per parameter, beside
    the nominal's two rewards (``nominal``; NaN where the nominal could not be run).
    ``entries``: one result per variant, each with ``parameter``, ``nominal_gait`` and
    ``reoptimised`` (each a record with ``reward``) and ``error`` (None, or why the variant
    could not be run: it is left out of the band and counted)."""
    nominal = [e for e in entries if e["parameter"] == NOMINAL]
    others = [e for e in entries if e["parameter"] != NOMINAL]
    params = [p for p in PARAMETERS if any(e["parameter"] == p for e in others)]

    def spans(group: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
        return {"reoptimised_reward": _span([_reward(e, "reoptimised") for e in group]),
                "nominal_gait_reward": _span([_reward(e, "nominal_gait") for e in group])}

    out: dict[str, Any] = {
        "nominal": {"reoptimised_reward": _reward(nominal[0], "reoptimised"),
                    "nominal_gait_reward": _reward(nominal[0], "nominal_gait")}
        if nominal else None,
        **spans(others),
        "variants": len(others),
        "failed_variants": sum(bool(e.get("error")) for e in others),
        "by_parameter": {p: spans([e for e in others if e["parameter"] == p]) for p in params},
    }
    return out


# ---- tables ------------------------------------------------------------------------------------
def _value(parameter: str, value: float | None) -> str:
    if value is None:
        return "-"
    if parameter == "K":
        return f"{100 * value:.3g} cm"
    if parameter == "pad":
        return f"{value:.3g} m"
    return f"{value:.3g} Pa/m"


def _num(value: Any, digits: int = 4) -> str:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        return "n/a"
    return f"{value:.{digits}f}"


def _gait(gait: Sequence[float] | None) -> str:
    if not gait:
        return "n/a"
    return f"{gait[0]:.4f}, {gait[1]:.4f}, {gait[2]:.3f}"


def _row(e: Mapping[str, Any]) -> list[str]:
    label = NOMINAL if e["parameter"] == NOMINAL else f"{e['parameter']} {e['end']}"
    if e.get("same_as_nominal"):
        label += " (= nominal)"
    value = _value(e["parameter"], e.get("value"))
    if e.get("error"):
        return [label, value, "failed", str(e["error"]), "", "", str(e.get("evaluations", 0))]
    ng, ro = e["nominal_gait"], e["reoptimised"]
    flag = lambda rec: " (failed)" if rec.get("failed") else ""  # noqa: E731
    return [label, value, _num(ng.get("reward")) + flag(ng), _gait(ro.get("gait")),
            _num(ro.get("reward")) + flag(ro), _num(ro.get("cot"), 3),
            str(e.get("evaluations", 0))]


_HEADER = ["variant", "value", "nominal gait reward", "re-optimised gait (L m, H m, f Hz)",
           "reward", "COT", "evaluations"]


def _span_text(span: Mapping[str, Any] | None) -> str:
    if not span:
        return "n/a"
    return f"{span['min']:.4f}-{span['max']:.4f} (spread {span['spread']:.4f})"


def _band_lines(summary: Mapping[str, Any]) -> list[str]:
    b = summary["band"]
    nominal = b["nominal"] or {}
    lines = [f"band over {b['variants']} variants ({b['failed_variants']} failed): re-optimised "
             f"reward {_span_text(b['reoptimised_reward'])} beside the nominal's "
             f"{_num(nominal.get('reoptimised_reward'))}; the nominal gait unchanged "
             f"{_span_text(b['nominal_gait_reward'])} beside "
             f"{_num(nominal.get('nominal_gait_reward'))}"]
    for p, spans in b["by_parameter"].items():
        lines.append(f"  {p}: re-optimised {_span_text(spans['reoptimised_reward'])}, nominal "
                     f"gait {_span_text(spans['nominal_gait_reward'])}")
    return lines


def _header_lines(summary: Mapping[str, Any]) -> list[str]:
    src = summary["gait_source"]
    where = (f"the optimum of {src['landscape']}, reward {_num(src.get('recorded_reward'))} "
             "when it was made" if src.get("landscape") else "given")
    n = summary["budget"]
    return [f"sensitivity of {summary['terrain']} at L, H, f = {_gait(summary['nominal_gait'])} "
            f"({where})",
            f"each variant: the nominal gait, then a bounded Nelder-Mead of at most "
            f"{n} simulation{'' if n == 1 else 's'} from it; {summary['evaluations']} "
            "evaluations"]


def text_table(summary: Mapping[str, Any]) -> str:
    """The plain-text report of a sensitivity summary (``run_sensitivity``'s result)."""
    rows = [_HEADER] + [_row(e) for e in summary["variants"]]
    widths = [max(len(r[i]) for r in rows) for i in range(len(_HEADER))]
    lines = _header_lines(summary)
    lines += [""] + ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
                     for r in rows] + [""]
    lines += _band_lines(summary)
    lines.append("ranges:")
    for r in summary["ranges"]:
        p = r["parameter"]
        lines.append(f"  {p} ({r['field']}): {_value(p, r['low'])} - {_value(p, r['high'])} "
                     f"about {_value(p, r['nominal'])} [{r['rule']}]: {r['source']}")
    lines += [f"note: {n}" for n in summary.get("notes", [])]
    return "\n".join(lines)


def markdown_table(summary: Mapping[str, Any]) -> str:
    """README.md of a sensitivity folder: the command, the table, the band, the ranges."""
    head = _header_lines(summary)
    lines = [f"# Sensitivity of {summary['terrain']} to its unmeasured parameters", "",
             f"{head[0][0].upper()}{head[0][1:]}; {head[1]}.", "",
             "```bash", summary["command"], "```", "",
             "| " + " | ".join(_HEADER) + " |", "|" + "---|" * len(_HEADER)]
    lines += ["| " + " | ".join(c.replace("|", "/") for c in _row(e)) + " |"
              for e in summary["variants"]]
    lines += ["", *[f"- {line.strip()}" for line in _band_lines(summary)], "", "## Ranges", "",
              "| parameter | field | nominal | low | high | rule | source |",
              "|---|---|---|---|---|---|---|"]
    for r in summary["ranges"]:
        p = r["parameter"]
        lines.append(f"| {p} | `{r['field']}` | {_value(p, r['nominal'])} | {_value(p, r['low'])}"
                     f" | {_value(p, r['high'])} | {r['rule']} | {r['source']} |")
    if summary.get("notes"):
        lines += ["", *[f"- Note: {n}" for n in summary["notes"]]]
    lines += ["", "`sensitivity.json` holds every figure above, each variant's soil and pad, "
              "the records of its nominal gait and of its re-optimised gait, and every gait "
              "its polish evaluated.", ""]
    return "\n".join(lines)
