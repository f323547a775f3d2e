"""Results files: the evaluation-row schema, exact float text, atomic JSON, append-only CSV.

Every file a run writes is a deterministic function of its configuration (no timestamps, no
host names), so an interrupted-and-resumed run and an uninterrupted one produce the same bytes.
Floats are written with ``repr`` (shortest text that round-trips exactly).  A log whose name
ends in ``.gz`` (``GzipAppendLog``) is a gzip file of one member per appended batch: any gzip
reader (``gzip.open``, ``pandas.read_csv``) reads the members as one CSV.
"""

from __future__ import annotations

import csv
import gzip
import io
import json
import math
import os
import tempfile
import zlib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tgpso.provenance import versions
from tgpso.tasks.records import EVALUATION_COLUMNS

RUN_COLUMNS = ("eval_index", "iteration", "index")
"""Where an evaluation sits in its run: running number, optimizer iteration, index in batch."""
ROW_COLUMNS = RUN_COLUMNS + EVALUATION_COLUMNS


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


def format_row(record: Mapping[str, Any], columns: Sequence[str] = ROW_COLUMNS) -> str:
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


def header_line(columns: Sequence[str] = ROW_COLUMNS) -> str:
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
    """Every row of an evaluations CSV (gzip-compressed if its name ends in .gz) as typed dicts
    (violations as lists)."""
    opened = (gzip.open(path, "rt", newline="", encoding="utf-8") if path.suffix == ".gz"
              else path.open(newline=""))
    with opened as fh:
        rows = []
        for raw in csv.DictReader(fh):
            row = {k: parse_value(v) for k, v in raw.items()}
            row["violations"] = [v for v in (raw.get("violations") or "").split(";") if v]
            rows.append(row)
    return rows


def to_jsonable(value: Any) -> Any:
    """JSON-safe copy: non-finite floats become None, tuples lists."""
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):  # NumPy scalars
        return to_jsonable(value.item())
    return value


def json_text(obj: Any) -> str:
    return json.dumps(to_jsonable(obj), indent=1, sort_keys=True, allow_nan=False) + "\n"


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` via a synced temporary file and a rename (never half a file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json(path: Path, obj: Any) -> None:
    write_atomic(path, json_text(obj))


def read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None


class AppendLog:
    """An append-only CSV whose length can be rolled back to a checkpointed byte offset."""

    def __init__(self, path: Path, columns: Sequence[str] = ROW_COLUMNS) -> None:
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


def gzip_member(text: str) -> bytes:
    """``text`` as one deterministic gzip member (no file name, no timestamp)."""
    buf = io.BytesIO()
    with gzip.GzipFile(filename="", mode="wb", fileobj=buf, mtime=0, compresslevel=9) as gz:
        gz.write(text.encode("utf-8"))
    return buf.getvalue()


class GzipAppendLog(AppendLog):
    """``AppendLog`` for a .csv.gz file: the header is the first gzip member and every
    ``append`` adds one more, so the file can still be cut back to a checkpointed offset."""

    def __init__(self, path: Path, columns: Sequence[str] = ROW_COLUMNS) -> None:
        self.path = path
        self.columns = tuple(columns)
        if not path.exists():
            self._write_new(gzip_member(header_line(self.columns)))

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

    def _write_new(self, data: bytes) -> None:
        fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.",
                                   suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, self.path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise

    def append(self, records: Sequence[Mapping[str, Any]]) -> None:
        data = gzip_member("".join(format_row(r, self.columns) for r in records))
        with self.path.open("ab") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())


def prepare_folder(root: Path, config_file: Path, finished_file: Path, wanted: Any,
                   kind: str, header: dict[str, Any], resume: bool) -> bool:
    """Create or check a resumable results folder of one ``kind`` ("run", "landscape").

    ``wanted`` is the normalised configuration a resume must match; ``header`` goes beside it
    into ``config_file`` of a new folder.  True if ``finished_file`` says the work there is
    done; ValueError (one line) for another configuration, an unfinished folder without
    ``resume``, or a non-empty folder that is not of this kind."""
    if config_file.exists():
        stored = read_json(config_file).get("config")
        if stored != wanted:
            diff = sorted(k for k in wanted if stored is None or stored.get(k) != wanted[k])
            raise ValueError(f"{root} holds a different {kind} configuration (differs in: "
                             f"{', '.join(diff) or 'format'}); choose another --out")
        if finished_file.exists():
            return True
        if not resume:
            raise ValueError(f"{root} holds an unfinished {kind} of this configuration; "
                             "add --resume to finish it")
        return False
    if root.exists() and any(root.iterdir()):
        raise ValueError(f"{root} exists and is not a tgpso {kind} folder; choose another --out")
    root.mkdir(parents=True, exist_ok=True)
    write_json(config_file, {**header, "config": wanted, "versions": versions()})
    return False
