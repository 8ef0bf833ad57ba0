"""What MuJoCo's floor does to the soles: each contact point's force, and the support's reaction.

The six sole spheres (`biped9.mujoco.mjcf`) are named after the points A, M, B of each foot, so
MuJoCo's active contacts map one to one onto biped9's contact points
(`biped9.hybrid.contacts.CONTACT_POINTS`). A contact's force comes from ``mj_contactForce`` in
its frame (normal first) and is turned into the world's (F_x, F_z) on the foot; MuJoCo puts
the ground first in every sole-ground pair (its body, the world, comes first), so the normal
points from the ground into the sole and the force is the ground's push on the foot.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from biped9.hybrid.contacts import CONTACT_POINTS, point_side
from biped9.mujoco.model import MujocoBiped

#: A point counts as on the ground while MuJoCo's floor pushes on it with more than this [N]
#: (a contact inside the impedance's margin with no force is not a support).
LOADED_N = 1e-6


class Floor:
    """The contact forces of a `MujocoBiped`'s current ``data`` (module doc).

    Args:
        biped: the robot in MuJoCo; its ``data`` must have been through ``mj_forward`` (or a
            step) at the state of interest.
    """

    def __init__(self, biped: MujocoBiped) -> None:
        self._biped = biped
        self._mujoco: Any = biped._mujoco
        model = biped.model
        self._point_of_geom = {model.geom(f"{p}_sole").id: p for p in CONTACT_POINTS}
        self._ground = model.geom("ground").id
        self._site = {p: model.site(p).id for p in CONTACT_POINTS}
        self._wrench = np.zeros(6)

    def forces(self) -> dict[str, np.ndarray]:
        """The ground's force (F_x, F_z) [N] on every loaded contact point, by point name."""
        model, data = self._biped.model, self._biped.data
        forces: dict[str, np.ndarray] = {}
        for i in range(data.ncon):
            contact = data.contact[i]
            if contact.efc_address < 0:  # found by the collision, not in the constraint
                continue
            point = self._point_of_geom.get(contact.geom2)
            if point is None or contact.geom1 != self._ground:
                continue
            self._mujoco.mj_contactForce(model, data, i, self._wrench)
            world = contact.frame.reshape(3, 3).T @ self._wrench[:3]
            if world[2] > LOADED_N:
                forces[point] = forces.get(point, np.zeros(2)) + world[[0, 2]]
        return forces

    def toe_wrench(self, side: str) -> np.ndarray:
        """(F_x, F_z, M_y about M) [N, N, N m]: the weld's hold on the ``side`` toe ("held").

        The weld's rows' generalized force J_w^T f_w is the toe's planar wrench through the
        toe's Jacobian at M (x, z and pitch rows): solved for it by least squares (exact: the
        weld acts on the toe only).
        """
        model, data, mujoco = self._biped.model, self._biped.data, self._mujoco
        weld = model.equality(f"{side}_stance").id
        rows = (data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (data.efc_id == weld)
        if not rows.any():
            return np.zeros(3)
        J_efc = data.efc_J.reshape(data.nefc, model.nv)
        qfrc = J_efc[rows].T @ data.efc_force[rows]
        jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jacBody(model, data, jacp, jacr, model.body(f"{side}_toe").id)
        J_toe = np.vstack((jacp[0], jacp[2], jacr[1]))
        return np.linalg.lstsq(J_toe.T, qfrc, rcond=None)[0]

    def enable(self, points: tuple[str, ...], on: bool) -> None:
        """Let ``points``' spheres touch the ground or not (a welded toe's are the weld's)."""
        for point in points:
            self._biped.model.geom_contype[self._biped.model.geom(f"{point}_sole").id] = int(on)

    def touching(self) -> set[str]:
        """The points whose spheres touch the ground (MuJoCo's contacts, loaded or not yet)."""
        data = self._biped.data
        return {
            self._point_of_geom[data.contact[i].geom2]
            for i in range(data.ncon)
            if data.contact[i].geom2 in self._point_of_geom and data.contact[i].dist <= 0.0
        }

    def penetration(self) -> float:
        """How deep the deepest sole sphere is in the ground [m] (0 if none is)."""
        data = self._biped.data
        depths = [-data.contact[i].dist for i in range(data.ncon)]
        return max(0.0, *depths) if depths else 0.0

    def point_xz(self, point: str) -> np.ndarray:
        """(x, z) of contact point ``point`` (its site) in the world [m]."""
        return self._biped.data.site_xpos[self._site[point]][[0, 2]].copy()

    def sole_height(self, side: str) -> float:
        """Height of the ``side`` sole's lowest point (A, M or B) above the ground [m]."""
        return min(float(self.point_xz(p)[1]) for p in CONTACT_POINTS if point_side(p) == side)


def support_reaction(
    forces: dict[str, np.ndarray], points_x: dict[str, float], support: str
) -> tuple[np.ndarray, float, float, float]:
    """(F_x, F_z, M_y about the support M), the CoP from M, its margin, the friction ratio.

    The same figures as the ideal plant's (`biped9.sim.walk_log.WalkLog.support_reaction`),
    from the support sole's loaded points: the CoP is their forces' centre and its margin how
    far it lies inside their span (0 on one point; -inf with no load).

    Args:
        forces: (F_x, F_z) [N] per loaded point (`Floor.forces`).
        points_x: x of each of the support's points from its M [m].
        support: the support foot.
    """
    points = [p for p in forces if point_side(p) == support]
    xs = [points_x[p] for p in points]
    F_x = sum(float(forces[p][0]) for p in points)
    F_z = sum(float(forces[p][1]) for p in points)
    M_y = -sum(x * float(forces[p][1]) for x, p in zip(xs, points, strict=True))
    wrench = np.array([F_x, F_z, M_y])
    if F_z <= 0.0:
        return wrench, float("nan"), float("-inf"), float("inf")
    cop = -M_y / F_z
    return wrench, cop, min(cop - min(xs), max(xs) - cop), abs(F_x) / F_z
