"""The terrain generator: families, difficulty ranges, the same seed the same bytes."""

from __future__ import annotations

from pathlib import Path

import pytest

from tgpso.cli import main
from tgpso.ground import load_terrain_toml
from tgpso.ground.generator import FAMILIES, family_surface, terrain_toml


@pytest.mark.parametrize("family", FAMILIES)
def test_a_generated_file_reads_back_as_its_surface(family: str, tmp_path: Path) -> None:
    text = terrain_toml(family, 0.5, 11)
    assert text == terrain_toml(family, 0.5, 11)  # same arguments, same bytes
    path = tmp_path / "t.toml"
    path.write_text(text)
    ground = load_terrain_toml(path)
    assert ground.surface == family_surface(family, 0.5, 11)
    assert ground.surface.is_flat == (family == "flat")
    assert ground.terrain_class == "rock" and ground.name == f"{family}-d0.5-s11"


def test_difficulty_maps_to_the_documented_ranges() -> None:
    assert abs(family_surface("slope", 1.0, 0).slope_deg) == 25.0
    assert family_surface("rough", 1.0, 0).roughness_rms_m == pytest.approx(0.05)
    assert abs(family_surface("steps", 1.0, 0).step_height_m) == pytest.approx(0.12)
    assert family_surface("obstacles", 1.0, 0).obstacle_height_m == pytest.approx(0.15)
    assert all(family_surface(f, 0.0, 5).is_flat for f in FAMILIES)
    signs = {family_surface("slope", 0.5, s).slope_deg > 0 for s in range(20)}
    assert signs == {True, False}  # the seed picks up or down
    assert terrain_toml("rough", 0.5, 1) != terrain_toml("rough", 0.5, 2)


def test_cli_writes_the_file_with_soil_under_any_surface_and_refuses_bad_arguments(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "g.toml"
    assert main(["terrains", "--generate", "steps", "--difficulty", "0.3", "--seed", "2",
                 "--out", str(out)]) == 0
    assert out.read_text() == terrain_toml("steps", 0.3, 2)
    assert main(["terrains", "--generate", "flat", "--difficulty", "0.3", "--seed", "2",
                 "--soil", "dry-sand", "--out", str(tmp_path / "s.toml")]) == 0
    assert load_terrain_toml(tmp_path / "s.toml").model == "bekker-wong"
    assert main(["terrains", "--generate", "slope", "--difficulty", "0.4", "--seed", "1",
                 "--soil", "dry-sand", "--out", str(tmp_path / "hill.toml")]) == 0
    hill = load_terrain_toml(tmp_path / "hill.toml")
    assert hill.model == "bekker-wong" and abs(hill.surface.slope_deg) == pytest.approx(10.0)
    assert hill.name.endswith("-dry-sand")
    capsys.readouterr()
    for argv, words in (
            (["--generate", "slope", "--difficulty", "0.5", "--seed", "1", "--soil", "mud"],
             "unknown soil preset"),
            (["--generate", "cliff", "--difficulty", "0.5", "--seed", "1"], "unknown family"),
            (["--generate", "rough", "--difficulty", "1.5", "--seed", "1"], "in [0, 1]"),
            (["--generate", "rough", "--seed", "1"], "needs --difficulty"),
            (["--seed", "1"], "need --generate")):
        assert main(["terrains", *argv, "--out", str(tmp_path / "x.toml")]) == 2
        err = capsys.readouterr().err
        assert words in err and err.count("\n") == 1, err


def test_evaluate_reports_surface_metrics_and_refuses_bad_surfaces_in_one_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import json

    hill = tmp_path / "hill.toml"
    hill.write_text(terrain_toml("slope", 0.4, 0))
    assert main(["evaluate", "--terrain", str(hill), "--gait", "0.18,0.07,1", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["outcome"] == "walked" and record["potential_energy_j"] != 0.0
    assert abs(record["pitch_mean_deg"]) == pytest.approx(10.0, abs=1.0)
    base = terrain_toml("flat", 0.0, 0)
    for surface, words in (("slope_deg = 40.0", "within +-30"),
                           ("roughness_rms_m = -0.01", "roughness_rms_m must be in"),
                           ("roughness_rms_m = 0.01\nroughness_wavelength_m = 0.04",
                            "below the foot's diameter")):
        bad = tmp_path / "bad.toml"
        bad.write_text(f"{base}\n[surface]\n{surface}\n")
        assert main(["evaluate", "--terrain", str(bad), "--gait", "0.18,0.07,1"]) == 2
        err = capsys.readouterr().err
        assert words in err and err.count("\n") == 1, err
