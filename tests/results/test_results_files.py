"""Results files: one-line read errors, atomic writes with the usual file mode, exact JSON."""

from __future__ import annotations

import gzip
import math
import os
import stat
from pathlib import Path

import numpy as np
import pytest

from tgpso.results.files import (
    csv_text,
    gzip_member,
    json_text,
    read_csv,
    read_csv_dicts,
    read_json,
    read_json_object,
    write_atomic,
    write_json,
)
from tgpso.results.rows import AppendLog, GzipAppendLog, format_row, read_rows


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def test_atomic_files_get_the_mode_of_every_other_new_file(tmp_path: Path) -> None:
    """mkstemp makes 0600 files; a results file must be as readable as one written plainly."""
    old = os.umask(0o022)
    try:
        plain = tmp_path / "plain.txt"
        plain.write_text("x")
        for path in (tmp_path / "a.json", tmp_path / "log.csv", tmp_path / "log.csv.gz"):
            if path.name == "a.json":
                write_json(path, {"a": 1})
            elif path.suffix == ".gz":
                GzipAppendLog(path, ("a",))
            else:
                AppendLog(path, ("a",))
            assert _mode(path) == _mode(plain) == 0o644, path.name
        os.umask(0o077)  # the umask still decides
        write_atomic(tmp_path / "private.txt", "x")
        assert _mode(tmp_path / "private.txt") == 0o600
    finally:
        os.umask(old)


def test_atomic_write_replaces_and_leaves_no_temporary(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "f.json"
    write_json(path, {"b": 2})
    write_json(path, {"b": 3})
    assert read_json(path) == {"b": 3}
    assert [p.name for p in path.parent.iterdir()] == ["f.json"]


def test_json_text_is_the_committed_format() -> None:
    """Sorted keys, one-space indent, NumPy values and non-finite floats made plain."""
    text = json_text({"z": np.float64(0.1), "a": (1, np.int64(2)), "n": math.inf,
                      "m": np.array([0.5])})
    assert text == ('{\n "a": [\n  1,\n  2\n ],\n "m": [\n  0.5\n ],\n "n": null,\n'
                    ' "z": 0.1\n}\n')


@pytest.mark.parametrize(("content", "message"), [
    (None, "missing file"),
    ("{not json", r"not readable JSON \(Expecting property name .* at line 1\)"),
    (b"\xff\xfe", "not readable JSON"),
])
def test_json_read_errors_are_one_line_naming_the_file(tmp_path: Path, content: object,
                                                       message: str) -> None:
    path = tmp_path / "x.json"
    if isinstance(content, str):
        path.write_text(content)
    elif isinstance(content, bytes):
        path.write_bytes(content)
    with pytest.raises(ValueError, match=message) as info:
        read_json(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_an_object_is_required_where_one_is_expected(tmp_path: Path) -> None:
    path = tmp_path / "x.json"
    path.write_text("[1, 2]")
    assert read_json(path) == [1, 2]
    with pytest.raises(ValueError, match="expected a JSON object, found list"):
        read_json_object(path)


def test_csv_plain_and_gzip_read_alike(tmp_path: Path) -> None:
    text = csv_text(("a", "b"), [(1, "x,y"), (2, "line\nbreak")])
    plain, packed = tmp_path / "t.csv", tmp_path / "t.csv.gz"
    plain.write_text(text)
    packed.write_bytes(gzip_member(text[:6]) + gzip_member(text[6:]))  # two members
    assert read_csv(plain) == read_csv(packed) == [["a", "b"], ["1", "x,y"], ["2", "line\nbreak"]]
    assert read_csv_dicts(plain, ("a",))[1] == {"a": "2", "b": "line\nbreak"}
    with pytest.raises(ValueError, match=r"missing column\(s\) c"):
        read_csv_dicts(plain, ("c",))
    (tmp_path / "bad.csv.gz").write_bytes(b"not gzip")
    with pytest.raises(ValueError, match="not a readable gzip-compressed CSV"):
        read_csv(tmp_path / "bad.csv.gz")
    with pytest.raises(ValueError, match="missing file"):
        read_csv(tmp_path / "none.csv")
    assert gzip.decompress(packed.read_bytes()).decode() == text


def test_a_log_reads_back_the_values_it_was_given(tmp_path: Path) -> None:
    columns = ("i", "x", "ok", "violations", "note")
    for name in ("log.csv", "log.csv.gz"):
        log = (GzipAppendLog if name.endswith(".gz") else AppendLog)(tmp_path / name, columns)
        log.append([{"i": 0, "x": 0.1 + 0.2, "ok": True, "violations": ["a", "b"]}])
        log.append([{"i": 1, "x": math.nan, "ok": False, "violations": [], "note": "n"}])
        rows = read_rows(tmp_path / name)
        assert rows[0] == {"i": 0, "x": 0.30000000000000004, "ok": True,
                           "violations": ["a", "b"], "note": None}
        assert math.isnan(rows[1]["x"]) and rows[1]["note"] == "n" and rows[1]["violations"] == []
    assert format_row({"i": 3}, columns) == "3,,,,\n"
