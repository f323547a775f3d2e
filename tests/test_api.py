"""The notebook API: the README's snippets run, and give the command line's numbers."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import tgpso
from tgpso.cli import main

README = Path(__file__).resolve().parents[1] / "README.md"
USAGE = Path(__file__).resolve().parents[1] / "docs" / "USAGE.md"


def _python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_the_readme_python_snippets_run(tmp_path: Path) -> None:
    blocks = _python_blocks()
    assert blocks, "README shows no Python API snippet"
    code = "\n".join(blocks)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=tmp_path, timeout=300, check=False)
    assert out.returncode == 0, out.stderr[-2000:]


def test_import_tgpso_is_light() -> None:
    code = ("import sys, tgpso; bad = [m for m in ('mujoco', 'numpy', 'scipy') "
            "if m in sys.modules]; print(bad); sys.exit(bool(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=False)
    assert out.returncode == 0, out.stdout + out.stderr
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        tgpso.nope  # noqa: B018


def test_evaluate_gives_the_cli_numbers(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["evaluate", "--terrain", "clay", "--gait", "0.2,0.05,1.2", "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    record = tgpso.evaluate("clay", (0.2, 0.05, 1.2)).to_dict()
    assert {k: record[k] for k in ("reward", "speed_mps", "cot", "sinkage_m")} == {
        k: cli[k] for k in ("reward", "speed_mps", "cot", "sinkage_m")}
    both = tgpso.evaluate("clay", [(0.2, 0.05, 1.2), tgpso.GaitParams(0.1, 0.05, 1.0)])
    assert len(both) == 2 and both[0].to_dict() == record


def test_optimize_gives_the_cli_run(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["optimize", "--terrain", "rock", "--algorithm", "pso", "--particles", "4",
                 "--iterations", "2", "--seed", "3", "--workers", "1", "--out",
                 str(tmp_path / "cli"), "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    found = tgpso.optimize("rock", algorithm="pso", population=4, iterations=2, seed=3)
    assert found.best == cli["best"] and found.evaluations == 8
    assert list(found.history_fitness) == cli["history"] and found.run_dir is None
    kept = tgpso.optimize("rock", algorithm="pso", population=4, iterations=2, seed=3,
                          out=tmp_path / "kept")
    assert kept.best == cli["best"] and (tmp_path / "kept" / "result.json").exists()


def test_the_readme_terrain_files_load(tmp_path: Path) -> None:
    from tgpso.ground import load_terrain_toml

    blocks = re.findall(r"```toml\n(.*?)```", USAGE.read_text(), flags=re.S)
    assert len(blocks) >= 2  # a spring-damper ground and a soil
    models = set()
    for i, text in enumerate(blocks):
        path = tmp_path / f"t{i}.toml"
        path.write_text(text)
        models.add(load_terrain_toml(path).model)
    assert models == {"spring-damper", "bekker-wong"}


def test_the_ground_keyword_and_its_old_name() -> None:
    gait = (0.18, 0.07, 1.0)
    new = tgpso.evaluate(ground="rock", gaits=gait).to_dict()
    with pytest.warns(DeprecationWarning, match=r"evaluate\(terrain=...\) is deprecated"):
        old = tgpso.evaluate(terrain="rock", gaits=gait).to_dict()
    assert old == new
    with pytest.raises(TypeError, match="both ground and terrain"):
        tgpso.evaluate("rock", gait, terrain="rock")
    with pytest.raises(TypeError, match="missing its ground"):
        tgpso.optimize(algorithm="random")
    with pytest.warns(DeprecationWarning, match=r"optimize\(terrain=...\)"):
        found = tgpso.optimize(terrain="rock", algorithm="random", population=2, iterations=1)
    assert found.evaluations == 2 and found.best["terrain"] == "rock"
