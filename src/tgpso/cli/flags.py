"""Errors that name the flag the user typed: the settings classes keep their ranges and say
what is wrong; these helpers say which flag it came from (``UsageError``, exit 2)."""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable, Mapping
from typing import Any, TypeVar

from tgpso.cli.common import UsageError

__all__ = ["at_least", "check_sim_flags", "check_time_step", "from_flags"]

T = TypeVar("T")
_WHO = re.compile(r"^[\w .-]+?: ")  # "render: ", "physics: ", "gwo optimizer: "


def at_least(value: int, minimum: int, flag: str) -> None:
    """Refuse a count below ``minimum``, naming ``flag``."""
    if value < minimum:
        raise UsageError(f"{flag} must be >= {minimum}, got {value}")


def check_time_step(dt_s: float, flag: str = "--dt") -> Any:
    """PhysicsSettings of time step ``dt_s`` (s), or a UsageError naming ``flag``."""
    from tgpso.model.scene import PhysicsSettings

    return from_flags(PhysicsSettings, {"timestep_s": flag}, timestep_s=dt_s)


def check_sim_flags(args: Any) -> None:
    """The shared simulation options' values (``--dt``, ``--walk-s``), each named if bad."""
    from tgpso.tasks.protocol import Protocol

    check_time_step(args.dt)
    from_flags(Protocol, {"walk_s": "--walk-s"}, walk_s=args.walk_s)


def _named(message: str, flag: str) -> str:
    return f"{flag}: {_WHO.sub('', message, count=1)}"


def from_flags(make: Callable[..., T], flags: Mapping[str, str], *,
               base: Mapping[str, Any] | None = None, **values: Any) -> T:
    """``make(**base, **values)``; its ValueError becomes a UsageError naming the flags
    (``flags``: keyword -> flag) of the values it is about, so the class that owns a range
    keeps the one statement of it.  A value is blamed if putting back its default (``make``'s
    own) clears the error, else the first value that fails among defaults."""
    fixed = dict(base or {})
    try:
        return make(**fixed, **values)
    except ValueError as exc:
        whole = str(exc)
    make(**fixed)  # fails too: the error is not about these values, and says so itself
    defaults = {k: p.default for k, p in inspect.signature(make).parameters.items()
                if p.default is not inspect.Parameter.empty}
    blamed = [k for k in values if k in defaults
              and _succeeds(make, {**fixed, **values, k: defaults[k]})]
    if blamed:
        raise UsageError(_named(whole, "/".join(dict.fromkeys(flags[k] for k in blamed))))
    for key, value in values.items():  # several bad values: the first one on its own
        try:
            make(**fixed, **{key: value})
        except ValueError as exc:
            raise UsageError(_named(str(exc), flags[key])) from None
    raise UsageError(_named(whole, "/".join(dict.fromkeys(flags.values()))))


def _succeeds(make: Callable[..., Any], kwargs: Mapping[str, Any]) -> bool:
    try:
        make(**kwargs)
    except ValueError:
        return False
    return True
