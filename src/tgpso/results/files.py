"""Results files as text: JSON and CSV read with one-line errors, written atomically.

Every file is written whole or not at all (a synced temporary file beside it, then
``os.replace``), with the mode any other new file gets (``0o666`` less the umask: the
temporary file is created that way, not with ``mkstemp``'s private ``0o600``).  JSON is
``json_text``: sorted keys, one-space indent, non-finite floats as null, so a file's bytes are a
function of its content.  A file whose name ends in ``.gz`` is read as gzip (every member: a log
of appended members reads as one CSV).  Every problem reading a file is one ``ValueError`` line
naming the path.
"""

from __future__ import annotations

import csv
import gzip
import io
import json
import math
import os
import secrets
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "as_recorded",
    "csv_text",
    "gzip_member",
    "json_text",
    "read_csv",
    "read_csv_dicts",
    "read_csv_text",
    "read_json",
    "read_json_object",
    "to_jsonable",
    "write_atomic",
    "write_bytes_atomic",
    "write_json",
]

_NEW_FILE_MODE = 0o666
"""What ``open(path, "w")`` asks for; the umask takes its bits off as for every other file."""


def to_jsonable(value: Any) -> Any:
    """JSON-safe copy: non-finite floats become None, tuples lists, NumPy values Python's."""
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
    """The text of a results JSON file: sorted keys, indent 1, a final newline."""
    return json.dumps(to_jsonable(obj), indent=1, sort_keys=True, allow_nan=False) + "\n"


def as_recorded(obj: Any) -> Any:
    """``obj`` as a results JSON file gives it back (tuples as lists, non-finite as None): what
    a stored configuration is compared with."""
    return json.loads(json_text(obj))


def _temporary(path: Path) -> tuple[int, Path]:
    """A new file beside ``path`` (hidden, unique), opened for writing with the usual mode."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    while True:
        tmp = path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp"
        try:
            return os.open(tmp, flags, _NEW_FILE_MODE), tmp
        except FileExistsError:  # another writer's name: draw again
            continue


def write_bytes_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` via a synced temporary file and a rename (never half a file)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = _temporary(path)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_atomic(path: Path, text: str) -> None:
    """``write_bytes_atomic`` of ``text`` in UTF-8."""
    write_bytes_atomic(path, text.encode("utf-8"))


def write_json(path: Path, obj: Any) -> None:
    """``obj`` as ``json_text``, written atomically."""
    write_atomic(path, json_text(obj))


def gzip_member(text: str) -> bytes:
    """``text`` as one deterministic gzip member (no file name, no timestamp)."""
    buf = io.BytesIO()
    with gzip.GzipFile(filename="", mode="wb", fileobj=buf, mtime=0, compresslevel=9) as gz:
        gz.write(text.encode("utf-8"))
    return buf.getvalue()


def _why(exc: BaseException) -> str:
    return getattr(exc, "strerror", None) or str(exc)


def read_json(path: Path) -> Any:
    """The content of a JSON file; ValueError (one line, naming the path) if it cannot be."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ValueError(f"{path}: missing file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: not readable JSON ({_why(exc)})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not readable JSON ({exc.msg} at line {exc.lineno})") from None


def read_json_object(path: Path) -> dict[str, Any]:
    """``read_json`` of a file that must hold a JSON object."""
    data = read_json(path)
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a JSON object, found {type(data).__name__}")
    return data


def csv_text(columns: Sequence[str], rows: Sequence[Sequence[Any]],
             lineterminator: str = "\n") -> str:
    """A CSV file's text: the header ``columns``, then ``rows`` (cells as given, via str)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator=lineterminator)
    writer.writerow(columns)
    writer.writerows(rows)
    return buf.getvalue()


def _text(path: Path) -> str:
    if not path.is_file():
        raise ValueError(f"{path}: missing file")
    try:
        if path.suffix == ".gz":
            return gzip.decompress(path.read_bytes()).decode("utf-8")
        with path.open(encoding="utf-8", newline="") as fh:  # quoted newlines kept as written
            return fh.read()
    except (OSError, EOFError, UnicodeDecodeError) as exc:
        what = "a readable gzip-compressed CSV" if path.suffix == ".gz" else "readable CSV"
        raise ValueError(f"{path}: not {what} ({_why(exc)})") from None


def read_csv_text(path: Path) -> str:
    """The text of a CSV file (gunzipped if its name ends in .gz), newlines as written."""
    return _text(Path(path))


def read_csv(path: Path) -> list[list[str]]:
    """Every line of a CSV file (gzip if its name ends in .gz) as a list of cells, the header
    first; ValueError (one line, naming the path) if it cannot be read."""
    path = Path(path)
    text = _text(path)
    try:
        return list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise ValueError(f"{path}: not readable CSV ({exc})") from None


def read_csv_dicts(path: Path, required: Sequence[str] = ()) -> list[dict[str, str]]:
    """The rows of a CSV file by its header; ValueError when it has no rows or lacks a
    ``required`` column."""
    path = Path(path)
    text = _text(path)
    try:
        rows = list(csv.DictReader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise ValueError(f"{path}: not readable CSV ({exc})") from None
    missing = [c for c in required if rows and c not in rows[0]]
    if not rows or missing:
        raise ValueError(f"{path}: " + (f"missing column(s) {', '.join(missing)}" if missing
                                        else "no rows"))
    return rows
