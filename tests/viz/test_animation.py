"""The animation's scene and key frames, live and exported, and its errors."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from viz_helpers import Trajectory, child_pids, html_commands

from biped9.errors import MissingDependencyError, ShapeError, UnknownNameError
from biped9.model import Robot
from biped9.viz import (
    RobotScene,
    TrajectoryError,
    Viewer,
    animate,
    animation_html,
    draw_animation,
    export_html,
    resample,
)
from biped9.viz.offline import offline_visualizer

ROBOT = "/meshcat/biped9/robot"


@pytest.fixture(scope="module")
def viewer() -> Iterator[Viewer]:
    with Viewer() as v:
        yield v


@pytest.fixture(scope="module")
def follow_commands(robot: Robot, demo: Trajectory) -> list[dict[str, Any]]:
    return html_commands(animation_html(robot, *demo, camera="follow"))


def _animation(commands: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """path -> clip of the page's (single) set_animation command."""
    (anim,) = [c for c in commands if c["type"] == "set_animation"]
    return {a["path"]: a["clip"] for a in anim["animations"]}


def _objects(commands: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}


def test_export_writes_a_standalone_page(robot: Robot, demo: Trajectory, tmp_path: Path) -> None:
    out = export_html(robot, *demo, tmp_path / "walk.html")
    assert out == tmp_path / "walk.html"
    html = out.read_text(encoding="utf-8")
    assert html.lstrip().startswith("<!DOCTYPE html>") and "MeshCat.Viewer" in html


def test_the_scene(robot: Robot, follow_commands: list[dict[str, Any]]) -> None:
    scene = RobotScene(robot)
    objects = _objects(follow_commands)
    boxes = [p for p in objects if p.startswith(ROBOT) and "/box" in p]
    assert len(boxes) == len(scene.boxes) == 13  # 9 links; a heel is a triangle of 3 bars
    for i, box in enumerate(scene.boxes):
        obj = objects[f"{ROBOT}/{box.link}/box{i}"]
        (geometry,) = obj["geometries"]
        assert [geometry["width"], geometry["height"], geometry["depth"]] == box.size.tolist()
        (material,) = obj["materials"]
        r, g, b = (round(255 * c) for c in box.rgba[:3])
        assert material["color"] == (r << 16) | (g << 8) | b
    ground = objects["/meshcat/biped9/ground"]
    assert ground["geometries"][0]["type"] == "BoxGeometry"
    path = objects["/meshcat/biped9/trunk_path"]
    assert path["object"]["type"] == "Line"
    for side in ("left", "right"):
        for link in (f"{side}_heel", f"{side}_toe"):
            contact = objects[f"{ROBOT}/{link}/support/contact"]
            assert contact["geometries"][0]["type"] == "SphereGeometry"
            assert f"{ROBOT}/{link}/support/sole" in objects


def test_key_frames_play_at_real_time(demo: Trajectory, follow_commands: list[dict]) -> None:
    t = demo[0]
    clips = _animation(follow_commands)
    links = [p for p in clips if p.startswith(ROBOT) and "support" not in p]
    assert len(links) == 9
    for path in links:
        clip = clips[path]
        assert clip["fps"] == 30
        tracks = {track["name"]: track for track in clip["tracks"]}
        assert set(tracks) == {".position", ".quaternion"}
        times = np.array([k["time"] for k in tracks[".position"]["keys"]]) / clip["fps"]
        assert times[0] == 0.0 and times[-1] == pytest.approx(t[-1] - t[0])
        np.testing.assert_allclose(np.diff(times), 1 / 30)


def test_link_keys_are_the_model_poses(
    robot: Robot, demo: Trajectory, follow_commands: list[dict]
) -> None:
    _, q, _ = demo
    air = robot.model("left", "air")
    clips = _animation(follow_commands)
    keys = {tr["name"]: tr["keys"] for tr in clips[f"{ROBOT}/right_shin"]["tracks"]}
    for k in (0, 15, 60):  # display frame k is at t = k / 30 s, a sample of the 100 Hz demo
        i = round(k / 30 * 100)
        assert keys[".position"][k]["time"] == pytest.approx(k)
        np.testing.assert_allclose(
            np.array(keys[".position"][k]["value"])[[0, 2]], air.frame_position(q[i], "right_shin")
        )


def test_support_marks_switch_with_the_support(follow_commands: list[dict]) -> None:
    clips = _animation(follow_commands)
    for side, first in (("left", True), ("right", False)):
        for link in (f"{side}_heel", f"{side}_toe"):
            (track,) = clips[f"{ROBOT}/{link}/support"]["tracks"]
            assert track["name"] == ".visible" and track["type"] == "bool"
            times = [k["time"] / 30 for k in track["keys"]]
            values = [k["value"] for k in track["keys"]]
            assert times == pytest.approx([0.0, 1.0, 2.0])  # the demo switches at t = 1 s
            assert values == [first, not first, not first]
    initial = {
        c["path"]: c["value"]
        for c in follow_commands
        if c["type"] == "set_property" and c["path"].endswith("/support")
    }
    assert initial[f"{ROBOT}/left_heel/support"] is True
    assert initial[f"{ROBOT}/right_toe/support"] is False


def test_follow_camera_moves_the_scene_with_the_hip(
    robot: Robot, demo: Trajectory, follow_commands: list[dict]
) -> None:
    clips = _animation(follow_commands)
    (track,) = clips["/meshcat/biped9"]["tracks"]
    shift = np.array([k["value"] for k in track["keys"]])
    playback = resample(*demo, nq=11)
    hip = RobotScene(robot).frame_positions(playback.q_world, "trunk_hip")
    np.testing.assert_allclose(shift[:, 0], -hip[:, 0], atol=1e-12)
    np.testing.assert_allclose(shift[:, 2], -0.9)


def test_fixed_camera_frames_the_path(robot: Robot, demo: Trajectory) -> None:
    commands = html_commands(animation_html(robot, *demo, camera="fixed"))
    assert "/meshcat/biped9" not in _animation(commands)  # no shift per frame
    (root,) = [
        c for c in commands if c["type"] == "set_transform" and c["path"] == "/meshcat/biped9"
    ]
    assert root["matrix"][12] < 0  # shifted back by the middle of the path (column-major)
    camera = [c for c in commands if c["path"] == "/Cameras/default/rotated/<object>"]
    assert camera[0]["property"] == "position" and camera[0]["value"][2] >= 2.0


def test_fps(robot: Robot, demo: Trajectory) -> None:
    vis = offline_visualizer()
    playback = draw_animation(vis, robot, *demo, fps=10)
    assert playback.n_frames == 21
    clips = _animation(html_commands(vis.static_html()))
    assert clips[f"{ROBOT}/trunk"]["fps"] == 10
    assert len(clips[f"{ROBOT}/trunk"]["tracks"][0]["keys"]) == 21


@pytest.mark.slow
def test_animate_in_a_live_viewer(
    robot: Robot, demo: Trajectory, viewer: Viewer, follow_commands: list[dict]
) -> None:
    assert animate(robot, *demo, viewer=viewer) is viewer
    animate(robot, *demo, viewer=viewer, camera="fixed")  # replaces the previous scene
    animate(robot, *demo, viewer=viewer)
    live = html_commands(viewer.static_html())

    def ours(commands: list[dict]) -> list[tuple[str, str]]:
        return [(c["type"], c["path"]) for c in commands if c["path"].startswith("/meshcat/")]

    assert ours(live) == ours(follow_commands)  # no leftovers of the earlier drawings
    assert _animation(live) == _animation(follow_commands)


@pytest.mark.slow
def test_animate_starts_a_viewer_when_given_none(robot: Robot, demo: Trajectory) -> None:
    with animate(robot, *demo) as viewer:
        assert viewer.is_running()
        assert len(_animation(html_commands(viewer.static_html()))) == 9 + 4 + 1
    assert not viewer.is_running()


def test_bad_inputs_fail_before_any_server_starts(robot: Robot, demo: Trajectory) -> None:
    t, q, s = demo
    before = child_pids()
    with pytest.raises(ShapeError, match=r"expected q_world of shape \(201, 11\), got \(201, 8\)"):
        animate(robot, t, q[:, 3:], s)
    with pytest.raises(UnknownNameError, match="unknown support 'both'"):
        animate(robot, t, q, np.where(s == "left", "both", s))
    with pytest.raises(TrajectoryError, match="t must not decrease"):
        animate(robot, t[::-1], q, s)
    with pytest.raises(UnknownNameError, match="unknown camera 'side'; cameras are: follow, fixed"):
        animate(robot, t, q, s, camera="side")
    assert child_pids() == before


def test_bad_inputs_write_no_file(robot: Robot, demo: Trajectory, tmp_path: Path) -> None:
    t, q, s = demo
    with pytest.raises(ShapeError, match="expected support of shape"):
        export_html(robot, t, q, s[:-1], tmp_path / "x.html")
    assert not (tmp_path / "x.html").exists()


def test_meshcat_missing(
    robot: Robot, demo: Trajectory, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    for name in [m for m in sys.modules if m == "meshcat" or m.startswith("meshcat.")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "meshcat", None)
    with pytest.raises(
        MissingDependencyError, match=r"meshcat is not installed: pip install biped9\[viz\]"
    ):
        export_html(robot, *demo, tmp_path / "x.html")
    before = child_pids()
    with pytest.raises(MissingDependencyError, match=r"pip install biped9\[viz\]"):
        Viewer()
    assert child_pids() == before  # it fails before starting a server
