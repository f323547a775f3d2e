"""Figures of soil measurements: the virtual bevameter's curves, simulated against analytic.

Reads the plain record of a bevameter run (``BevameterResult.to_dict()``, also what
``tgpso bevameter --json`` prints), never live objects.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["write_bevameter_figure"]


def write_bevameter_figure(record: Mapping[str, Any], path: Path) -> Path:
    """Pressure-sinkage and shear curves (simulated markers, analytic lines) as a PNG."""
    fig = Figure(figsize=(9, 3.6), layout="constrained")
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    ps = record["pressure_sinkage"]
    left.plot([r["analytic_sinkage_m"] * 100 for r in ps], [r["pressure_pa"] / 1e3 for r in ps],
              "-", color="0.3", label="Bekker (analytic)")
    left.plot([r["sinkage_m"] * 100 for r in ps], [r["pressure_pa"] / 1e3 for r in ps], "o",
              ms=3, color="tab:orange", label="simulated plate")
    left.set(xlabel="sinkage (cm)", ylabel="pressure (kPa)",
             title=f"pressure-sinkage, plate r = {record['plate_radius_m']:g} m")
    sc = record["shear_curve"]
    right.plot([r["displacement_m"] * 100 for r in sc],
               [r["analytic_shear_stress_pa"] / 1e3 for r in sc], "-", color="0.3",
               label="Janosi-Hanamoto (analytic)")
    right.plot([r["displacement_m"] * 100 for r in sc], [r["shear_stress_pa"] / 1e3 for r in sc],
               "o", ms=3, color="tab:blue", label="simulated plate")
    right.set(xlabel="shear displacement (cm)", ylabel="shear stress (kPa)",
              title=f"shear under {record['pressure_pa'] / 1e3:.1f} kPa")
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"virtual bevameter on {record['terrain']}")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path
