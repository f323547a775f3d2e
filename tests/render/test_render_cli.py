"""`tgpso render` end to end: files from --terrain, --run and --compare; bad input exits 2 with
one line (never a traceback), before anything is simulated."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tgpso.cli import main

REPO = Path(__file__).resolve().parents[2]
QUICK = REPO / "docs" / "results" / "quick"


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(("args", "message"), [
    (["--size", "641x360"], "even"),
    (["--size", "big"], "WIDTHxHEIGHT"),
    (["--size", "8x8"], "16"),
    (["--fps", "0"], "fps"),
    (["--fps", "x"], "invalid int"),
    (["--camera", "zoom"], "unknown camera"),
    (["--seconds", "0"], "--seconds"),
    (["--out", "walk.avi"], "cannot write '.avi'"),
    (["--out", "walk"], "cannot write"),
    (["--gait", "0.1,0.2"], "--gait"),
    (["--terrain", "moon-cheese"], "unknown terrain"),
    (["--run", "/nonexistent/run"], "not a folder"),
    (["--compare", "/nonexistent"], "compare.json"),
    (["--run", "a", "--compare", "b"], "not allowed with"),
    (["--method", "tgpso"], "--method goes with --compare"),
    (["--compare", str(QUICK), "--dt", "0.0005"], "simulation options go with --terrain"),
    (["--thresholds", "nowhere.json"], "nowhere.json"),
    (["--compare", str(QUICK), "--method", "magic"], "no method 'magic'"),
])
def test_bad_arguments_exit_2_with_one_line(capsys: pytest.CaptureFixture[str],
                                            args: list[str], message: str) -> None:
    base = {"--terrain": "rock", "--out": "walk.mp4"}
    argv = ["render"]
    for key, value in base.items():
        if key not in args and not (key == "--terrain" and ("--run" in args or
                                                            "--compare" in args)):
            argv += [key, value]
    code, out, err = run(capsys, *argv, *args)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("tgpso: error: ") and message in err


def test_missing_extra_and_missing_gl_exit_2(capsys: pytest.CaptureFixture[str],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    code, _, err = run(capsys, "render", "--terrain", "rock", "--out", "w.mp4")
    assert code == 2 and "pip install 'tgpso[video]'" in err and err.count("\n") == 1
    import tgpso.cli.render as cli_render

    monkeypatch.setattr(cli_render, "_GL_ERROR", ["no offscreen OpenGL found: install EGL"])
    code, _, err = run(capsys, "render", "--terrain", "rock", "--out", "w.gif")
    assert code == 2 and err == "tgpso: error: no offscreen OpenGL found: install EGL\n"


def test_no_gl_stack_names_the_fix(monkeypatch: pytest.MonkeyPatch) -> None:
    from tgpso.render import gl

    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    monkeypatch.setattr(gl.ctypes.util, "find_library", lambda name: None)
    with pytest.raises(gl.GLUnavailableError, match="apt-get install"):
        gl.select_backend()
    monkeypatch.setenv("MUJOCO_GL", "vulkan")
    with pytest.raises(gl.GLUnavailableError, match="not one of"):
        gl.select_backend()


def test_render_a_gait(gl: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "walk.gif"
    code, text, _ = run(capsys, "render", "--terrain", "rock", "--gait", "0.2,0.05,1.5",
                        "--out", str(out), "--seconds", "0.5", "--size", "96x54", "--fps", "8")
    assert code == 0 and out.is_file()
    assert "4 frame(s) of 96x54 px at 8 fps" in text


def _fake_run(root: Path, terrain: str = "rock") -> Path:
    root.mkdir()
    best = {"step_length_m": 0.25, "step_height_m": 0.03, "step_frequency_hz": 1.6,
            "reward": 0.8}
    (root / "result.json").write_text(json.dumps({"algorithm": "tgpso", "terrain": terrain,
                                                  "seed": 3, "best": best}))
    (root / "config.json").write_text(json.dumps({"terrain": terrain, "config": {}}))
    return root


def test_render_the_best_of_a_run(gl: str, capsys: pytest.CaptureFixture[str],
                                  tmp_path: Path) -> None:
    from tgpso.render.sources import run_source

    source = run_source(_fake_run(tmp_path / "run"))
    assert source.label == "tgpso seed 3 best" and source.gait.step_frequency_hz == 1.6
    out = tmp_path / "best.png"
    code, text, _ = run(capsys, "render", "--run", str(tmp_path / "run"), "--out", str(out),
                        "--seconds", "0.5", "--size", "64x36", "--strip", "3")
    assert code == 0 and out.is_file()
    assert "a strip of 3 frame(s) side by side, 192x36 px (each 64x36), from 0 to" in text
    assert "fps" not in text  # a still has no frame rate
    code, _, err = run(capsys, "render", "--run", str(_fake_run(tmp_path / "r2", "my-soil")),
                       "--out", str(out))
    assert code == 2 and "not a preset" in err


def test_compare_sources_from_committed_results() -> None:
    from tgpso.render.sources import compare_sources

    sources = compare_sources(QUICK, "sand")
    meta = json.loads((QUICK / "compare.json").read_text())
    assert [s.label.split()[0] for s in sources] == ["fixed", *meta["algorithms"][1:]]
    assert [s.algorithm for s in sources] == meta["algorithms"]
    assert sources[0].gait.as_tuple() == (0.18, 0.07, 1.0)
    assert all(s.terrain.name == "sand" for s in sources)
    rewards = [s.reward for s in sources]
    assert all(r is not None and r > rewards[0] for r in rewards[1:])  # every best beats fixed
    with pytest.raises(ValueError, match="no terrain 'mud'"):
        compare_sources(QUICK, "mud")


@pytest.mark.slow
def test_compare_renders_one_tiled_video(gl: str, capsys: pytest.CaptureFixture[str],
                                         tmp_path: Path) -> None:
    out = tmp_path / "methods.gif"
    code, text, _ = run(capsys, "render", "--compare", str(QUICK), "--out", str(out),
                        "--seconds", "0.4", "--size", "64x36", "--fps", "5")
    assert code == 0 and "2 frame(s) of 192x108 px" in text  # 9 methods in 3 x 3


@pytest.mark.slow
def test_the_command_renders_without_a_display(tmp_path: Path) -> None:
    """A fresh process, no DISPLAY, MUJOCO_GL unset: the command picks a headless backend."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY",
                                                            "MUJOCO_GL", "PYOPENGL_PLATFORM")}
    out = tmp_path / "walk.mp4"
    done = subprocess.run([sys.executable, "-m", "tgpso.cli", "render", "--terrain",
                           "dry-sand", "--out", str(out), "--seconds", "1", "--size", "96x54",
                           "--fps", "10"], env=env, capture_output=True, text=True,
                          timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    assert out.stat().st_size > 1000


def test_a_folder_is_walked_with_the_settings_it_recorded() -> None:
    import dataclasses

    from tgpso.render.sources import _recorded_settings
    from tgpso.tasks import EvaluatorSettings
    from tgpso.terrain.thresholds import SOIL_THRESHOLDS

    soil = EvaluatorSettings(thresholds=SOIL_THRESHOLDS)
    recorded = json.loads(json.dumps(dataclasses.asdict(soil)))
    assert _recorded_settings(recorded) == (soil, "")
    assert _recorded_settings(None) == (EvaluatorSettings(), "")
    recorded["renamed_since"] = 1
    settings, note = _recorded_settings(recorded)
    assert settings == EvaluatorSettings() and "renamed_since" in note


def test_a_course_video_is_rendered(gl: str, tmp_path: Path,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    """`tgpso course --video`: the walk across two patches, with the course's captions."""
    from PIL import Image, ImageSequence

    from tgpso.cli import main

    out = tmp_path / "course.gif"
    code = main(["course", "--course", "rock:0.3,dry-sand:0.3", "--max-time-s", "1.5",
                 "--video", str(out)])
    assert code == 0, capsys.readouterr().err
    with Image.open(out) as gif:
        frames = np.array([np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(gif)])
    assert frames.shape[1:3] == (360, 640) and frames.shape[0] >= 30
    assert frames[0].std() > 5 and np.abs(frames[-1].astype(int) - frames[0]).mean() > 0.5
