"""Settings back from their JSON record: nested frozen dataclasses rebuilt field by field.

Results files record the evaluator settings as ``dataclasses.asdict`` JSON.  Reading them back
gives the very settings a run was made with (to render its gaits, say), or a clear error: a key
the dataclass does not have, a value of the wrong kind, or a derived field (``init=False``,
e.g. the protocol's version) that the rebuilt settings do not reproduce.  A key the record
lacks (added since it was written) takes today's default.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Mapping
from typing import Any, TypeVar

__all__ = ["dataclass_from_record"]

T = TypeVar("T")


def dataclass_from_record(cls: type[T], record: object, where: str = "settings") -> T:
    """``cls`` rebuilt from ``record`` (a mapping as ``dataclasses.asdict`` wrote it).

    ValueError (one line, naming the key) for an unknown key, a non-mapping where a dataclass
    is expected, a value the dataclass rejects, or a derived field that differs."""
    if not isinstance(record, Mapping):
        raise ValueError(f"{where}: expected an object, got {type(record).__name__}")
    fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    unknown = sorted(set(record) - set(fields))
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {', '.join(unknown)}")
    hints = typing.get_type_hints(cls)
    kwargs: dict[str, Any] = {}
    for name, f in fields.items():
        if name not in record or not f.init:
            continue
        value = record[name]
        kind = hints[name]
        if dataclasses.is_dataclass(kind) and isinstance(kind, type):
            value = dataclass_from_record(kind, value, f"{where}.{name}")
        elif typing.get_origin(kind) is tuple and isinstance(value, list):
            value = tuple(value)
        kwargs[name] = value
    try:
        built = cls(**kwargs)
    except (TypeError, ValueError) as exc:  # a dataclass's own check names itself
        message = str(exc)
        raise ValueError(message if ": " in message else f"{where}: {message}") from None
    for name, f in fields.items():
        if not f.init and name in record and getattr(built, name) != record[name]:
            raise ValueError(f"{where}.{name}: recorded {record[name]!r}, but these settings "
                             f"give {getattr(built, name)!r}")
    return built
