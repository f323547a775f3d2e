"""Evaluation logs: one CSV row per evaluation, exact float text, append-only and resumable.

Floats are written with ``repr`` (the shortest text that reads back exactly), so a resumed log
and an uninterrupted one hold the same bytes.  A log whose name ends in ``.gz``
(``GzipAppendLog``) is a gzip file of one member per appended batch: any gzip reader
(``gzip.open``, ``pandas.read_csv``) reads the members as one CSV.  The columns are the
caller's (the run's row schema lives with the records, ``experiments/records.py``).
"""

from __future__ import annotations

import csv
import io
import math
import os
import zlib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from tgpso.results.files import gzip_member, read_csv_text, write_atomic, write_bytes_atomic

__all__ = ["AppendLog", "GzipAppendLog", "format_row", "format_value", "header_line",
           "parse_value", "read_rows"]


def format_value(value: Any) -> str:
    """Text of one CSV cell: exact floats, true/false, ';'-joined lists, '' for None."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        return repr(value)
    if isinstance(value, (list, tuple)):
        return ";".join(str(v) for v in value)
    return str(value)


def format_row(record: Mapping[str, Any], columns: Sequence[str]) -> str:
    """One CSV line (with newline) of ``record`` in ``columns`` order; missing keys are ''.

    A key that is not a column is an error: a record never loses a value silently."""
    unknown = [k for k in record if k not in columns]
    if unknown:
        raise ValueError(f"results row: unknown key(s) {', '.join(unknown)}")
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(
        [format_value(record.get(c)) for c in columns]
    )
    return buf.getvalue()


def header_line(columns: Sequence[str]) -> str:
    return ",".join(columns) + "\n"


def parse_value(text: str) -> Any:
    """Inverse of ``format_value`` for the types a record holds (numbers, bools, text)."""
    if text == "":
        return None
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def read_rows(path: Path) -> list[dict[str, Any]]:
    """Every row of an evaluation log (gzip-compressed if its name ends in .gz) as typed dicts
    (violations as lists); ValueError (one line) if the file cannot be read."""
    rows = []
    for raw in csv.DictReader(io.StringIO(read_csv_text(path), newline="")):
        row = {k: parse_value(v) for k, v in raw.items()}
        row["violations"] = [v for v in (raw.get("violations") or "").split(";") if v]
        rows.append(row)
    return rows


class AppendLog:
    """An append-only CSV whose length can be rolled back to a checkpointed byte offset."""

    def __init__(self, path: Path, columns: Sequence[str]) -> None:
        self.path = path
        self.columns = tuple(columns)
        if not path.exists():
            write_atomic(path, header_line(self.columns))

    def size_bytes(self) -> int:
        return self.path.stat().st_size

    def truncate(self, size_bytes: int) -> None:
        """Drop everything after ``size_bytes`` (rows written after the last checkpoint)."""
        with self.path.open("r+b") as fh:
            fh.truncate(size_bytes)
            fh.flush()
            os.fsync(fh.fileno())

    def append(self, records: Sequence[Mapping[str, Any]]) -> None:
        text = "".join(format_row(r, self.columns) for r in records)
        with self.path.open("a") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())


class GzipAppendLog(AppendLog):
    """``AppendLog`` for a .csv.gz file: the header is the first gzip member and every
    ``append`` adds one more, so the file can still be cut back to a checkpointed offset."""

    def __init__(self, path: Path, columns: Sequence[str]) -> None:
        self.path = path
        self.columns = tuple(columns)
        if not path.exists():
            write_bytes_atomic(path, gzip_member(header_line(self.columns)))

    def header_size_bytes(self) -> int:
        """Size of the header member (where an empty log ends)."""
        return len(gzip_member(header_line(self.columns)))

    def whole_members_bytes(self) -> int:
        """Where the last whole member ends: every member is one fsynced ``append`` of whole
        rows, so only the last can be torn (a crash while writing it), and is cut off."""
        data = self.path.read_bytes()
        end = 0
        while end < len(data):
            member = zlib.decompressobj(wbits=31)  # 31: one gzip member
            try:
                text = member.decompress(data[end:])
            except zlib.error:
                break
            if not member.eof or (text and not text.endswith(b"\n")):
                break
            end = len(data) - len(member.unused_data)
        return max(end, self.header_size_bytes())

    def append(self, records: Sequence[Mapping[str, Any]]) -> None:
        data = gzip_member("".join(format_row(r, self.columns) for r in records))
        with self.path.open("ab") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
