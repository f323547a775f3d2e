"""`tgpso landscape` on tiny grids: complete files, the same bytes with 1 or 2 workers and
after interruptions, another configuration refused, bad grids refused by the CLI, soil and
exact-rock numerics, a results folder's report rewritten with the gap to the optimum."""

from __future__ import annotations

import gzip
import json
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tgpso.analysis import export_dataset
from tgpso.analysis.landscape_load import load_landscape, read_summary
from tgpso.cli import main
from tgpso.cli.landscape import _gap_report
from tgpso.ground import resolve_terrain
from tgpso.landscape.folder import COLUMNS, LandscapeConfig, run_landscape

FILES = ("config.json", "evaluations.csv.gz", "landscape.json")
TINY = {"grid": (2, 2, 3), "polish_starts": 2, "polish_evaluations": 2, "numerics": False,
        "chunk": 4}


def config(**overrides: object) -> LandscapeConfig:
    return LandscapeConfig(terrain=resolve_terrain("rock"), **{**TINY, **overrides})  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("landscape") / "rock"
    run_landscape(config(), out, workers=2)
    return out


def same_files(a: Path, b: Path) -> None:
    for name in FILES:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_the_landscape_is_complete(reference: Path) -> None:
    summary = json.loads((reference / "landscape.json").read_text())
    land = load_landscape(reference)
    assert summary["grid_shape"] == [2, 2, 3] and land.shape == (2, 2, 3)
    assert summary["axes"]["step_frequency_hz"] == [0.5, 1.25, 2.0]
    phases = list(land.columns["phase"])
    n_polish = summary["evaluations_by_phase"]["polish"]
    assert phases == ["grid"] * 12 + ["polish"] * n_polish and 1 <= n_polish <= 4
    assert summary["evaluations"] == 12 + n_polish
    assert list(land.columns["iF"][:3]) == [0, 1, 2]  # C order: f fastest
    rewards = land.columns["reward"]
    assert summary["best"]["reward"] == rewards.max()
    assert summary["best_grid"]["reward"] == rewards[:12].max()
    assert summary["polish_gain"] == summary["best"]["reward"] - summary["best_grid"]["reward"]
    assert summary["polish_gain"] >= 0
    maxima = [m["reward"] for m in summary["local_maxima"]]
    assert maxima and maxima == sorted(maxima, reverse=True) and maxima[0] == rewards[:12].max()
    assert np.array_equal(land.grid("reward").ravel(), rewards[:12])
    assert summary["numerics"] is None
    header = gzip.decompress((reference / "evaluations.csv.gz").read_bytes()).decode()
    assert header.splitlines()[0].split(",") == list(COLUMNS)
    assert not (reference / "checkpoint.json").exists()
    assert json.loads((reference / "timing.json").read_text())["workers"] == 2


def test_one_worker_gives_the_same_bytes_as_two(reference: Path, tmp_path: Path) -> None:
    run_landscape(config(), tmp_path / "rock", workers=1)
    same_files(reference, tmp_path / "rock")


class _Stop(Exception):
    pass


def _stop_after(count: int) -> Callable[[int, int], None]:
    def progress(done: int, total: int) -> None:
        if done >= count:
            raise _Stop
    return progress


def test_interrupted_in_the_grid_and_in_the_polish_resumes_to_the_same_bytes(
        reference: Path, tmp_path: Path) -> None:
    out = tmp_path / "rock"
    with pytest.raises(_Stop):  # after the first chunk of the grid
        run_landscape(config(), out, workers=2, progress=_stop_after(4))
    with (out / "evaluations.csv.gz").open("ab") as fh:
        fh.write(b"\x1f\x8b\x08torn")  # a member cut short by a crash
    with pytest.raises(ValueError, match="--resume"):
        run_landscape(config(), out)
    with pytest.raises(_Stop):  # after the first polish evaluation
        run_landscape(config(), out, workers=2, resume=True, progress=_stop_after(13))
    assert not (out / "landscape.json").exists()
    run_landscape(config(), out, workers=2, resume=True)
    same_files(reference, out)


def test_a_finished_folder_without_its_summary_re_derives_it_without_simulating(
        reference: Path, tmp_path: Path) -> None:
    """No checkpoint (a finished folder whose landscape.json was removed, then a torn last
    write): the whole rows are kept, none is simulated again, the summary is rebuilt."""
    import shutil

    out = tmp_path / "rock"
    shutil.copytree(reference, out)
    (out / "landscape.json").unlink()
    kept = (out / "evaluations.csv.gz").read_bytes()
    with (out / "evaluations.csv.gz").open("ab") as fh:
        fh.write(b"\x1f\x8b\x08torn")
    calls: list[int] = []
    run_landscape(config(), out, workers=1, resume=True,
                  progress=lambda done, total: calls.append(done))
    assert (out / "evaluations.csv.gz").read_bytes() == kept
    assert json.loads((out / "timing.json").read_text())["evaluations_this_session"] == 0
    assert calls == []  # nothing was evaluated
    same_files(reference, out)


def test_a_folder_of_another_configuration_is_refused(reference: Path) -> None:
    with pytest.raises(ValueError, match=r"different landscape configuration \(differs in: "
                                         r"grid, polish_starts\); choose another --out"):
        run_landscape(config(grid=(2, 2, 2), polish_starts=1), reference)
    before = (reference / "evaluations.csv.gz").stat().st_mtime_ns
    run_landscape(config(), reference)  # a finished landscape is read back, not re-run
    assert (reference / "evaluations.csv.gz").stat().st_mtime_ns == before


@pytest.mark.parametrize(("grid", "message"), [
    ("16,1,16", "every grid axis needs at least 2 points"),
    ("2,2", "expected 3 comma-separated whole numbers"),
    ("2,x,2", "expected 3 comma-separated whole numbers"),
])
def test_the_cli_refuses_a_bad_grid_in_one_line(grid: str, message: str, tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["landscape", "--terrain", "rock", "--grid", grid, "--out",
                 str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not (tmp_path / "x").exists()


def test_the_cli_on_soil_prints_json_and_draws_figures(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "dry-sand"
    assert main(["landscape", "--terrain", "dry-sand", "--grid", "2,2,2", "--out", str(out),
                 "--polish-starts", "1", "--polish-evals", "1", "--workers", "2",
                 "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["grid_shape"] == [2, 2, 2] and report["terrain"] == "dry-sand"
    assert report["evaluations"] in (8, 9)
    assert report["best"]["reward"] >= report["best_grid"]["reward"]
    timestep = report["numerics"]["timestep"]
    assert timestep["variant"]["dt_s"] == 0.0005 and report["numerics"]["contact"] is None
    assert timestep["differences"]["reward"] == (timestep["variant"]["record"]["reward"]
                                                 - report["best"]["reward"])
    assert {"speed_mps", "cot", "sinkage_m"} <= set(timestep["differences"])
    assert len(report["figures"]) == 6
    for png in report["figures"]:
        assert Path(png).read_bytes()[:4] == b"\x89PNG"


def test_written_into_a_results_folder_the_landscape_rewrites_its_report_with_the_gap(
        reference: Path, tmp_path: Path, make_compare: Callable[..., Path],
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """README: written to RESULTS/landscape/<terrain>/ with --results RESULTS, the landscape
    adds each method's gap to that folder's report and gap.csv (no `tgpso report` needed)."""
    results = make_compare("results", terrains=("rock", "sand"), seeds=(0, 1))
    export_dataset(results)
    out = results / "landscape" / "rock"
    # written elsewhere, the report could not read it: left alone
    assert _gap_report(results, tmp_path / "rock", "rock") == (None, out)
    assert not (results / "gap.csv").exists() and not (results / "report.md").exists()
    shutil.copytree(reference, out)  # the finished landscape, without simulating it again
    monkeypatch.setattr("tgpso.cli.landscape.run_landscape",
                        lambda config, folder, **_: read_summary(folder))
    assert main(["landscape", "--terrain", "rock", "--grid", "2,2,3", "--no-numerics",
                 "--no-figures", "--results", str(results), "--out", str(out), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["report"] == str(results / "report.md")
    gap = (results / "gap.csv").read_text().splitlines()
    assert len(gap) == 1 + 3 and all(line.startswith("rock,") for line in gap[1:])  # 3 methods
    assert "## Gap to the reference optimum" in (results / "report.md").read_text()


@pytest.mark.slow
def test_exact_rock_numerics_at_the_optimum(tmp_path: Path) -> None:
    summary = run_landscape(config(grid=(2, 2, 2), polish_starts=0, numerics=True),
                            tmp_path / "rock", workers=2)
    contact = summary["numerics"]["contact"]
    assert contact["variant"]["terrain"] == "rock-exact"
    assert contact["baseline"]["dt_s"] == contact["variant"]["dt_s"] == 1e-4
    assert contact["differences"]["reward"] == (contact["variant"]["record"]["reward"]
                                                - contact["baseline"]["record"]["reward"])
