"""Impact maps of the swing foot's touchdown (Section 3.2.4, eqs. 3-6), in the air model.

At touchdown the robot is "instantly in the air" (Section 3.2.3): the air model has a planar
floating root at the old support toe (the paper's D_a with x_T, y_T). An impulse at a contact
point stops that point (a plastic impact):

    v+ = v- + D_a^-1 J^T (J D_a^-1 J^T)^-1 (-J v-)            (eqs. 4 and 6)

The paper's sequence is the toe tip B first (eq. 4), then the heel point A with
v_A,before = v_B,after (eq. 6). In our reading of the foot, the metatarsal joint M lies on the
sole too, so after A and B have stopped the foot can still fold about M (M moving vertically);
the ground under the sole stops that last motion (`settle`), and what it removes is reported as
the residual the paper's two impacts leave. The option "flat" stops the whole foot at once
(A, B and M together) and is reported beside it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped9.errors import UnknownNameError, check_shape
from biped9.model.robot import Robot
from biped9.model.urdf import other_side

IMPACT_MODES = ("paper", "flat")


def impulse_map(D: np.ndarray, J: np.ndarray, v_pre: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The velocity after a plastic impulse that stops ``J v`` (eqs. 3-6).

    The Delassus matrix J D^-1 J^T is inverted in the least-squares sense, so dependent rows
    (e.g. the x-velocities of two points of a flat sole) are handled.

    Args:
        D: (n, n) inertia matrix of the air model.
        J: (m, n) contact Jacobian.
        v_pre: (n,) velocity before.

    Returns:
        (v_post (n,), impulse (m,) on the contact points [N s]).
    """
    Dinv_JT = np.linalg.solve(D, J.T)
    impulse = np.linalg.pinv(J @ Dinv_JT) @ (-J @ v_pre)
    return v_pre + Dinv_JT @ impulse, impulse


@dataclass(frozen=True)
class ImpactResult:
    """What a touchdown impact did, in the air model rooted at the old support toe.

    Attributes:
        mode: "paper" (B, then A, then the sole settles) or "flat" (the whole foot at once).
        v_pre: (11,) velocity before.
        v_after_toe: (11,) after the toe impact (eq. 4; equals v_pre for "flat").
        v_after_heel: (11,) after the heel impact (eq. 6; equals v_post for "flat").
        v_post: (11,) after the foot has come to rest.
        impulse_toe: (2,) impulse at B (x, z) [N s].
        impulse_heel: (2,) impulse at A (x, z) [N s].
        residual_foot_velocity: (3,) x', z' of M and the heel's pitch rate after eq. 6, which
            the settling of the sole removes (zero for "flat").
        kinetic_energy: (before, after toe, after heel, after settle) [J].
        old_toe_velocity_z: (2,) vertical velocities of the old support's M and B after the
            impact [m/s]; the old support leaves the ground if both are >= 0.
    """

    mode: str
    v_pre: np.ndarray
    v_after_toe: np.ndarray
    v_after_heel: np.ndarray
    v_post: np.ndarray
    impulse_toe: np.ndarray
    impulse_heel: np.ndarray
    residual_foot_velocity: np.ndarray
    kinetic_energy: tuple[float, float, float, float]
    old_toe_velocity_z: np.ndarray

    @property
    def old_support_lifts_off(self) -> bool:
        """Whether the old support toe moves up (or stays) after the impact."""
        return bool(np.all(self.old_toe_velocity_z >= -1e-9))

    @property
    def energy_loss(self) -> float:
        """Kinetic energy lost [J]."""
        return self.kinetic_energy[0] - self.kinetic_energy[-1]


def touchdown_impact(
    robot: Robot, support: str, q_air: np.ndarray, v_air: np.ndarray, mode: str = "paper"
) -> ImpactResult:
    """Apply the swing foot's touchdown impact.

    Args:
        robot: the (true) robot.
        support: the old support foot (root of the air model).
        q_air: (11,) configuration at touchdown.
        v_air: (11,) velocity just before.
        mode: "paper" (eq. 4 at B, then eq. 6 at A, then the sole settles) or "flat".

    Returns:
        the `ImpactResult`; ``v_post`` has the new support foot at rest.

    Raises:
        UnknownNameError: for an unknown mode.
    """
    if mode not in IMPACT_MODES:
        raise UnknownNameError("impact mode", mode, IMPACT_MODES)
    check_shape("q_air", np.asarray(q_air), (11,))
    check_shape("v_air", np.asarray(v_air), (11,))
    air = robot.model(support, "air")
    new = other_side(support)
    D = air.mass_matrix(q_air)
    J_A = air.contact_jacobian(q_air, f"{new}_A")
    J_B = air.contact_jacobian(q_air, f"{new}_B")
    J_M = air.contact_jacobian(q_air, f"{new}_M")
    # the whole foot at rest: A (x, z), B (z), M (z); the x rows of B and M depend on A's
    J_foot = np.vstack((J_A, J_B[1:], J_M[1:]))

    def kinetic(v: np.ndarray) -> float:
        return float(0.5 * v @ D @ v)

    if mode == "paper":
        v_toe, impulse_toe = impulse_map(D, J_B, v_air)
        v_heel, impulse_heel = impulse_map(D, J_A, v_toe)
        residual = air.frame_velocity(q_air, v_heel, f"{new}_M")
        residual[2] = air.frame_velocity(q_air, v_heel, f"{new}_heel")[2]
        v_post, _ = impulse_map(D, J_foot, v_heel)
    else:
        v_post, impulse_foot = impulse_map(D, J_foot, v_air)
        v_toe, v_heel = v_air, v_post
        impulse_heel = impulse_foot[:2]
        impulse_toe = np.array([0.0, impulse_foot[2]])
        residual = np.zeros(3)
    old_toe_z = np.array(
        [air.frame_velocity(q_air, v_post, f"{support}_{p}")[1] for p in ("M", "B")]
    )
    return ImpactResult(
        mode=mode,
        v_pre=np.asarray(v_air, dtype=float).copy(),
        v_after_toe=v_toe,
        v_after_heel=v_heel,
        v_post=v_post,
        impulse_toe=impulse_toe,
        impulse_heel=impulse_heel,
        residual_foot_velocity=residual,
        kinetic_energy=(kinetic(v_air), kinetic(v_toe), kinetic(v_heel), kinetic(v_post)),
        old_toe_velocity_z=old_toe_z,
    )
