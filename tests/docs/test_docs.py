"""The front documents: the README stays short, its and docs/USAGE.md's commands parse, every
link resolves, and docs/FINDINGS.md's computed blocks are what the reports say."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from tgpso.analysis.report.findings_doc import blocks, findings_section, sync_findings
from tgpso.cli import build_parser

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
USAGE = ROOT / "docs" / "USAGE.md"
FINDINGS = ROOT / "docs" / "FINDINGS.md"


def _commands(doc: Path) -> list[str]:
    lines = []
    for block in re.findall(r"```bash\n(.*?)```", doc.read_text(), flags=re.S):
        lines += [ln for ln in block.splitlines() if ln.startswith("tgpso ")]
    return lines


COMMANDS = [(doc.name, line) for doc in (README, USAGE) for line in _commands(doc)]


def test_the_readme_is_short_and_names_the_two_commands() -> None:
    text = README.read_text()
    assert len(text.splitlines()) < 150
    assert "make run" in text and "make test" in text


def test_the_documents_show_commands() -> None:
    assert len(_commands(README)) >= 5 and len(_commands(USAGE)) >= 15


@pytest.mark.parametrize("line", [c[1] for c in COMMANDS], ids=[c[0] for c in COMMANDS])
def test_every_documented_command_parses(line: str, tmp_path: Path,
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    ground = re.findall(r"```toml\n(.*?)```", USAGE.read_text(), flags=re.S)[0]
    (tmp_path / "my_ground.toml").write_text(ground)  # the user ground the examples name
    monkeypatch.chdir(tmp_path)
    argv = shlex.split(line, comments=True)[1:]
    args = build_parser().parse_args(argv)  # an unknown flag or bad choice raises UsageError
    assert callable(args.handler)


@pytest.mark.parametrize("doc", ["README.md", "docs/USAGE.md", "docs/FINDINGS.md",
                                 "docs/ARCHITECTURE.md", "docs/MODEL.md"])
def test_every_relative_link_resolves(doc: str) -> None:
    path = ROOT / doc
    targets = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", path.read_text())
    missing = [t for t in targets if "://" not in t and not (path.parent / t).exists()]
    assert not missing


def test_findings_blocks_are_the_reports_findings() -> None:
    found = blocks(FINDINGS.read_text())
    assert {"docs/results/quick", "docs/results/soil/quick"} <= set(found)
    for key, body in found.items():
        section = findings_section((ROOT / key / "report.md").read_text())
        assert body.strip("\n") == section.strip("\n"), f"{key}: run tgpso report {key} --findings"


def test_sync_replaces_only_its_block() -> None:
    doc = ("intro\n<!-- findings of a/b: begin -->\nold\n<!-- findings of a/b: end -->\n"
           "<!-- findings of c: begin -->\nkeep\n<!-- findings of c: end -->\n")
    new = sync_findings(doc, "a/b", "fresh\n")
    assert blocks(new) == {"a/b": "\nfresh\n\n", "c": "keep\n"}
    assert new.startswith("intro\n")
    with pytest.raises(ValueError, match="no block for d"):
        sync_findings(doc, "d", "x")


def test_findings_section_moves_headings_down_and_stops_at_the_next_section() -> None:
    report = ("# R\n\n## Findings (computed from the numbers below)\n\n### A\n\n- x\n\n"
              "## Notes\n- y\n")
    assert findings_section(report) == "#### A\n\n- x\n"
    with pytest.raises(ValueError):
        findings_section("# R\n")
