"""The ground reaction a fixed-base motion needs at the support foot, and whether it is feasible.

This is what the references are held to (`biped9.gait.synthesis`): the walk itself takes the
ground's forces from its contacts (`biped9.hybrid.plant`).

The paper's fixed-base phases assume the ground holds any wrench. The wrench a motion needs is
the air model's inverse dynamics at the root with the root held: the first three generalized
forces of the RNEA are (F_x, F_z, M_y) applied at the support toe's frame at M. The ground can
give it only if F_z > 0, |F_x| <= mu F_z and the centre of pressure x_p = -M_y / F_z (from M)
lies under the support: [A, B] with the foot flat, [M, B] during the kick.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from biped9.model.robot import Robot


@dataclass(frozen=True)
class SupportInterval:
    """Where the centre of pressure may be under the support foot: x from its M [m]."""

    low: float
    high: float

    @property
    def length(self) -> float:
        """Length of the interval [m]."""
        return self.high - self.low

    def shrunk(self, fraction: float) -> SupportInterval:
        """The interval with ``fraction`` of its length taken off at each end."""
        cut = fraction * self.length
        return SupportInterval(self.low + cut, self.high - cut)


def support_interval(robot: Robot, support: str, phase: str) -> SupportInterval:
    """[A, B] with the foot flat, [M, B] in the kick, relative to the support M."""
    foot = robot.foot(support)
    low = float(foot.A[0]) if phase == "foot_flat" else 0.0
    return SupportInterval(low, float(foot.B[0]))


@dataclass(frozen=True)
class GroundReaction:
    """The ground wrench at the support foot, and how far it is from infeasible.

    Attributes:
        force: (F_x, F_z) [N].
        moment: M_y about M [N m].
        cop: centre of pressure, x from M [m] (nan if F_z <= 0).
        friction_ratio: |F_x| / F_z (inf if F_z <= 0).
        cop_margin: signed distance of the CoP inside the support interval [m] (< 0: outside).
    """

    force: np.ndarray
    moment: float
    cop: float
    friction_ratio: float
    cop_margin: float

    def feasible(self, mu: float) -> bool:
        """Whether the ground can give this wrench with friction coefficient ``mu``."""
        return bool(self.force[1] > 0.0 and self.friction_ratio <= mu and self.cop_margin >= 0.0)


class GroundReactionModel:
    """Evaluates the ground reaction of the support-rooted robot (one per robot and support).

    Args:
        robot: the robot whose ground reaction is wanted (the true one in simulation).
        support: the support foot.
    """

    def __init__(self, robot: Robot, support: str) -> None:
        air = robot.model(support, "air")
        self._model, self._data = air.model, air.data
        self._q, self._v, self._a = np.zeros(11), np.zeros(11), np.zeros(11)
        self.intervals = {
            phase: support_interval(robot, support, phase) for phase in ("foot_flat", "kick")
        }

    def wrench(self, j: np.ndarray, jd: np.ndarray, jdd: np.ndarray, rows: int = 3) -> np.ndarray:
        """(F_x, F_z, M_y about M) for joint angles, rates, accelerations (8,) each.

        With ``rows=4`` a fourth entry: the support metatarsal's torque that moves the foot so
        with the heel unloaded (the heel segment carried by the toe: `FlatFootSharing`'s
        tau_lock, the RNEA's first joint row).
        """
        self._q[3:], self._v[3:], self._a[3:] = j, jd, jdd
        return pin.rnea(self._model, self._data, self._q, self._v, self._a)[:rows].copy()

    def wrench_rows(self, j: np.ndarray, rows: int = 3) -> np.ndarray:
        """d(F_x, F_z, M_y)/d(a): (rows, 8) at joint angles j (8,), a view of the CRBA's rows.

        The wrench is affine in the accelerations: its root rows of the air model's mass matrix
        (``rows=4``: and the metatarsal's lock torque, as `wrench`; pinocchio's CRBA fills the
        upper triangle, which these rows are in).
        """
        self._q[3:] = j
        return pin.crba(self._model, self._data, self._q)[:rows, 3:]

    def wrench_per_acceleration(
        self, j: np.ndarray, direction: np.ndarray, rows: int = 3
    ) -> np.ndarray:
        """d(F_x, F_z, M_y)/d(a) along joint-acceleration ``direction`` (8,) or (8, k), at j.

        `wrench_rows` times ``direction``.
        """
        return self.wrench_rows(j, rows) @ direction

    def center_of_mass(self, j: np.ndarray, jd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) of the c.o.g. from the support M and its velocity, at angles and rates (8,)."""
        self._q[3:], self._v[3:] = j, jd
        pin.centerOfMass(self._model, self._data, self._q, self._v)
        return self._data.com[0][[0, 2]].copy(), self._data.vcom[0][[0, 2]].copy()

    def reaction(
        self,
        j: np.ndarray,
        jd: np.ndarray,
        jdd: np.ndarray,
        phase: str,
        rear_contact_x: float | None = None,
    ) -> GroundReaction:
        """The `GroundReaction` of a motion in ``phase`` ("foot_flat" or "kick").

        Args:
            j: (8,) joint angles [rad].
            jd: (8,) joint rates [rad/s].
            jdd: (8,) joint accelerations [rad/s^2].
            phase: "foot_flat" or "kick".
            rear_contact_x: x (from M) of the other foot's rearmost point while it still rests
                on the ground (just after an exchange): the ground then pushes on both feet,
                and the support polygon runs from there to the toe tip.
        """
        Fx, Fz, My = self.wrench(j, jd, jdd)
        interval = self.intervals[phase]
        if rear_contact_x is not None and rear_contact_x < interval.low:
            interval = SupportInterval(rear_contact_x, interval.high)
        if Fz > 0.0:
            cop = -My / Fz
            ratio = abs(Fx) / Fz
            margin = min(cop - interval.low, interval.high - cop)
        else:
            cop, ratio, margin = float("nan"), float("inf"), float("-inf")
        return GroundReaction(
            np.array([Fx, Fz]), float(My), float(cop), float(ratio), float(margin)
        )
