"""Landscape figures from a synthetic landscape folder, with and without method markers."""

from __future__ import annotations

import csv
import gzip
import io
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.lines import Line2D

from tgpso.analysis import export_dataset
from tgpso.analysis.landscape_load import PLACE_COLUMNS, load_landscape
from tgpso.landscape.figures import (
    QUANTITIES,
    method_bests,
    slice_figure,
    slice_plane,
    write_landscape_figures,
)

AXES = (np.linspace(0.0, 0.3, 3), np.linspace(0.0, 0.2, 2), np.linspace(0.5, 2.0, 4))
VALUES = ("reward", "speed_score", "stability_score", "efficiency_score", "cot", "sinkage_m")


def write_synthetic_landscape(folder: Path) -> Path:
    folder.mkdir(parents=True)
    columns = (*PLACE_COLUMNS, "step_length_m", "step_height_m", "step_frequency_hz", *VALUES,
               "failed", "reason")
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    rows: list[tuple[float, list[float]]] = []
    for flat, index in enumerate(np.ndindex(*(len(a) for a in AXES))):
        gait = [float(a[i]) for a, i in zip(AXES, index, strict=True)]
        reward = 0.0 if flat == 0 else 1.0 - abs(gait[0] - 0.2) - abs(gait[2] - 1.0) / 3
        rows.append((reward, gait))
        writer.writerow(["grid", flat, *index, "", *gait, reward, 0.5, 0.6, 0.7, 1.2, 1e-5,
                         "true" if flat == 0 else "false", "nan state, at once" if flat == 0
                         else ""])
    (folder / "evaluations.csv.gz").write_bytes(gzip.compress(buf.getvalue().encode()))
    best_reward, best_gait = max(rows, key=lambda r: r[0])
    record = dict(zip(("step_length_m", "step_height_m", "step_frequency_hz"), best_gait,
                      strict=True))
    (folder / "landscape.json").write_text(json.dumps({
        "terrain": "rock", "axes": {k: a.tolist() for k, a in zip(
            ("step_length_m", "step_height_m", "step_frequency_hz"), AXES, strict=True)},
        "grid_shape": [3, 2, 4], "best": {**record, "reward": best_reward},
        "best_grid": {**record, "reward": best_reward}}))
    return folder


def test_the_loader_gives_grid_arrays(tmp_path: Path) -> None:
    land = load_landscape(write_synthetic_landscape(tmp_path / "rock"))
    assert land.shape == (3, 2, 4)
    reward = land.grid("reward")
    assert reward[0, 0, 0] == 0.0 and reward[2, 1, 3] == pytest.approx(1.0 - 0.1 - 1 / 3)
    assert land.grid("failed")[0, 0, 0] == 1.0 and land.columns["reason"][0] == "nan state, at once"
    assert land.best_gait() == (0.15, 0.0, 1.0)


def test_one_png_per_quantity_with_and_without_methods(
        tmp_path: Path, make_compare: Callable[..., Path]) -> None:
    folder = write_synthetic_landscape(tmp_path / "rock")
    results = make_compare("results", terrains=("rock", "clay"), seeds=(0, 1))
    export_dataset(results)
    bests = method_bests(results, "rock")
    assert set(bests) == {"fixed", "pso", "tgpso"} and bests["pso"].shape == (2, 3)
    written = write_landscape_figures(folder, results=results)
    assert sorted(written) == sorted(f"landscape_{c}" for c, _, _ in QUANTITIES)
    plain = write_landscape_figures(folder, quantities=QUANTITIES[:1])  # no method markers
    assert plain["landscape_reward"].read_bytes() != b""
    for path in written.values():
        assert path.parent == folder / "figures" and path.read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(ValueError, match="no runs on terrain 'sand'"):
        method_bests(results, "sand")


def _stars(ax: Axes) -> list[Line2D]:
    return [line for line in ax.get_lines() if line.get_marker() == "*"]


def test_an_optimum_off_the_drawn_plane_is_marked_as_its_projection(tmp_path: Path) -> None:
    """A coarse grid drawn at H = 0 with the optimum at H = 0.02 m: the star is hollow there,
    and the title says which plane is drawn and where the optimum is; in the (L, H) panel the
    optimum lies in the drawn f plane and its star is filled."""
    folder = write_synthetic_landscape(tmp_path / "rock")
    summary = json.loads((folder / "landscape.json").read_text())
    summary["best"]["step_height_m"] = 0.02  # a polished optimum between the H planes
    (folder / "landscape.json").write_text(json.dumps(summary))
    fig = slice_figure(load_landscape(folder), "reward", "reward F", 1.0)
    left, right = fig.axes[:2]
    title = left.get_title()
    assert "at H = 0.000 m" in title and "H = 0.020 m, off this plane" in title
    (star,) = _stars(left)
    assert star.get_markerfacecolor() == "none" and "projected" in str(star.get_label())
    assert "at f = 1.00 Hz" in right.get_title() and "the optimum's plane" in right.get_title()
    (star,) = _stars(right)
    assert star.get_markerfacecolor() != "none" and "in this plane" in str(star.get_label())
    assert [t.get_text() for t in fig.legends[0].get_texts()].count(
        "reference optimum, projected (off this plane)") == 1


def test_an_optimum_on_the_grid_is_a_filled_star_in_both_panels(tmp_path: Path) -> None:
    land = load_landscape(write_synthetic_landscape(tmp_path / "rock"))
    fig = slice_figure(land, "reward", "reward F", 1.0)
    for ax in fig.axes[:2]:
        (star,) = _stars(ax)
        assert star.get_markerfacecolor() != "none" and "off this plane" not in ax.get_title()
    plane = slice_plane(np.linspace(0.0, 0.2, 11), 0.02)
    assert plane.on_plane and plane.index == 1
    plane = slice_plane(np.linspace(0.0, 0.2, 2), 0.02)
    assert not plane.on_plane and (plane.index, plane.value, plane.optimum) == (0, 0.0, 0.02)


def test_every_colour_bar_names_its_quantity(tmp_path: Path) -> None:
    land = load_landscape(write_synthetic_landscape(tmp_path / "rock"))
    fig = slice_figure(land, "sinkage_m", "mean stance sinkage (mm)", 1e3)
    bars = fig.axes[2:]
    assert len(bars) == 2
    assert [bar.get_ylabel() for bar in bars] == ["mean stance sinkage (mm)"] * 2
