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

from tgpso.analysis import export_dataset
from tgpso.analysis.landscape_load import PLACE_COLUMNS, load_landscape
from tgpso.landscape.figures import QUANTITIES, method_bests, write_landscape_figures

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
