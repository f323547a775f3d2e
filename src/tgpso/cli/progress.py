"""One overall progress display per long command, drawn by tqdm on stderr.

The experiments report plain data (``tgpso.experiments.progress.Progress``, or a bare
``(done, total)`` pair); ``overall_bar`` turns either into one display for the whole command:

- stderr is a terminal: a tqdm bar redrawn in place, evaluations done of the total, elapsed
  time, ETA and rate (both of this session: a resumed job starts at what it already holds),
  and as postfix the current run and its best reward (``rock/pso/seed3 best 0.4210``);
- stderr is not a terminal (a pipe, a file, a CI log): no carriage-return redraws, only one
  plain line as the job passes 25, 50, 75 and 100 %, in the bar's words without the bar;
- ``quiet``: nothing at all.

stdout is never touched, so tables and ``--json`` output stay as they were.  Wiring:

    with overall_bar(None, "compare", args.quiet) as bar:
        run_comparison(..., progress=bar.report)        # a Progress hook
    with overall_bar(total, "landscape", args.quiet) as bar:
        landscape(..., progress=bar.update_to)          # a (done, total) hook

The first report is the starting point (elapsed time and rate count from it), so a hook
reports once before its first batch, as the experiments' hooks do.
"""

from __future__ import annotations

import math
import sys
import time
from types import TracebackType
from typing import TYPE_CHECKING, Literal, TextIO

from tgpso.experiments.progress import Progress

if TYPE_CHECKING:  # tqdm takes ~0.1 s to import: only a command that shows a bar pays it
    from tqdm import tqdm

__all__ = ["OverallBar", "describe", "overall_bar"]

Mode = Literal["bar", "lines", "off"]
UNIT = "eval"
LINE_FORMAT = ("{desc}: {percentage:3.0f}% {n_fmt}/{total_fmt} evaluations "
               "[{elapsed}<{remaining}, {rate_fmt}{postfix}]")
"""A log line: what the bar says, without the bar."""
LINES = 4
"""Log lines per job: at 25, 50, 75 and 100 %."""


def describe(p: Progress) -> str:
    """The postfix of a report: the run's label and its best reward so far."""
    best = f"best {p.best_reward:.4f}" if math.isfinite(p.best_reward) else ""
    return " ".join(s for s in (p.label, best) if s)


class OverallBar:
    """A progress display over ``total`` work units (evaluations); see the module doc."""

    def __init__(self, total: int | None, desc: str, mode: Mode, file: TextIO) -> None:
        self.total = total
        self.desc = desc
        self.mode: Mode = mode
        self._file = file
        self._bar: tqdm | None = None
        self._started = False
        self._start_s = 0.0
        self._initial = 0
        self._lines_shown = 0

    def update_to(self, done: int, total: int | None = None, postfix: str = "") -> None:
        """``done`` units of ``total`` (None: the last total given) are finished; usable
        directly as a ``progress(done, total)`` callback."""
        if total is not None:
            self.total = total
        if self.mode == "bar":
            self._draw(done, postfix)
        elif self.mode == "lines":
            self._log(done, postfix)

    def report(self, p: Progress) -> None:
        """The experiments' ``Progress`` hook."""
        self.update_to(p.done, p.total, postfix=describe(p))

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> OverallBar:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def _draw(self, done: int, postfix: str) -> None:
        if self._bar is None:
            from tqdm import tqdm

            self._bar = tqdm(total=self.total, initial=done, desc=self.desc, unit=UNIT,
                             file=self._file, dynamic_ncols=True, leave=True,
                             postfix=postfix or None)
            return
        bar = self._bar
        if bar.total != self.total:
            bar.total = self.total
        bar.set_postfix_str(postfix, refresh=False)
        if done > bar.n:
            bar.update(done - bar.n)  # redraws at most every 0.1 s (tqdm's mininterval)
        elif done < bar.n:
            bar.n = done
            bar.refresh()

    def _log(self, done: int, postfix: str) -> None:
        now = time.monotonic()
        passed = LINES * done // self.total if self.total else 0
        if not self._started:  # the starting point: what a resume already holds is not news
            self._started, self._start_s, self._initial = True, now, done
            self._lines_shown = passed
            return
        if passed <= self._lines_shown:
            return
        from tqdm import tqdm

        self._lines_shown = passed
        line = tqdm.format_meter(done, self.total, now - self._start_s, prefix=self.desc,
                                 unit=UNIT, postfix=postfix, initial=self._initial,
                                 bar_format=LINE_FORMAT)
        self._file.write(line + "\n")
        self._file.flush()


def _is_terminal(file: TextIO) -> bool:
    try:
        return file.isatty()
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


def overall_bar(total: int | None, desc: str, quiet: bool = False, *,
                file: TextIO | None = None) -> OverallBar:
    """The display of one command: a tqdm bar on a terminal, a few plain lines elsewhere,
    nothing if ``quiet``.  ``total`` may be None when the first report brings it;
    ``file`` defaults to the current ``sys.stderr``."""
    stream = sys.stderr if file is None else file
    mode: Mode = "off" if quiet else "bar" if _is_terminal(stream) else "lines"
    return OverallBar(total, desc, mode, stream)
