"""Output paths checked before any work: a command that would fail to write its file or
folder after minutes of simulation says so at once, in one line (``UsageError``, exit 2)."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from tgpso.cli.common import UsageError

__all__ = ["check_out_file", "check_out_folder"]


def _first_existing(path: Path) -> Path:
    """``path`` or its nearest ancestor that exists (a relative path ends at ``.``)."""
    while not (path.exists() or path.is_symlink()) and path != path.parent:
        path = path.parent
    return path


def _refusal(path: Path, folder: bool, make_parents: bool) -> str | None:
    """Why ``path`` cannot be written (as a folder if ``folder``, else a file), or None."""
    existing = _first_existing(path)
    if existing == path:
        if folder and not path.is_dir():
            return f"{path} exists and is not a folder"
        if not folder and path.is_dir():
            return f"{path} is a folder; give a file name"
        if not os.access(path, os.W_OK | (os.X_OK if folder else 0)):
            return f"{path} is not writable"
        return None
    if not existing.is_dir():
        return f"cannot write {path}: {existing} is a file, not a folder"
    if not make_parents and existing != path.parent:
        return f"folder {path.parent} does not exist"
    if not os.access(existing, os.W_OK | os.X_OK):
        return f"cannot write {path}: folder {existing} is not writable"
    return None


def check_out_file(path: str | os.PathLike[str] | None, flag: str, *,
                   suffixes: Sequence[str] = (), make_parents: bool = True) -> None:
    """Refuse (UsageError naming ``flag``) a file that cannot be written: under a file, a
    folder itself, unwritable, or (with ``suffixes``) of another kind.  ``make_parents``:
    the writer creates missing folders (else the file's folder must exist).  None: no file."""
    if path is None:
        return
    target = Path(path)
    if suffixes and target.suffix.lower() not in suffixes:
        raise UsageError(f"{flag}: {target} must end in {' or '.join(suffixes)}")
    why = _refusal(target, folder=False, make_parents=make_parents)
    if why:
        raise UsageError(f"{flag}: {why}")


def check_out_folder(path: str | os.PathLike[str] | None, flag: str) -> None:
    """Refuse (UsageError naming ``flag``) a folder that cannot be made or written in: a file,
    under a file, or unwritable.  Missing folders are fine (the writers make them)."""
    if path is None:
        return
    why = _refusal(Path(path), folder=True, make_parents=True)
    if why:
        raise UsageError(f"{flag}: {why}")
