"""write_comparison end to end: every file written, figures are PNGs, the report's words."""

from __future__ import annotations

import re
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from tgpso.analysis import write_comparison
from tgpso.analysis.findings import ranking_findings

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def written(shared_compare: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("report") / "compare"
    shutil.copytree(shared_compare, root)
    return write_comparison(root, notes=["NOTE-HOOK: Table 1 ground barely differs."])


def test_all_outputs_written(written: dict[str, Path]) -> None:
    expected = {"table3", "table2", "stats", "convergence", "report", "final_reward",
                "exploration", *(f"{kind}_{t}" for kind in ("convergence", "indicator")
                                 for t in ("rock", "sand", "clay"))}
    assert set(written) == expected
    for name, path in written.items():
        assert path.is_file() and path.stat().st_size > 0, name
        if path.suffix == ".png":
            assert path.read_bytes()[:8] == PNG_MAGIC
            assert path.parent.name == "figures"
    header = written["stats"].read_text().splitlines()[0].split(",")
    assert header[:3] == ["terrain", "reference", "other"] and "p_holm" in header


def test_report_mentions_terrains_tables_notes_and_figures(written: dict[str, Path]) -> None:
    report = written["report"].read_text()
    for terrain in ("rock", "sand", "clay"):
        assert f"**{terrain}**" in report
    assert "NOTE-HOOK: Table 1 ground barely differs." in report
    assert "notes hook" in report
    for heading in ("## Table 3", "## Table 2", "## Statistics", "## Convergence"):
        assert heading in report
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", report)
    assert len(links) == 8
    for link in links:
        assert (written["report"].parent / link).is_file()
    # 5 seeds and 2 comparisons: the report must say significance is out of reach
    assert "no difference can be significant" in report and "at least 7 seeds" in report


def test_ranking_words_follow_the_numbers() -> None:
    rows = [{"terrain": "rock", "algorithm": a, "reward": r}
            for a, r in (("fixed", 0.5), ("pso", 0.70), ("tgpso", 0.66))]
    (text,) = ranking_findings(rows)
    assert "ranks 2 of 3; the highest is PSO's (0.700)" in text and "differs" in text
    rows[2]["reward"] = 0.75
    (text,) = ranking_findings(rows)
    assert "is the highest of 3 methods" in text and "agrees" in text


def test_without_figures_the_report_says_so(make_compare: Callable[..., Path]) -> None:
    root = make_compare(terrains=("clay",), seeds=(0, 1, 2))
    out = write_comparison(root, figures=False)
    assert not any(p.suffix == ".png" for p in out.values())
    assert "No figures: figures were not requested." in out["report"].read_text()
    assert "(none)" in out["report"].read_text()  # no notes given
