"""docs/FINDINGS.md's computed parts: each study's findings, copied from its report.

A findings document holds, per results folder, a block between two marker lines::

    <!-- findings of docs/results/quick: begin -->
    ...
    <!-- findings of docs/results/quick: end -->

``tgpso report DIR --findings FILE`` rewrites the block of ``DIR`` with the report's section
"Findings (computed from the numbers below)", its headings moved one level down; the prose
around the blocks is the authors'. Pure text functions: nothing here reads a file.
"""

from __future__ import annotations

import re

__all__ = ["FINDINGS_HEADING", "blocks", "findings_section", "sync_findings"]

FINDINGS_HEADING = "## Findings (computed from the numbers below)"
_BLOCK = re.compile(
    r"^<!-- findings of (?P<key>\S+): begin -->\n(?P<body>.*?)^<!-- findings of (?P=key): end -->$",
    flags=re.M | re.S,
)


def findings_section(report_md: str) -> str:
    """The report's findings section without its heading, headings one level down."""
    start = report_md.find(FINDINGS_HEADING + "\n")
    if start < 0:
        raise ValueError(f"the report has no section {FINDINGS_HEADING!r}")
    body = report_md[start + len(FINDINGS_HEADING) + 1:]
    end = re.search(r"^## ", body, flags=re.M)
    body = body[: end.start()] if end else body
    body = re.sub(r"^(#{3,}) ", r"#\1 ", body, flags=re.M)
    return body.strip("\n") + "\n"


def blocks(doc: str) -> dict[str, str]:
    """Each results folder named in the document -> the text of its block."""
    return {m["key"]: m["body"] for m in _BLOCK.finditer(doc)}


def sync_findings(doc: str, key: str, section: str) -> str:
    """``doc`` with the block of ``key`` replaced by ``section`` (the block must exist)."""
    found = [m for m in _BLOCK.finditer(doc) if m["key"] == key]
    if not found:
        raise ValueError(f"no block for {key} (a line '<!-- findings of {key}: begin -->' "
                         f"and its end line)")
    m = found[0]
    body = "\n" + section.strip("\n") + "\n\n"
    return doc[: m.start("body")] + body + doc[m.end("body"):]
