"""`tgpso report`: regenerates a results folder's report byte for byte; bad input exits 2."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from tgpso.analysis import REPORT_FILES, write_comparison
from tgpso.cli import main


def _files(folder: Path) -> dict[str, bytes]:
    names = [*REPORT_FILES, *(f"figures/{p.name}" for p in (folder / "figures").glob("*.png"))]
    return {name: (folder / name).read_bytes() for name in names}


def test_report_regenerates_every_file(make_compare: Callable[..., Path], tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    root = make_compare(algorithms=("fixed", "pso", "tgpso", "tgpso-noreseed"), seeds=(0, 1, 2))
    write_comparison(root)
    assert main(["report", str(root), "--out", str(tmp_path / "again")]) == 0
    assert "report:" in capsys.readouterr().out
    original, again = _files(root), _files(tmp_path / "again")
    assert len(original) == len(REPORT_FILES) + 11  # 8 figures + 3 anytime (no landscape)
    assert again == original


@pytest.mark.parametrize("make_input, message", [
    (lambda p: p / "missing", "does not exist; report takes a folder written by tgpso compare"),
    (lambda p: p, "is not a results folder; report takes a folder written by tgpso compare"),
])
def test_bad_input_exits_2_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                         make_input: Callable[[Path], Path],
                                         message: str) -> None:
    assert main(["report", str(make_input(tmp_path))]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "Traceback" not in err


def test_folder_without_data_exits_2(make_compare: Callable[..., Path],
                                     capsys: pytest.CaptureFixture[str]) -> None:
    root = make_compare(terrains=("rock",), seeds=(0, 1))  # run folders, no data/ yet
    assert main(["report", str(root)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds no per-run data" in err


def test_an_unfinished_comparison_says_so(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    """No data/ yet (it is written when every run has finished): one line that says how far
    the comparison got and how to finish it."""
    (tmp_path / "compare.json").write_text(
        '{"terrains": ["rock"], "algorithms": ["pso"], "seeds": [0, 1]}')
    for seed in (0, 1):
        (tmp_path / "runs" / "rock" / "pso" / f"seed{seed}").mkdir(parents=True)
    (tmp_path / "runs" / "rock" / "pso" / "seed0" / "result.json").write_text("{}")
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "1 of 2 runs finished" in err and "--resume" in err
