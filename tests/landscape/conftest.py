"""The synthetic comparison folders of the analysis tests (``tests/analysis/conftest.py``),
for the landscape tests that mark each method's best gaits: one writer of the format."""

from __future__ import annotations

import importlib.util
from pathlib import Path

_SPEC = importlib.util.spec_from_file_location(
    "_analysis_fixtures", Path(__file__).parents[1] / "analysis" / "conftest.py")
assert _SPEC is not None and _SPEC.loader is not None
_FIXTURES = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(_FIXTURES)

make_compare = _FIXTURES.make_compare
