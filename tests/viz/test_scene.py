"""The drawn geometry: the URDF's boxes, posed by the air model where the robot really is."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.errors import UnknownNameError
from biped9.model import Robot
from biped9.viz import RobotScene

LINKS = (
    "left_toe", "left_heel", "left_shin", "left_thigh", "trunk",
    "right_thigh", "right_shin", "right_heel", "right_toe",
)  # fmt: skip


@pytest.fixture(scope="module")
def scene(robot: Robot) -> RobotScene:
    return RobotScene(robot)


@pytest.fixture(scope="module")
def q_random() -> np.ndarray:
    rng = np.random.default_rng(0)
    q = rng.uniform(-0.6, 0.6, size=(4, 11))
    q[:, :2] = rng.uniform(-1.0, 1.0, size=(4, 2))
    return q


def test_nine_links_with_the_urdf_materials(scene: RobotScene) -> None:
    assert scene.links == LINKS
    assert scene.nq == 11
    assert set(scene.materials) == {"left", "right", "trunk"}
    np.testing.assert_allclose(scene.materials["left"], [0.85, 0.33, 0.10, 1.0])
    # the feet have two segments: a toe bar, and the heel triangle (three bars)
    per_link = {link: sum(b.link == link for b in scene.boxes) for link in LINKS}
    assert per_link["left_toe"] == 1 and per_link["left_heel"] == 3
    assert per_link["right_toe"] == 1 and per_link["right_heel"] == 3
    assert {b.material for b in scene.boxes if b.link.startswith("left")} == {"left"}
    assert {b.material for b in scene.boxes if b.link == "trunk"} == {"trunk"}


def test_legs_are_offset_along_y(scene: RobotScene) -> None:
    assert scene.leg_offset_y("left") == pytest.approx(0.11)
    assert scene.leg_offset_y("right") == pytest.approx(-0.11)


def test_link_poses_match_the_model(robot: Robot, scene: RobotScene, q_random: np.ndarray) -> None:
    air = robot.model("left", "air")
    poses = scene.link_poses(q_random)
    for link in LINKS:
        assert poses[link].shape == (4, 4, 4)
        for k, q in enumerate(q_random):
            np.testing.assert_allclose(poses[link][k, [0, 2], 3], air.frame_position(q, link))
            R = poses[link][k, :3, :3]
            np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
            assert R[1, 1] == pytest.approx(1.0)  # planar: rotations about y only


def test_upright_pose_stands_on_the_ground(scene: RobotScene) -> None:
    poses = scene.link_poses(np.zeros((1, 11)))
    lowest = min((poses[b.link][0] @ b.T_link_box)[2, 3] - b.size[0] / 2 for b in scene.boxes)
    assert lowest == pytest.approx(-0.01, abs=1e-6)  # the sole bars' centre lines at z = 0
    assert scene.lowest_visual_z() == pytest.approx(lowest)


@pytest.mark.parametrize("side", ["left", "right"])
def test_marked_points_follow_their_links(
    robot: Robot, scene: RobotScene, q_random: np.ndarray, side: str
) -> None:
    air = robot.model("left", "air")
    poses = scene.link_poses(q_random)
    for point in (*scene.sole(side), *scene.contact_points(side)):
        for k, q in enumerate(q_random):
            p_world = poses[point.link][k] @ np.append(point.p_in_link, 1.0)
            np.testing.assert_allclose(p_world[[0, 2]], air.frame_position(q, point.name))
            assert p_world[1] == pytest.approx(0.0)


def test_frame_positions(robot: Robot, scene: RobotScene, q_random: np.ndarray) -> None:
    air = robot.model("left", "air")
    hip = scene.frame_positions(q_random, "trunk_hip")
    for k, q in enumerate(q_random):
        np.testing.assert_allclose(hip[k, [0, 2]], air.frame_position(q, "trunk_hip"))
    with pytest.raises(UnknownNameError, match="unknown frame 'hip'"):
        scene.frame_positions(q_random, "hip")
