"""Render settings, output formats and the pure parts of the overlays (no GL needed)."""

from __future__ import annotations

import numpy as np
import pytest

from tgpso.ground.soil_state import CONTACT, FN, FP_DEPTH, FP_X, FP_Y, STATE_WIDTH
from tgpso.render.encode import check_writer, strip_indices
from tgpso.render.frames import frame_rows
from tgpso.render.overlays import Overlays, footprints_at
from tgpso.render.settings import RenderSettings, output_format, parse_size


def test_parse_size() -> None:
    assert parse_size("640x360") == (640, 360)
    assert parse_size("320X180") == (320, 180)
    for bad in ("640", "640x", "x360", "axb", "640x360x2"):
        with pytest.raises(ValueError, match="WIDTHxHEIGHT"):
            parse_size(bad)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"width_px": 641}, "even"), ({"height_px": 8}, "16"), ({"width_px": 10000}, "3840"),
    ({"fps": 0}, "fps"), ({"fps": 500}, "fps"), ({"camera": "zoom"}, "camera"),
    ({"workers": 0}, "workers"), ({"multisamples": 3}, "multisamples"),
    ({"strip_frames": 0}, "strip_frames"),
])
def test_bad_settings_name_the_field(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        RenderSettings(**kwargs)  # type: ignore[arg-type]


def test_frame_count_and_rows() -> None:
    s = RenderSettings(fps=10)
    assert s.n_frames(1.0) == 10 and s.n_frames(0.05) == 1 and s.n_frames(4.0) == 40
    rows = frame_rows(1000, 0.001, 10, 10)  # frame k at k/10 s; row r at (r + 1) ms
    assert rows.tolist() == [0, 99, 199, 299, 399, 499, 599, 699, 799, 899]
    assert frame_rows(50, 0.001, 10, 10).max() == 49  # clipped to the recording


def test_output_formats() -> None:
    assert output_format("a/b.MP4") == ".mp4" and output_format("x.gif") == ".gif"
    for bad in ("walk.avi", "walk", "walk.jpg"):
        with pytest.raises(ValueError, match="cannot write"):
            output_format(bad)


def test_missing_video_extra_is_a_missing_dependency(monkeypatch: pytest.MonkeyPatch) -> None:
    from tgpso.extras import MissingDependencyError

    monkeypatch.setitem(__import__("sys").modules, "imageio_ffmpeg", None)  # import fails
    with pytest.raises(MissingDependencyError, match=r"tgpso\[video\]"):
        check_writer("walk.mp4")
    assert check_writer("walk.gif") == ".gif"  # Pillow alone writes GIFs


def test_strip_indices_spread_over_the_clip() -> None:
    assert strip_indices(30, 6).tolist() == [0, 6, 12, 17, 23, 29]
    assert strip_indices(3, 6).tolist() == [0, 1, 2]


def _soil_state(rows: int) -> np.ndarray:
    state = np.zeros((rows, 6, STATE_WIDTH))
    # foot 0 presses at x = 1 m for rows 2-4, lifts at row 5, presses at x = 2 m from row 7
    state[2:5, 0, [FP_X, FP_Y, FP_DEPTH, FN, CONTACT]] = [1.0, 0.5, 0.03, 300.0, 1.0]
    state[5:7, 0, [FP_X, FP_Y, FP_DEPTH]] = [1.0, 0.5, 0.03]
    state[7:, 0, [FP_X, FP_Y, FP_DEPTH, FN, CONTACT]] = [2.0, 0.5, 0.04, 300.0, 1.0]
    return state.reshape(rows, -1)


def test_footprints_stay_where_feet_lifted() -> None:
    marks = footprints_at(_soil_state(10), np.array([0, 3, 6, 9]))
    assert [len(m) for m in marks] == [0, 1, 1, 2]
    np.testing.assert_allclose(marks[3], [[1.0, 0.5, 0.03], [2.0, 0.5, 0.04]])
    rigid = footprints_at(np.zeros((10, 0)), np.array([0, 9]))
    assert all(len(m) == 0 for m in rigid)


def test_overlay_forces_come_from_the_soil_state_without_a_measurement() -> None:
    ov = Overlays(ground_state=_soil_state(10))
    forces = ov.forces_at(np.array([3, 5]))
    assert forces is not None
    assert forces[0, 0] == 300.0 and forces[1, 0] == 0.0
    with pytest.raises(ValueError, match="foot_force_n"):
        Overlays(foot_force_n=np.zeros((10, 5)))
