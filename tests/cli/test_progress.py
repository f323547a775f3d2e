"""One overall progress display per long command: the experiments' hook counts the whole grid
(also on a resume), the display is a bar on a terminal, a few plain lines elsewhere, nothing
with --quiet, and never a byte on stdout."""

from __future__ import annotations

import io
import math
from pathlib import Path

import pytest

from tgpso.cli import main
from tgpso.cli.progress import describe, overall_bar
from tgpso.experiments.compare import CompareConfig, run_comparison
from tgpso.experiments.progress import Progress
from tgpso.ground import resolve_terrain

# the smallest grid with every kind of budget: the fixed gait (1), PSO (4) and NGO, whose
# iterations cost two evaluations per agent but whose budget is the same 4
GRID = ("--terrains", "rock", "--algorithms", "fixed,pso,ngo", "--seeds", "1",
        "--particles", "2", "--iterations", "2", "--workers", "1", "--no-figures")
TOTAL = 1 + 4 + 4


class Terminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self) -> bool:
        return True


class Interrupt(Exception):
    pass


def tiny_config() -> CompareConfig:
    return CompareConfig(terrains=(resolve_terrain("rock"),), algorithms=("fixed", "pso", "ngo"),
                         seeds=(0,), population=2, iterations=2)


@pytest.fixture(scope="module")
def sessions(tmp_path_factory: pytest.TempPathFactory) -> list[list[Progress]]:
    """The reports of three sessions of one grid: interrupted after PSO's first batch,
    resumed to the end, resumed again (nothing left to do)."""
    root = tmp_path_factory.mktemp("grid") / "compare"
    config = tiny_config()
    reports: list[list[Progress]] = [[], [], []]

    def interrupting(p: Progress) -> None:
        reports[0].append(p)
        if p.label == "rock/pso/seed0" and p.done == 1 + 2:  # checkpointed, then stopped
            raise Interrupt

    with pytest.raises(Interrupt):
        run_comparison(config, root, workers=1, progress=interrupting)
    for i in (1, 2):
        run_comparison(config, root, workers=1, resume=True, progress=reports[i].append)
    return reports


def test_the_total_is_every_run_budget() -> None:
    assert tiny_config().total_evaluations == TOTAL


def test_a_fresh_grid_starts_at_zero_and_counts_every_batch(
        sessions: list[list[Progress]]) -> None:
    first = sessions[0]
    assert first[0] == Progress(0, TOTAL)
    assert {p.total for p in first} == {TOTAL}
    done = [p.done for p in first]
    assert done == sorted(done)
    fixed = [p for p in first if p.label == "rock/fixed/seed0"]
    assert fixed[-1].done == 1 and math.isfinite(fixed[-1].best_reward)


def test_a_resume_starts_at_the_checkpointed_evaluations(
        sessions: list[list[Progress]]) -> None:
    second = sessions[1]
    assert second[0] == Progress(1 + 2, TOTAL)  # the fixed gait, PSO's checkpointed batch
    assert [p.done for p in second] == sorted(p.done for p in second)
    assert second[-1].done == TOTAL and second[-1].label == "rock/ngo/seed0"
    assert {p.label for p in second} >= {"rock/pso/seed0", "rock/ngo/seed0"}


def test_a_finished_grid_reports_done_from_the_start(sessions: list[list[Progress]]) -> None:
    third = sessions[2]
    assert third[0] == Progress(TOTAL, TOTAL)
    assert {p.done for p in third} == {TOTAL}


def test_describe_names_the_run_and_its_best_reward() -> None:
    assert describe(Progress(3, 9, "rock/pso/seed0", 0.73621)) == "rock/pso/seed0 best 0.7362"
    assert describe(Progress(0, 9)) == ""
    assert describe(Progress(0, 9, "cross-terrain")) == "cross-terrain"


def test_off_a_terminal_a_few_plain_lines() -> None:
    out = io.StringIO()
    with overall_bar(100, "compare", file=out) as bar:
        for done in range(101):
            bar.update_to(done, 100, postfix="rock/pso/seed0 best 0.5000")
    text = out.getvalue()
    assert "\r" not in text
    lines = text.splitlines()
    assert [line.split()[1] for line in lines] == ["25%", "50%", "75%", "100%"]
    assert lines[-1].startswith("compare: 100% 100/100 evaluations [")
    assert lines[-1].endswith("rock/pso/seed0 best 0.5000]")


def test_off_a_terminal_a_resume_does_not_repeat_what_was_done() -> None:
    out = io.StringIO()
    bar = overall_bar(None, "reproduce", file=out)
    for done in (60, 70, 80, 100):
        bar.update_to(done, 100)
    # one line past each quarter not yet passed at the start (60 %): at 80 and at 100 %
    assert [line.split()[1] for line in out.getvalue().splitlines()] == ["80%", "100%"]


def test_on_a_terminal_a_bar_redrawn_in_place() -> None:
    out = Terminal()
    with overall_bar(10, "landscape", file=out) as bar:
        for done in range(11):
            bar.update_to(done, 10)  # the (done, total) shape of a plain hook
    text = out.getvalue()
    assert text.startswith("\r") and text.count("\r") >= 2 and text.endswith("\n")
    assert "10/10" in text and "eval/s" in text


def test_the_bar_follows_a_total_that_grows() -> None:
    out = io.StringIO()
    bar = overall_bar(None, "reproduce", file=out)
    bar.report(Progress(0, 8))
    bar.report(Progress(8, 10, "cross-terrain"))  # more work than the first total said
    bar.update_to(10)
    assert bar.total == 10
    assert out.getvalue().splitlines()[-1].startswith("reproduce: 100% 10/10")


def test_quiet_shows_nothing_even_on_a_terminal() -> None:
    out = Terminal()
    with overall_bar(10, "compare", quiet=True, file=out) as bar:
        for done in range(11):
            bar.update_to(done, 10, postfix="x")
    assert out.getvalue() == ""


def test_compare_command_stderr_is_the_bar_and_stdout_is_untouched(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    out = str(tmp_path / "compare")
    assert main(["compare", *GRID, "--out", out]) == 0  # stderr here is not a terminal
    stdout, stderr = capsys.readouterr()
    assert "\r" not in stderr
    assert stderr.splitlines()[-1].startswith(f"compare: 100% {TOTAL}/{TOTAL} evaluations")
    assert stdout.startswith("wrote ") and stdout.count("\n") == 1

    assert main(["compare", *GRID, "--out", out, "--resume", "--quiet"]) == 0
    assert capsys.readouterr() == (stdout, "")

    terminal = Terminal()
    monkeypatch.setattr("sys.stderr", terminal)
    assert main(["compare", *GRID, "--out", out, "--resume"]) == 0
    assert capsys.readouterr().out == stdout
    assert "\r" in terminal.getvalue() and f"{TOTAL}/{TOTAL}" in terminal.getvalue()


def test_quiet_compare_writes_nothing_on_stderr(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["compare", "--terrains", "rock", "--algorithms", "fixed", "--seeds", "1",
            "--workers", "1", "--no-figures", "--out", str(tmp_path / "c"), "--quiet"]
    assert main(argv) == 0
    assert capsys.readouterr().err == ""
