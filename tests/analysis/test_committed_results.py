"""Every committed docs/results/**/report.md still follows from its folder's data, byte for byte:
the report, every table it always writes and each optional one the folder has (gap, anytime,
sensitivity), the figures (byte for byte when drawn with this matplotlib), and the IOHprofiler
data (ioh/).

A folder without per-run data (data/) cannot be re-derived: the test is skipped with the reason,
never passed silently.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tgpso.analysis import OPTIONAL_REPORT_FILES, REPORT_FILES, has_dataset, write_report

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"
FOLDERS = sorted(p.parent for p in RESULTS.rglob("report.md")
                 if (p.parent / "compare.json").is_file()) if RESULTS.is_dir() else []
"""Comparison folders at any depth (docs/results/quick, docs/results/soil/quick, ...)."""


def _drawn_with_this_matplotlib(png: bytes) -> bool:
    import matplotlib

    stamp = re.search(rb"Matplotlib version([0-9][0-9A-Za-z.+]*)", png)
    return stamp is not None and stamp.group(1).decode() == matplotlib.__version__


@pytest.mark.parametrize("folder", FOLDERS, ids=[str(p.relative_to(RESULTS)) for p in FOLDERS])
def test_committed_report_follows_from_its_data(folder: Path, tmp_path: Path) -> None:
    if not has_dataset(folder):
        pytest.skip(f"{folder} holds no per-run data (data/)")
    write_report(folder, tmp_path)
    for name in REPORT_FILES:
        assert (tmp_path / name).read_bytes() == (folder / name).read_bytes(), name
    for name in OPTIONAL_REPORT_FILES:
        assert (tmp_path / name).is_file() == (folder / name).is_file(), name
        if (folder / name).is_file():
            assert (tmp_path / name).read_bytes() == (folder / name).read_bytes(), name
    ioh = sorted(p.relative_to(folder) for p in (folder / "ioh").rglob("*") if p.is_file())
    assert ioh, "no ioh/ data"
    assert ioh == sorted(p.relative_to(tmp_path) for p in (tmp_path / "ioh").rglob("*")
                         if p.is_file())
    for name in ioh:
        assert (tmp_path / name).read_bytes() == (folder / name).read_bytes(), name
    for png in sorted((folder / "figures").glob("*.png")):
        committed = png.read_bytes()
        assert (tmp_path / "figures" / png.name).is_file(), png.name
        if _drawn_with_this_matplotlib(committed):  # fonts and rasteriser are version-bound
            assert (tmp_path / "figures" / png.name).read_bytes() == committed, png.name
