"""The touchdown pose: the kick angle solved so the swing sole lands, trunk upright."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.errors import Biped9Error
from biped9.gait.pattern import GaitPattern
from biped9.gait.touchdown import TouchdownPose, solve_touchdown, touchdown_joints
from biped9.model import SIDES, Robot, other_side

#: DESIGN.md: the kick that brings the swing foot down with the swing leg at 27/27 deg.
KICK_ANGLE_DEG = 19.877
#: Steady walking covers about 0.53 m per step.
STEP_LENGTH_M = 0.5277


@pytest.fixture(scope="module", params=SIDES)
def solved(request: pytest.FixtureRequest, robot: Robot) -> tuple[str, TouchdownPose]:
    return request.param, solve_touchdown(robot, GaitPattern(), request.param)


def test_kick_angle_and_step_length(solved: tuple[str, TouchdownPose]) -> None:
    _, pose = solved
    assert np.degrees(pose.kick_angle) == pytest.approx(KICK_ANGLE_DEG, abs=1e-3)
    assert pose.kick_angle == pytest.approx(0.3469, abs=1e-4)
    assert pose.step_length == pytest.approx(STEP_LENGTH_M, abs=1e-4)
    # the paper's support foot joint goes from 110 deg "up to about 130 deg"
    assert np.degrees(1.92 + pose.kick_angle) == pytest.approx(130.0, abs=1.0)


def test_swing_sole_on_the_ground(robot: Robot, solved: tuple[str, TouchdownPose]) -> None:
    support, pose = solved
    kick = robot.model(support, "kick")
    swing = other_side(support)
    for point in "AMB":
        assert kick.frame_position(pose.joints, f"{swing}_{point}")[1] == pytest.approx(
            0.0, abs=1e-9
        )
    # landing ahead of the support foot, one step length from it
    M = kick.frame_position(pose.joints, f"{swing}_M")
    assert M[0] == pytest.approx(pose.step_length, abs=1e-12)
    assert kick.frame_position(pose.joints, f"{swing}_A")[0] > robot.foot(support).B[0]


def test_trunk_upright_and_swing_shin_vertical(
    robot: Robot, solved: tuple[str, TouchdownPose]
) -> None:
    support, pose = solved
    kick = robot.model(support, "kick")
    swing = other_side(support)
    j = pose.joints
    assert kick.frame_pitch(j, "trunk_top") == pytest.approx(0.0, abs=1e-12)
    assert float(np.sum(j[:4])) == pytest.approx(0.0, abs=1e-12)
    # the shin vertical: its pitch is zero and the knee is straight above the ankle
    assert kick.frame_pitch(j, f"{swing}_shin") == pytest.approx(0.0, abs=1e-12)
    knee, ankle = (kick.frame_position(j, f"{swing}_{p}") for p in ("knee", "ankle"))
    assert knee[0] == pytest.approx(ankle[0], abs=1e-12)
    # the swing foot parallel to the ground, the support leg straight with its ankle at 90 deg
    assert kick.frame_pitch(j, f"{swing}_toe") == pytest.approx(0.0, abs=1e-12)
    assert kick.frame_pitch(j, f"{swing}_heel") == pytest.approx(0.0, abs=1e-12)
    assert j[1] == j[2] == 0.0
    # the swing leg at qrs5 = qrs6 = 27 deg (hip flexion: a negative thigh pitch)
    assert kick.frame_pitch(j, f"{swing}_thigh") == pytest.approx(-0.471, abs=1e-12)
    np.testing.assert_allclose(j[4:6], [-0.471, 0.471])


def test_touchdown_joints_layout() -> None:
    pattern = GaitPattern(swing_hip_touchdown=0.3, swing_knee_touchdown=0.5)
    np.testing.assert_allclose(
        touchdown_joints(0.25, pattern), [0.25, 0.0, 0.0, -0.25, -0.3, 0.5, -0.2, 0.0]
    )


def test_other_swing_angles_move_the_landing(robot: Robot) -> None:
    """A longer swing leg reach (larger hip and knee flexion) needs a larger kick and step."""
    small = solve_touchdown(robot, GaitPattern(swing_hip_touchdown=0.3, swing_knee_touchdown=0.3))
    nominal = solve_touchdown(robot, GaitPattern())
    large = solve_touchdown(robot, GaitPattern(swing_hip_touchdown=0.7, swing_knee_touchdown=0.7))
    assert small.kick_angle < nominal.kick_angle < large.kick_angle
    assert small.step_length < nominal.step_length < large.step_length
    kick = robot.model("left", "kick")
    for pose in (small, large):
        heights = [kick.frame_position(pose.joints, f"right_{p}")[1] for p in "AB"]
        np.testing.assert_allclose(heights, 0.0, atol=1e-9)


@pytest.mark.parametrize(("hip", "knee"), [(1.7, 1.7), (0.471, 2.5)])
def test_impossible_swing_angles_raise(robot: Robot, hip: float, knee: float) -> None:
    """A swing leg folded this far cannot reach the ground with a kick below 60 deg."""
    pattern = GaitPattern(swing_hip_touchdown=hip, swing_knee_touchdown=knee)
    with pytest.raises(Biped9Error, match=rf"no kick angle .* swing hip {hip} rad and knee {knee}"):
        solve_touchdown(robot, pattern)
