"""Debouncing, gait tables (built in, from results, from TOML) and the robot's thresholds."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from tgpso.control import (
    ROBOT_SOIL_THRESHOLDS,
    ROBOT_TABLE1_THRESHOLDS,
    SOIL_GAITS,
    TABLE1_GAITS,
    Debouncer,
    GaitTable,
    gait_table_from_results,
    gait_table_from_toml,
)
from tgpso.control.thresholds import ROBOT_SOIL_REFERENCE_M, ROBOT_TABLE1_REFERENCE_M
from tgpso.gait.params import FIXED_GAIT, GaitParams

ROOT = Path(__file__).resolve().parents[2]


def test_one_noisy_landing_does_not_flip_the_class() -> None:
    d = Debouncer(3)
    seen = [d.update(c) for c in ["rock"] * 3 + ["sand"] + ["rock"] * 2 + ["sand"] * 3]
    assert seen == [None, None, "rock", "rock", "rock", "rock", "rock", "rock", "sand"]
    assert Debouncer(1).update("clay") == "clay"
    with pytest.raises(ValueError, match="confirm"):
        Debouncer(0)


def test_a_table_needs_every_class() -> None:
    with pytest.raises(ValueError, match="missing class clay"):
        GaitTable({"rock": FIXED_GAIT, "sand": FIXED_GAIT}, "test")
    assert GaitTable.uniform(FIXED_GAIT, "fixed").is_uniform


@pytest.mark.parametrize(("table", "folder", "terrains"), [
    (TABLE1_GAITS, "table1", ("rock", "sand", "clay")),
    (SOIL_GAITS, "soil", ("rock", "dry-sand", "wet-loam"))])
def test_the_built_in_tables_are_rebuilt_from_the_committed_runs(
        table: GaitTable, folder: str, terrains: tuple[str, ...]) -> None:
    rebuilt = gait_table_from_results(ROOT / "docs/results/course/gaits" / folder)
    assert dict(rebuilt.gaits) == dict(table.gaits)
    assert all(t in rebuilt.source for t in terrains)
    for run in terrains:  # made under the protocol the studies use
        config = json.loads((ROOT / "docs/results/course/gaits" / folder / run /
                             "config.json").read_text())
        assert config["config"]["evaluator"]["protocol"]["version"] == 2


def test_soil_gaits_lift_above_the_sinkage() -> None:
    # the soil gaits lift higher than the soil sinks (wet-loam ~ 8-10 cm): measured, needed
    assert SOIL_GAITS.gait_for("clay").step_height_m > 0.12


def test_a_single_run_folder_lacks_classes(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="missing class"):
        gait_table_from_results(ROOT / "docs/results/course/gaits/soil/rock")
    with pytest.raises(ValueError, match="no optimize results"):
        gait_table_from_results(tmp_path)


def test_a_toml_table(tmp_path: Path) -> None:
    path = tmp_path / "t.toml"
    lines = ['source = "hand-made"']
    for cls in ("rock", "sand", "clay"):
        lines += [f"[{cls}]", "step_length_m = 0.2", "step_height_m = 0.05",
                  "step_frequency_hz = 1.0"]
    path.write_text("\n".join(lines))
    table = gait_table_from_toml(path)
    assert table.source == "hand-made" and table.gait_for("sand") == GaitParams(0.2, 0.05, 1.0)
    path.write_text("\n".join(lines[:-4]))
    with pytest.raises(ValueError, match="missing class clay"):
        gait_table_from_toml(path)


def test_robot_thresholds_sit_between_their_references() -> None:
    for th, ref in ((ROBOT_TABLE1_THRESHOLDS, ROBOT_TABLE1_REFERENCE_M),
                    (ROBOT_SOIL_THRESHOLDS, ROBOT_SOIL_REFERENCE_M)):
        assert th.sand_m == pytest.approx(math.sqrt(ref["rock"] * ref["sand"]))
        assert th.clay_m == pytest.approx(math.sqrt(ref["sand"] * ref["clay"]))


def test_a_comparison_folder_prefers_tgpso_and_the_best_seed(tmp_path: Path) -> None:
    import shutil

    src = ROOT / "docs/results/course/gaits/soil"
    for terrain in ("rock", "dry-sand", "wet-loam"):
        for algorithm, seed in (("tgpso", 0), ("tgpso", 1), ("pso", 0)):
            dst = tmp_path / "runs" / terrain / algorithm / f"seed{seed}"
            shutil.copytree(src / terrain, dst)
            result = json.loads((dst / "result.json").read_text())
            result["algorithm"] = algorithm
            if seed == 1 or algorithm == "pso":  # worse seed / other method: never chosen
                result["best"]["reward"] -= 0.1 if seed == 1 else -0.5
                result["best"]["step_length_m"] = 0.1
            (dst / "result.json").write_text(json.dumps(result))
    table = gait_table_from_results(tmp_path)
    assert dict(table.gaits) == dict(SOIL_GAITS.gaits)
