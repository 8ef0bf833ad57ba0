"""Coordinates: the paper's joint angles, the phase models' q, and the support swap.

The state of the walking robot is carried as the support side, the support toe's frame in the
world and the eight joint angles j (URDF, chain order from the support toe). The paper's
coordinates are ``q_paper = offset + sign * j`` (Section 3.2.2, standing = (1.92, 1.57, 0, 0, 0,
0, 1.57, 1.92)). Swapping the support reverses the chain: every relative angle changes sign and
the order reverses, ``j' = -j[::-1]``, which in the paper's coordinates is just ``q[::-1]``.
"""

from __future__ import annotations

import numpy as np

from biped9.errors import ShapeError, check_shape
from biped9.model.parameters import PaperCoordinates
from biped9.model.robot import Robot
from biped9.model.urdf import other_side


def paper_from_joints(j: np.ndarray, coordinates: PaperCoordinates) -> np.ndarray:
    """The paper's q1..q8 [rad] from URDF joint angles j: (8,) or (N, 8)."""
    j = np.asarray(j, dtype=float)
    if j.shape[-1:] != (8,):
        raise ShapeError(f"expected joint angles of shape (8,) or (N, 8), got {j.shape}")
    return np.asarray(coordinates.offset) + np.asarray(coordinates.sign) * j


def joints_from_paper(q: np.ndarray, coordinates: PaperCoordinates) -> np.ndarray:
    """URDF joint angles j [rad] from the paper's q1..q8: (8,) or (N, 8)."""
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (8,):
        raise ShapeError(f"expected paper coordinates of shape (8,) or (N, 8), got {q.shape}")
    return (q - np.asarray(coordinates.offset)) * np.asarray(coordinates.sign)


def paper_rates_from_joint_rates(jd: np.ndarray, coordinates: PaperCoordinates) -> np.ndarray:
    """The paper's q' (or q'') from URDF joint rates: the offsets drop out."""
    return np.asarray(coordinates.sign) * np.asarray(jd, dtype=float)


def phase_q(phase: str, j: np.ndarray) -> np.ndarray:
    """The phase model's q from the 8 joint angles (foot flat drops the locked metatarsal).

    For "air" use `air_state`, which also needs the support toe's pose.
    """
    check_shape("j", np.asarray(j), (8,))
    return np.asarray(j[1:] if phase == "foot_flat" else j, dtype=float)


def joints_from_phase_q(phase: str, q: np.ndarray) -> np.ndarray:
    """The 8 joint angles from a phase model's q (the locked metatarsal of foot flat is 0)."""
    q = np.asarray(q, dtype=float)
    if phase == "foot_flat":
        check_shape("q", q, (7,))
        return np.concatenate(([0.0], q))
    if phase == "air":
        check_shape("q", q, (11,))
        return q[3:].copy()
    check_shape("q", q, (8,))
    return q.copy()


def air_state(
    toe_pose: np.ndarray, j: np.ndarray, toe_velocity: np.ndarray, jd: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(q, v) of the air model from the support toe's planar pose and the joints.

    Args:
        toe_pose: (3,) x, z [m] of the support toe's M and its pitch [rad] (0: flat).
        j: (8,) joint angles [rad].
        toe_velocity: (3,) x', z' [m/s] of M and the toe's pitch rate [rad/s].
        jd: (8,) joint rates [rad/s].

    Returns:
        q: (11,), v: (11,).
    """
    for name, value, n in (
        ("toe_pose", toe_pose, 3),
        ("j", j, 8),
        ("toe_velocity", toe_velocity, 3),
        ("jd", jd, 8),
    ):
        check_shape(name, np.asarray(value), (n,))
    return np.concatenate((toe_pose, j)).astype(float), np.concatenate((toe_velocity, jd)).astype(
        float
    )


def swap_support(
    robot: Robot, support: str, q_air: np.ndarray, v_air: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The same physical state in the air model rooted at the other foot.

    Every point of the robot keeps its place and velocity; only the root changes: the new root
    pose is the other toe's frame, and the joints are reversed and negated.

    Args:
        robot: the robot.
        support: the current root foot.
        q_air: (11,) configuration of ``robot.model(support, "air")``.
        v_air: (11,) its velocity.

    Returns:
        (q_air, v_air) of ``robot.model(other_side(support), "air")``.
    """
    check_shape("q_air", np.asarray(q_air), (11,))
    check_shape("v_air", np.asarray(v_air), (11,))
    air = robot.model(support, "air")
    swing_toe = f"{other_side(support)}_toe"
    pose, velocity = air.frame_state(q_air, v_air, swing_toe)
    q_new = np.concatenate((pose, -q_air[:2:-1]))
    v_new = np.concatenate((velocity, -v_air[:2:-1]))
    return q_new, v_new
