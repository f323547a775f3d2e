"""A user's controller named as module:Name or file.py:Name: loaded, or one clear line."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from tgpso.control.plugin import is_controller_spec, load_controller
from tgpso.control.protocol import Controller

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "controllers" / "slow_on_soft.py"

GOOD = """
from tgpso.control import Decision


class Mine:
    def __init__(self):
        self.log = []

    def reset(self, context):
        self.log = []

    def decide(self, sensed, time_s):
        return None


class NoDecide:
    log = ()

    def reset(self, context):
        pass


class NeedsArgs:
    def __init__(self, speed):
        pass


def make():
    return Mine()


VALUE = 3
"""


@pytest.fixture
def user_module(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    path = tmp_path / "my_ctl.py"
    path.write_text(GOOD)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delitem(sys.modules, "my_ctl", raising=False)
    return path


def test_a_file_or_a_module_in_the_current_folder(user_module: Path) -> None:
    assert isinstance(load_controller(f"{user_module}:Mine"), Controller)
    assert isinstance(load_controller("my_ctl:Mine"), Controller)
    assert isinstance(load_controller("my_ctl:make"), Controller)  # a factory serves too
    assert "my_ctl" in sys.modules and str(user_module.parent) not in sys.path


def test_the_example_loads() -> None:
    c = load_controller(f"{EXAMPLE}:SlowOnSoft")
    assert type(c).__name__ == "SlowOnSoft" and c.log == []


@pytest.mark.parametrize(("spec", "message"), [
    ("no_such_module_xyz:Mine", "no module no_such_module_xyz"),
    ("nowhere/ctl.py:Mine", "no file nowhere/ctl.py"),
    ("my_ctl:Nope", "my_ctl has no Nope"),
    ("my_ctl:VALUE", "VALUE is not a class or a callable"),
    ("my_ctl:NoDecide", "does not implement tgpso.control.Controller: it has no decide()"),
    ("my_ctl:NeedsArgs", "NeedsArgs() failed (it is called with no arguments): TypeError"),
    ("my_ctl", "expected module:Name"),
    ("my_ctl:", "expected module:Name"),
])
def test_bad_specs_are_one_line(user_module: Path, spec: str, message: str) -> None:
    with pytest.raises(ValueError) as info:
        load_controller(spec)
    text = str(info.value)
    assert message in text and "\n" not in text and text.startswith(f"--strategy {spec}")


def test_a_module_that_fails_to_import(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "bad_ctl.py").write_text("raise RuntimeError('no config\\nsecond line')\n")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match=r"importing bad_ctl failed: RuntimeError: no config$"):
        load_controller("bad_ctl:X")


def test_what_reads_as_a_spec() -> None:
    assert is_controller_spec("pkg.mod:Cls") and is_controller_spec("a/b.py:Cls")
    assert not is_controller_spec("adaptive") and not is_controller_spec("C:table")
