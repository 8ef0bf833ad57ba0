"""The paper's coordinates, the phase models' q and the support swap."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import ShapeError
from biped9.model import (
    LINK_NAMES,
    SIDES,
    PhaseModel,
    Robot,
    air_state,
    joints_from_paper,
    joints_from_phase_q,
    other_side,
    paper_from_joints,
    phase_q,
    swap_support,
)
from biped9.model.coordinates import paper_rates_from_joint_rates

STANDING_PAPER = np.array([1.92, 1.57, 0.0, 0.0, 0.0, 0.0, 1.57, 1.92])
POINT_FRAMES = [f"{s}_{p}" for s in SIDES for p in "KAMB"] + ["trunk_hip", "trunk_top"]
seeds = st.integers(min_value=0, max_value=2**32 - 1)


def random_air_state(seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = np.concatenate(
        (rng.uniform(-1.0, 1.0, 2), rng.uniform(-0.5, 0.5, 1), rng.uniform(-1, 1, 8))
    )
    return q, rng.uniform(-2.0, 2.0, 11)


def link_cogs(model: PhaseModel, q: np.ndarray, v: np.ndarray) -> dict[str, np.ndarray]:
    """Per link: (x, z) of its c.o.g. and (x', z') of its velocity, in the world."""
    pin.forwardKinematics(model.model, model.data, q, v)
    out = {}
    for frame in model.model.frames:
        if frame.type != pin.FrameType.BODY or frame.name not in LINK_NAMES:
            continue
        joint = frame.parentJoint
        lever = model.model.inertias[joint].lever
        placement = model.data.oMi[joint]
        twist = model.data.v[joint]
        velocity = placement.rotation @ (twist.linear + np.cross(twist.angular, lever))
        out[frame.name] = np.concatenate((placement.act(lever)[[0, 2]], velocity[[0, 2]]))
    return out


def test_standing_in_paper_coordinates(robot: Robot) -> None:
    coordinates = robot.params.paper_coordinates
    np.testing.assert_allclose(paper_from_joints(np.zeros(8), coordinates), STANDING_PAPER)
    np.testing.assert_allclose(joints_from_paper(STANDING_PAPER, coordinates), np.zeros(8))


@settings(max_examples=20, deadline=None)
@given(seed=seeds)
def test_paper_coordinates_round_trip(robot: Robot, seed: int) -> None:
    coordinates = robot.params.paper_coordinates
    j = np.random.default_rng(seed).uniform(-2.0, 2.0, (5, 8))
    np.testing.assert_allclose(joints_from_paper(paper_from_joints(j, coordinates), coordinates), j)
    q = paper_from_joints(j, coordinates)
    np.testing.assert_allclose(paper_from_joints(joints_from_paper(q, coordinates), coordinates), q)
    # rates: the offsets drop out
    rates = paper_rates_from_joint_rates(j[0], coordinates)
    h = 1e-6
    fd = (paper_from_joints(h * j[0], coordinates) - paper_from_joints(-h * j[0], coordinates)) / (
        2 * h
    )
    np.testing.assert_allclose(rates, fd, atol=1e-8)
    # the swap j' = -j[::-1] is a plain reversal in the paper's coordinates
    np.testing.assert_allclose(paper_from_joints(-j[:, ::-1], coordinates), q[:, ::-1])


def test_phase_q_and_back() -> None:
    j = np.arange(8.0) / 10.0
    j[0] = 0.0
    np.testing.assert_array_equal(phase_q("foot_flat", j), j[1:])
    np.testing.assert_array_equal(phase_q("kick", j), j)
    np.testing.assert_array_equal(joints_from_phase_q("foot_flat", j[1:]), j)
    np.testing.assert_array_equal(joints_from_phase_q("kick", j), j)
    q_air, v_air = air_state(np.array([0.1, 0.2, 0.0]), j, np.zeros(3), j)
    np.testing.assert_array_equal(joints_from_phase_q("air", q_air), j)
    assert q_air.shape == v_air.shape == (11,)


@pytest.mark.parametrize("support", SIDES)
@settings(max_examples=10, deadline=None)
@given(seed=seeds)
def test_swap_keeps_every_point_in_place_with_its_velocity(
    robot: Robot, support: str, seed: int
) -> None:
    q, v = random_air_state(seed)
    before = robot.model(support, "air")
    after = robot.model(other_side(support), "air")
    q_swapped, v_swapped = swap_support(robot, support, q, v)
    for frame in POINT_FRAMES:
        np.testing.assert_allclose(
            after.frame_position(q_swapped, frame), before.frame_position(q, frame), atol=1e-12
        )
        assert after.frame_pitch(q_swapped, frame) == pytest.approx(
            before.frame_pitch(q, frame), abs=1e-12
        )
        np.testing.assert_allclose(
            after.frame_velocity(q_swapped, v_swapped, frame),
            before.frame_velocity(q, v, frame),
            atol=1e-11,
        )
    cogs_before, cogs_after = link_cogs(before, q, v), link_cogs(after, q_swapped, v_swapped)
    assert sorted(cogs_before) == sorted(cogs_after) and len(cogs_before) == 9
    for link, value in cogs_before.items():
        np.testing.assert_allclose(cogs_after[link], value, atol=1e-11)
    np.testing.assert_allclose(after.center_of_mass(q_swapped), before.center_of_mass(q))
    np.testing.assert_allclose(after.energy(q_swapped, v_swapped), before.energy(q, v))


@pytest.mark.parametrize("support", SIDES)
@settings(max_examples=10, deadline=None)
@given(seed=seeds)
def test_swap_twice_is_identity(robot: Robot, support: str, seed: int) -> None:
    q, v = random_air_state(seed)
    once = swap_support(robot, support, q, v)
    q_back, v_back = swap_support(robot, other_side(support), *once)
    np.testing.assert_allclose(q_back, q, atol=1e-12)
    np.testing.assert_allclose(v_back, v, atol=1e-12)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: paper_from_joints(np.zeros(7), None), r"joint angles of shape \(8,\).*got \(7,\)"),
        (lambda: joints_from_paper(np.zeros((3, 9)), None), r"paper coordinates.*got \(3, 9\)"),
        (lambda: phase_q("kick", np.zeros(7)), r"expected j of shape \(8,\), got \(7,\)"),
        (lambda: joints_from_phase_q("foot_flat", np.zeros(8)), r"q of shape \(7,\), got \(8,\)"),
        (lambda: joints_from_phase_q("air", np.zeros(8)), r"q of shape \(11,\), got \(8,\)"),
        (lambda: joints_from_phase_q("kick", np.zeros(11)), r"q of shape \(8,\), got \(11,\)"),
        (
            lambda: air_state(np.zeros(2), np.zeros(8), np.zeros(3), np.zeros(8)),
            r"expected toe_pose of shape \(3,\), got \(2,\)",
        ),
        (
            lambda: air_state(np.zeros(3), np.zeros(8), np.zeros(3), np.zeros(7)),
            r"expected jd of shape \(8,\), got \(7,\)",
        ),
    ],
)
def test_wrong_shapes(call, message: str) -> None:
    with pytest.raises(ShapeError, match=message):
        call()


def test_swap_wrong_shapes_and_side(robot: Robot) -> None:
    with pytest.raises(ShapeError, match=r"expected q_air of shape \(11,\), got \(8,\)"):
        swap_support(robot, "left", np.zeros(8), np.zeros(11))
    with pytest.raises(ShapeError, match=r"expected v_air of shape \(11,\), got \(10,\)"):
        swap_support(robot, "left", np.zeros(11), np.zeros(10))
    with pytest.raises(KeyError, match="unknown side 'center'; sides are: left, right"):
        swap_support(robot, "center", np.zeros(11), np.zeros(11))
