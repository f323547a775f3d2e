"""`tgpso course` end to end: JSON keys, the figure, and one-line errors with exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tgpso.cli import main

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "controllers" / "slow_on_soft.py"


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_plot_and_comparison(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    png = tmp_path / "c.png"
    code, out, _ = run(capsys, "course", "--course", "rock:0.8,clay:0.8", "--json",
                       "--plot", str(png), "--compare", "--max-time-s", "15")
    assert code == 0
    rec = json.loads(out)
    for key in ("time_s", "distance_m", "cot", "fell", "classification_accuracy", "segments",
                "gait_table", "thresholds", "comparison", "versions"):
        assert key in rec
    assert rec["gait_table"]["source"].startswith("built-in Table 1")
    assert rec["thresholds"]["source"].startswith("robot estimate, Table 1")
    assert [r["strategy"] for r in rec["comparison"]] == [
        "adaptive", "fixed", "rock-optimum", "sand-optimum", "clay-optimum"]
    assert png.stat().st_size > 10_000


def test_text_output(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "course", "--course", "rock:0.5", "--strategy", "fixed",
                       "--sensing", "oracle", "--max-time-s", "6")
    assert code == 0
    assert "strategy fixed, sensing oracle" in out and "detected" in out


@pytest.mark.parametrize(("argv", "message"), [
    (["--course", "rock:4,sand"], "not TERRAIN:LENGTH_M"),
    (["--course", "basalt:4"], "unknown terrain"),
    (["--course", "rock:0"], "positive length"),
    (["--course", "rock:-1"], "positive length"),
    (["--course", "rock:1", "--strategy", "fast"], "--strategy"),
    (["--course", "rock:1", "--strategy", "no_such_pkg_q.ctl:Mine"], "no module no_such_pkg_q"),
    (["--course", "rock:1", "--strategy", f"{EXAMPLE}:Missing"], "has no Missing"),
    (["--course", "rock:1", "--strategy", f"{EXAMPLE}:FIRM_GAIT"],
     "FIRM_GAIT is not a class or a callable"),
    (["--course", "rock:1", "--strategy", "tgpso.control.gait_table:GaitTable"],
     "GaitTable() failed"),
    (["--course", "rock:1", "--strategy", "collections:OrderedDict"],
     "it has no reset(), decide(), log"),
    (["--course", "rock:1", "--strategy", f"{EXAMPLE}:SlowOnSoft", "--sensing", "oracle"],
     "--sensing sets the built-in"),
    (["--course", "rock:1", "--strategy", f"{EXAMPLE}:SlowOnSoft", "--confirm", "2"],
     "only to the --compare rivals"),
    (["--course", "rock:1", "--strategy", f"{EXAMPLE}:SlowOnSoft", "--plot", "x.png"],
     "--plot draws the sensed sinkage"),
    (["--course", "rock:1", "--strategy", "fixed", "--gaits", "x"], "--gaits needs"),
    (["--course", "rock:1", "--gaits", "/nonexistent"], "not a folder"),
    (["--course", "rock:1", "--confirm", "0"], "--confirm"),
    (["--course", "rock:1", "--thresholds", "mine"], "--thresholds"),
    (["--course", "rock:1", "--thresholds", "true-soil"], "use auto, estimate-table1"),
    (["--course", "rock:1", "--video", "out.txt"], "out.txt"),
    (["--course", "rock:1", "--video", "o.gif", "--video-size", "33x10"], "even"),
    (["--course", "rock:1", "--video", "o.gif", "--video-fps", "0"], "fps"),
    (["--course", "rock:1", "--level-below-deg", "2"], "needs --slope-sensing"),
    (["--course", "rock:1", "--gait-family", "gallop"], "--gait-family: unknown 'gallop'"),
    (["--course", "rock:1", "--strategy", f"{EXAMPLE}:SlowOnSoft", "--gait-family", "wave"],
     "only to the --compare rivals"),
    (["--course", "rock:1", "--slope-sensing", "--level-below-deg", "-1"], ">= 0"),
    (["--course", "rock:1", "--slope-sensing", "--level-below-deg", "nan"], ">= 0"),
    (["--course", "rock:1", "--strategy", f"{EXAMPLE}:SlowOnSoft", "--slope-sensing"],
     "only to the --compare rivals"),
])
def test_bad_input_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str],
                                          argv: list[str], message: str) -> None:
    code, out, err = run(capsys, "course", *argv)
    assert code == 2 and out == ""
    assert message in err and err.count("\n") == 1


def test_a_gait_table_missing_a_class(capsys: pytest.CaptureFixture[str],
                                      tmp_path: Path) -> None:
    table = tmp_path / "g.toml"
    table.write_text("[rock]\nstep_length_m = 0.2\nstep_height_m = 0.05\n"
                     "step_frequency_hz = 1.0\n")
    code, _, err = run(capsys, "course", "--course", "rock:1", "--strategy", str(table))
    assert code == 2 and "missing class sand, clay" in err and err.count("\n") == 1


def test_video_calls_the_render_module_with_frames_and_captions(
        capsys: pytest.CaptureFixture[str], tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch) -> None:
    import importlib.machinery
    import sys
    import types

    calls: list[dict] = []

    def write_video(model: object, qpos: object, path: str, **kw: object) -> None:
        calls.append({"model": model, "qpos": qpos, "path": path, **kw})

    render = types.ModuleType("tgpso.render")
    render.__spec__ = importlib.machinery.ModuleSpec("tgpso.render", None)
    video = types.ModuleType("tgpso.render.video")
    video.write_video = write_video  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "tgpso.render", render)
    monkeypatch.setitem(sys.modules, "tgpso.render.video", video)
    out = tmp_path / "walk.mp4"
    code, _, err = run(capsys, "course", "--course", "rock:0.4", "--max-time-s", "4",
                       "--video", str(out))
    assert code == 0, err
    (call,) = calls
    n = len(call["captions"])
    assert call["path"] == str(out) and call["fps"] == 30 and n > 30
    assert call["seconds"] == pytest.approx(n / 30) and call["dt_s"] == 0.001
    assert call["qpos"].shape[0] >= n * 33 and "detected" in call["captions"][-1]


def test_a_user_controller_walks_and_is_scored(capsys: pytest.CaptureFixture[str]) -> None:
    spec = f"{EXAMPLE}:SlowOnSoft"
    code, out, err = run(capsys, "course", "--course", "rock:0.6,dry-sand:0.8", "--strategy",
                         spec, "--json", "--max-time-s", "12")
    assert code == 0, err
    rec = json.loads(out)
    assert rec["strategy"] == spec and rec["controller"] == "slow_on_soft:SlowOnSoft"
    assert "sensing" not in rec and "gait_table" not in rec and rec["seed"] == 0
    assert rec["finished"] and not rec["fell"]
    soil = [c for c in rec["cycles"] if c["terrain_class"] == "sand"]
    # it sensed the soft ground and walked its slow, high gait there, as its log says
    assert soil and soil[-1]["detected"] == "sand" and soil[-1]["step_height_m"] == 0.1
    assert rec["cycles"][0]["detected"] == "rock" and rec["cycles"][0]["step_height_m"] == 0.012
    assert rec["landings"] and rec["segments"][1]["estimated_sinkage_m"] > 0.005


def test_a_user_controller_reading_truth_is_one_line(capsys: pytest.CaptureFixture[str],
                                                     tmp_path: Path) -> None:
    (tmp_path / "peek.py").write_text(
        "from tgpso.control import Decision\n"
        "from tgpso.gait.params import FIXED_GAIT\n\n\n"
        "class Peek:\n"
        "    def __init__(self):\n        self.log = []\n\n"
        "    def reset(self, context):\n        self.log = []\n\n"
        "    def decide(self, sensed, time_s):\n"
        "        if sensed.latest is not None:\n"
        "            sensed.latest.ground_height_m\n"
        "        self.log.append(Decision(time_s, None, float('nan'), FIXED_GAIT))\n"
        "        return FIXED_GAIT\n")
    code, out, err = run(capsys, "course", "--course", "rock:0.5", "--strategy",
                         f"{tmp_path / 'peek.py'}:Peek", "--max-time-s", "3")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "controller peek:Peek: decide() at t = 1.0" in err
    assert "ground_height_m is privileged" in err


def test_slope_sensing_reads_a_rock_slope_as_rock(capsys: pytest.CaptureFixture[str],
                                                  tmp_path: Path) -> None:
    course = tmp_path / "slope.toml"
    course.write_text('[[patch]]\nterrain = "rock"\nlength_m = 3.0\n'
                      "[patch.surface]\nslope_deg = 10.0\n")
    found = {}
    for flags in ([], ["--slope-sensing"]):
        code, out, _ = run(capsys, "course", "--course", str(course), "--json",
                           "--max-time-s", "5", *flags)
        assert code == 0
        found[bool(flags)] = json.loads(out)
    level, aware = found[False], found[True]
    assert "slope_correction" not in level
    assert aware["slope_correction"] == {"level_below_deg": 1.0}
    # the level reading takes the 10 degree climb for ~2 cm of sinkage; slope-aware, rock's
    assert level["segments"][0]["estimated_sinkage_m"] > 0.01
    assert abs(aware["segments"][0]["estimator_error_m"]) < 1e-3
    assert aware["segments"][0]["detected"] == "rock"


def test_a_course_in_another_gait_family(capsys: pytest.CaptureFixture[str]) -> None:
    records = {}
    for family in ("tripod", "tetrapod"):
        code, out, _ = run(capsys, "course", "--course", "rock:5", "--gait-family", family,
                           "--max-time-s", "4", "--json", *(["--compare"] * (family != "tripod")))
        assert code == 0
        records[family] = json.loads(out)
    tripod, tetrapod = records["tripod"], records["tetrapod"]
    assert tetrapod["gait_family"] == "tetrapod" and "gait_family" not in tripod
    # three support groups land per cycle against the tripod's two
    assert len(tetrapod["landings"]) >= 1.3 * len(tripod["landings"]) > 0
    assert all(abs(ln["estimated_sinkage_m"] - ln["true_sinkage_m"]) < 2e-4
               for ln in tetrapod["landings"])
    assert len(tetrapod["comparison"]) == 5
