"""The synthetic motion is a trajectory in the simulator's format that stays above ground."""

from __future__ import annotations

from viz_helpers import Trajectory

from biped9.model import Robot
from biped9.viz import check_trajectory


def test_format(robot: Robot, demo: Trajectory) -> None:
    t, q, support = demo
    assert t.shape == (201,) and q.shape == (201, 11) and support.shape == (201,)
    check_trajectory(t, q, support, robot.model("left", "air").nq)
    assert set(support[:100]) == {"left"} and set(support[101:]) == {"right"}


def test_feet_stay_above_ground_and_the_robot_advances(robot: Robot, demo: Trajectory) -> None:
    _, q, _ = demo
    air = robot.model("left", "air")
    for qk in q[::10]:
        for point in ("left_A", "left_B"):  # the left foot stays flat on the ground
            assert abs(air.frame_position(qk, point)[1]) < 1e-12
        for point in ("right_A", "right_B", "right_M"):
            assert air.frame_position(qk, point)[1] > 0.0
    assert air.frame_position(q[-1], "trunk_hip")[0] > air.frame_position(q[0], "trunk_hip")[0]
    # the swing foot goes from behind the support foot to ahead of it
    behind = air.frame_position(q[0], "right_B")[0] - q[0, 0]
    ahead = air.frame_position(q[-1], "right_B")[0] - q[-1, 0]
    assert behind < 0 < ahead
