"""What a new user meets first: usage without a command, help for every command and flag,
negative numbers as values, unwritable outputs refused before any work, flags named in errors."""

from __future__ import annotations

import argparse

import pytest

from tgpso.cli import COMMANDS, build_parser, main


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code: int, err: str) -> str:
    """The stderr of a refused command: exactly one line, no traceback; returns it."""
    assert code == 2, err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("tgpso: error: ")
    return lines[0]


def _commands() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(sub.choices)


def test_bare_tgpso_prints_the_usage_and_every_command(capsys: pytest.CaptureFixture[str]
                                                       ) -> None:
    code, out, err = run(capsys)
    assert code == 2 and out == ""
    assert err.startswith("usage: tgpso")
    for name in COMMANDS:
        assert f"\n  {name} " in err


def test_every_command_describes_itself_in_the_command_list(
        capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    listed = {line.split()[0]: line.split(maxsplit=1)[1:]
              for line in out.split("commands:\n", 1)[1].splitlines()
              if line.startswith("  ") and line.split()[0] in COMMANDS}
    assert sorted(listed) == sorted(COMMANDS)
    assert all(listed.values()), listed  # a description on the command's own line


def test_every_command_and_flag_has_help() -> None:
    commands = _commands()
    assert sorted(commands) == sorted(COMMANDS)
    for name, parser in commands.items():
        assert parser.description and len(parser.description) > 20, name
        for action in parser._actions:
            assert action.help and action.help != argparse.SUPPRESS, (name, action.dest)
