"""Results folders: their layout, how to tell their kind, and reading and writing their files.

The one place that knows where an optimize, compare, reproduce, landscape or course folder keeps
what (``layout``), reads and writes JSON and CSV (``files``: one-line errors, atomic writes, the
usual file mode), keeps evaluation logs (``rows``), creates or checks a resumable folder
(``resume``) and reads a finished run back (``runs``).  It imports nothing of tgpso: the layers
above (``analysis``, ``render``, ``control``, ``experiments``, ``cli``) read and write through
it, with their own schemas.
"""

from tgpso.results.files import (
    csv_text,
    json_text,
    read_csv,
    read_csv_dicts,
    read_json,
    read_json_object,
    to_jsonable,
    write_atomic,
    write_json,
)

__all__ = [
    "csv_text",
    "json_text",
    "read_csv",
    "read_csv_dicts",
    "read_json",
    "read_json_object",
    "to_jsonable",
    "write_atomic",
    "write_json",
]
