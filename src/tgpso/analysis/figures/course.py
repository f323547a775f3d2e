"""The figure of a course walk, from its JSON record (``tgpso course --json``) only.

Three panels against distance along the course (COM x, m), patches shaded by terrain class:
sinkage (true and as the robot estimated it, log scale in mm), the detected terrain class
against the patch's class, and the gait parameters L, H (m) and f (Hz).  Agg canvas: no
display needed, the caller's pyplot backend is untouched.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["plot_course"]

_CLASSES = ("rock", "sand", "clay")
"""``tgpso.terrain.TerrainClass``'s values, spelled here: analysis reads results files and
imports no other layer (docs/ARCHITECTURE.md)."""
_SHADE = {"rock": "#8c8c90", "sand": "#d9c28c", "clay": "#8c5c3d", None: "#bbbbbb"}
_FLOOR_MM = 1e-3
"""Sinkages below 1 micron (and estimates at or below zero) are drawn at this floor (mm)."""


def _values(rows: Sequence[Mapping[str, Any]], key: str) -> np.ndarray:
    return np.array([np.nan if r[key] is None else float(r[key]) for r in rows])


def plot_course(record: Mapping[str, Any], path: str | Path) -> Path:
    """Write the PNG of one walk's record to ``path``; returns the path."""
    cycles, landings = record["cycles"], record["landings"]
    if not cycles:
        raise ValueError("course figure: the record has no gait cycles")
    fig = Figure(figsize=(10, 8.5), layout="constrained")
    ax_s, ax_c, ax_g = fig.subplots(3, 1, sharex=True)
    patches = record["course"]["patches"]
    x0 = record["course"]["start_x_m"]
    for ax in (ax_s, ax_c, ax_g):
        edge = x0
        for p in patches:
            ax.axvspan(edge, edge + p["length_m"], color=_SHADE.get(p["class"], "#bbbbbb"),
                       alpha=0.25, lw=0)
            edge += p["length_m"]
    for k, p in enumerate(patches):
        start = x0 + sum(q["length_m"] for q in patches[:k])
        ax_s.text(start + 0.05, 1.0, f"{p['terrain']} ({p['class']})", va="top",
                  transform=ax_s.get_xaxis_transform(), fontsize=8)
    lx = _values(landings, "x_m")
    est = np.maximum(_values(landings, "estimated_sinkage_m") * 1e3, _FLOOR_MM)
    true = np.maximum(_values(landings, "true_sinkage_m") * 1e3, _FLOOR_MM)
    cx = _values(cycles, "x_m")
    ax_s.plot(cx, np.maximum(_values(cycles, "sinkage_m") * 1e3, _FLOOR_MM), color="k", lw=1,
              label="true mean stance sinkage per cycle")
    ax_s.scatter(lx, true, s=10, color="tab:blue", label="true, supporting feet at landing")
    ax_s.scatter(lx, est, s=10, marker="x", color="tab:red",
                 label=f"estimated ({record['sensing']})")
    th = record["thresholds"]
    for key in ("sand_m", "clay_m"):
        ax_s.axhline(th[key] * 1e3, color="tab:gray", ls="--", lw=0.8)
    ax_s.set_yscale("log")
    ax_s.set_ylabel("sinkage (mm)")
    ax_s.legend(fontsize=7, loc="lower right")
    level = {c: i for i, c in enumerate(_CLASSES)}
    det = np.array([np.nan if c["detected"] is None else level[c["detected"]] for c in cycles])
    truth = np.array([np.nan if c["terrain_class"] is None else level[c["terrain_class"]]
                      for c in cycles])
    ax_c.step(cx, truth, where="mid", color="k", lw=2, alpha=0.4, label="patch class")
    ax_c.step(cx, det, where="mid", color="tab:red", label="detected (debounced)")
    ax_c.set_yticks(range(len(_CLASSES)), _CLASSES)
    ax_c.set_ylim(-0.5, len(_CLASSES) - 0.5)
    acc = record["classification_accuracy"]
    ax_c.set_title(f"classification accuracy {acc:.0%} of cycles" if acc is not None else "",
                   fontsize=9)
    ax_c.legend(fontsize=7, loc="upper left")
    ax_g.step(cx, _values(cycles, "step_length_m"), where="mid", label="L (m)")
    ax_g.step(cx, _values(cycles, "step_height_m"), where="mid", label="H (m)")
    ax_f = ax_g.twinx()
    ax_f.step(cx, _values(cycles, "step_frequency_hz"), where="mid", color="tab:green",
              label="f (Hz)")
    ax_f.set_ylabel("f (Hz)")
    ax_f.set_ylim(0, 2.2)
    ax_g.set_ylabel("L, H (m)")
    ax_g.set_ylim(0, 0.35)
    ax_g.set_xlabel("distance along the course, COM x (m)")
    handles = ax_g.get_legend_handles_labels()
    more = ax_f.get_legend_handles_labels()
    ax_g.legend(handles[0] + more[0], handles[1] + more[1], fontsize=7, loc="upper left")
    t = record["time_s"]
    fig.suptitle(f"{record['course']['spec']}: {record['strategy']}, {t:.1f} s, COT "
                 f"{record['cot']:.2f}, mean reward {record['mean_reward']:.3f}", fontsize=10)
    out = Path(path)
    FigureCanvasAgg(fig).print_png(str(out))
    return out
