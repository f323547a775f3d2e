"""A resumable results folder: created with its configuration, or checked against it."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from tgpso.results.files import read_json_object, write_json

__all__ = ["prepare_folder"]


def prepare_folder(root: Path, config_file: Path, finished_file: Path, wanted: Any,
                   kind: str, header: Mapping[str, Any], resume: bool) -> bool:
    """Create or check a resumable results folder of one ``kind`` ("run", "landscape").

    ``wanted`` is the normalised configuration a resume must match; ``header`` (with the
    versions the results depend on) goes beside it into ``config_file`` of a new folder.  True
    if ``finished_file`` says the work there is done; ValueError (one line) for another
    configuration, an unfinished folder without ``resume``, or a non-empty folder that is not
    of this kind."""
    if config_file.exists():
        stored = read_json_object(config_file).get("config")
        if stored != wanted:
            diff = sorted(k for k in wanted if not isinstance(stored, dict)
                          or stored.get(k) != wanted[k])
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
    write_json(config_file, {**header, "config": wanted})
    return False
