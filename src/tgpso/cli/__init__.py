"""Command-line interface: thin parse -> settings -> call.  Each sub-command lives in its own
module with ``register(subparsers)``; bad input raises ``UsageError`` (or ``ValueError``) and
becomes one line on stderr with exit status 2, never a traceback.  Workers that cannot finish
(a pool that keeps dying, a Ray cluster lost) are one line too, with exit status 1."""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from typing import NoReturn

from tgpso import __version__
from tgpso.cli.common import UsageError

__all__ = ["COMMANDS", "UsageError", "build_parser", "main"]

COMMANDS = (
    "evaluate", "model", "terrains", "calibrate", "bench", "optimize", "compare", "reproduce",
    "report", "bevameter", "course", "render", "landscape", "convergence", "sensitivity",
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # argparse's own errors: one line, exit 2
        raise UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="tgpso", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"tgpso {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"tgpso.cli.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    video = argv[:1] == ["course"] and any(a.startswith("--video") for a in argv)
    if argv[:1] == ["render"] or video:  # MuJoCo fixes its GL backend when first imported
        from tgpso.cli.render import prepare_gl

        prepare_gl()
    try:
        args = build_parser().parse_args(argv)
        return int(args.handler(args) or 0)
    except (UsageError, ValueError) as exc:
        print(f"tgpso: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("tgpso: interrupted", file=sys.stderr)
        return 130
    except RuntimeError as exc:
        executors = sys.modules.get("tgpso.experiments.executors")  # not loaded: not theirs
        if executors is None or not isinstance(exc, executors.ExecutorError):
            raise
        print(f"tgpso: error: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # the reader (e.g. `head`) left: stop quietly
        sys.stdout = open(os.devnull, "w")
        return 0


if __name__ == "__main__":
    sys.exit(main())
