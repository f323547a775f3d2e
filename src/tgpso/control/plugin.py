"""A user's controller named on the command line: ``module:Name`` or ``path/to/file.py:Name``.

``load_controller(spec)`` imports the module (a dotted name on ``sys.path`` or the current
folder, or a Python file), takes ``Name`` from it (a class, or any callable), calls it with no
arguments and checks that what it made implements ``tgpso.control.Controller`` (``reset()``,
``decide()``, ``log``).  Every problem is one ValueError line naming the spec.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys
from pathlib import Path
from types import ModuleType

from tgpso.control.protocol import Controller, error_line, missing_members

__all__ = ["is_controller_spec", "load_controller"]


def is_controller_spec(text: str) -> bool:
    """Whether ``text`` reads as ``module:Name`` (a Windows drive letter is not a module)."""
    module, sep, name = text.rpartition(":")
    return bool(sep and module and name and len(module) > 1)


def _module(module: str, spec: str) -> ModuleType:
    try:
        if module.endswith(".py"):
            path = Path(module)
            if not path.is_file():
                raise ValueError(f"--strategy {spec}: no file {module}")
            found = importlib.util.spec_from_file_location(path.stem, path)
            if found is None or found.loader is None:
                raise ValueError(f"--strategy {spec}: cannot load {module} as Python")
            loaded = importlib.util.module_from_spec(found)
            sys.modules[found.name] = loaded  # dataclasses and pickling look modules up
            found.loader.exec_module(loaded)
            return loaded
        here = os.getcwd()
        added = here not in sys.path
        if added:  # like `python -m`: the current folder's modules are found
            sys.path.insert(0, here)
        try:
            return importlib.import_module(module)
        finally:
            if added:
                sys.path.remove(here)
    except ValueError:
        raise
    except ModuleNotFoundError as exc:
        raise ValueError(f"--strategy {spec}: no module {exc.name or module}") from None
    except Exception as exc:
        raise ValueError(f"--strategy {spec}: importing {module} failed: {error_line(exc)}"
                         ) from None


def load_controller(spec: str) -> Controller:
    """The controller ``spec`` (``module:Name``) names, made with no arguments."""
    if not is_controller_spec(spec):
        raise ValueError(f"--strategy {spec}: expected module:Name or path/to/file.py:Name")
    module, _, name = spec.rpartition(":")
    found = getattr(_module(module, spec), name, None)
    if found is None:
        raise ValueError(f"--strategy {spec}: {module} has no {name}")
    if not callable(found):
        raise ValueError(f"--strategy {spec}: {name} is not a class or a callable")
    try:
        controller = found()
    except Exception as exc:
        raise ValueError(f"--strategy {spec}: {name}() failed (it is called with no "
                         f"arguments): {error_line(exc)}") from None
    missing = missing_members(controller)
    if missing:
        raise ValueError(f"--strategy {spec}: {name} does not implement tgpso.control."
                         f"Controller: it has no {', '.join(missing)}")
    return controller  # type: ignore[no-any-return]
