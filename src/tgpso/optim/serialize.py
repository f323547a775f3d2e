"""JSON-safe encoding of optimizer state: plain lists, floats, ints and strings only.

Floats survive ``json.dumps``/``json.loads`` exactly (Python writes the shortest repr that reads
back to the same double).  Non-finite floats are not JSON, so they are written as the strings
``"inf"``, ``"-inf"`` and ``"nan"``; checkpoints therefore pass ``json.dumps(...,
allow_nan=False)``.
"""

from __future__ import annotations

import hashlib
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


def _encode(value: Any) -> Any:
    if isinstance(value, list):
        return [_encode(v) for v in value]
    v = float(value)
    return v if math.isfinite(v) else repr(v)


def _decode(value: Any) -> Any:
    if isinstance(value, list):
        return [_decode(v) for v in value]
    return float(value)  # float("inf") / float("-inf") / float("nan") read the strings back


def encode_floats(values: ArrayLike) -> Any:
    """A float array (any shape) or scalar as nested lists of JSON-safe numbers."""
    return _encode(np.asarray(values, dtype=float).tolist())


def decode_floats(values: Any) -> NDArray[np.float64]:
    """Inverse of ``encode_floats``."""
    return np.asarray(_decode(values), dtype=float)


def encode_optional(values: ArrayLike | None) -> Any:
    return None if values is None else encode_floats(values)


def decode_optional(values: Any) -> NDArray[np.float64] | None:
    return None if values is None else decode_floats(values)


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def rng_state(rng: np.random.Generator) -> dict[str, Any]:
    """The generator's ``bit_generator.state`` with NumPy values turned into plain Python."""
    return _plain(rng.bit_generator.state)


def set_rng_state(rng: np.random.Generator, state: dict[str, Any]) -> None:
    """Restore ``rng`` in place; its bit generator must be of the recorded kind."""
    kind = type(rng.bit_generator).__name__
    if state.get("bit_generator") != kind:
        raise ValueError(
            f"state: recorded generator is {state.get('bit_generator')!r}, this one is {kind!r}"
        )
    restored = dict(state)
    inner = restored.get("state")
    if isinstance(inner, dict):  # MT19937 keeps a uint32 key array; PCG64 only ints
        restored["state"] = {
            k: (np.asarray(v, dtype=np.uint32) if k == "key" else v) for k, v in inner.items()
        }
    rng.bit_generator.state = restored


def digest(previous: str, array: ArrayLike) -> str:
    """Chain a SHA-256 digest over successive arrays (detects a replay that diverges)."""
    h = hashlib.sha256(previous.encode())
    h.update(np.ascontiguousarray(np.asarray(array, dtype=float)).tobytes())
    return h.hexdigest()
