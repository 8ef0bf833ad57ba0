"""Rigid-body dynamics of a Pinocchio model, and the biped's model for one support and phase.

`RigidBodyDynamics` wraps any ``pin.Model`` and its ``pin.Data`` (the controllers take it, so they
run on any fixed-base robot); `PhaseModel` adds what the biped's phase models carry. Both
evaluate, in the model's own base frame (the support toe's frame at M for the fixed-base phases,
the world for the air model), the terms of the paper's equation (2)/(8),
D(q) q'' + C(q, q') q' + G(q) = tau:
D by the CRBA, C as Pinocchio's Coriolis matrix (so D' - 2C is skew, the property eq. (9) uses)
and G as the generalized gravity. Points are returned in the sagittal plane as (x, z).

The methods are thin: frame ids are looked up once, when the model is wrapped, and the shapes of
the inputs are only inspected when Pinocchio refuses them (to say which input was wrong), so a
call costs little more than the bare Pinocchio call (``scripts/bench_model.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from biped9.errors import ShapeError, UnknownNameError

PHASES = ("foot_flat", "kick", "air")
_WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
#: Rows of a 6-D spatial quantity that live in the sagittal plane: x, z (linear); a slice, so
#: selecting them makes a view, not a copy.
_PLANE_LINEAR = slice(0, 3, 2)


class RigidBodyDynamics:
    """D, C, G, forward/inverse dynamics and planar kinematics of one Pinocchio model.

    Args:
        model: the Pinocchio model (not modified).
        data: its data; a new one when omitted (scratch space, not thread-safe).
    """

    def __init__(self, model: pin.Model, data: pin.Data | None = None) -> None:
        self.model = model
        self.data = data if data is not None else model.createData()
        self._index_frames()

    def _index_frames(self) -> None:
        # first frame of each name wins, as in Model.getFrameId
        self._frame_ids: dict[str, int] = {}
        for i, frame in enumerate(self.model.frames):
            self._frame_ids.setdefault(frame.name, i)
        # `frame_ids` per tuple of names: a tick asks for the same soles each time
        self._frame_id_lists: dict[tuple[str, ...], tuple[int, ...]] = {}

    @property
    def nq(self) -> int:
        """Size of the configuration vector."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Size of the velocity vector."""
        return int(self.model.nv)

    @property
    def frame_names(self) -> tuple[str, ...]:
        """All frame names of the model."""
        return tuple(f.name for f in self.model.frames)

    def frame_id(self, name: str) -> int:
        """Pinocchio's index of frame ``name``.

        Raises:
            UnknownNameError: listing the frames, for a name the model does not have.
        """
        try:
            return self._frame_ids[name]
        except (KeyError, TypeError):
            raise UnknownNameError("frame", name, self.frame_names) from None

    def _bad_input(self, error: Exception, **arrays: Any) -> Exception:
        """The `ShapeError` that explains why Pinocchio refused ``arrays``, else ``error``."""
        sizes = {"q": self.nq, "a": self.nv, "tau": self.nv, "v": self.nv}
        for name, value in arrays.items():
            expected = (sizes[name],)
            if not isinstance(value, np.ndarray):
                return ShapeError(
                    f"expected {name} as a numpy array of shape {expected}, "
                    f"got {type(value).__name__} of shape {np.shape(value)}"
                )
            if value.shape != expected and value.shape != (expected[0], 1):
                return ShapeError(f"expected {name} of shape {expected}, got {value.shape}")
        return error

    # --- the terms of eq. (2): D, C, G --------------------------------------------------------
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """D(q): (nv, nv) joint-space inertia matrix, by the CRBA (symmetric)."""
        try:
            return pin.crba(self.model, self.data, q)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q) from None

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """C(q, v): (nv, nv) Coriolis matrix with D' - 2C skew-symmetric (paper eq. 9)."""
        try:
            return pin.computeCoriolisMatrix(self.model, self.data, q, v)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q, v=v) from None

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """G(q): (nv,) generalized gravity [N m]."""
        try:
            return pin.computeGeneralizedGravity(self.model, self.data, q)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q) from None

    def nonlinear_effects(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """C(q, v) v + G(q): (nv,) by the RNEA."""
        try:
            return pin.nonLinearEffects(self.model, self.data, q, v)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q, v=v) from None

    def forward_dynamics(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The accelerations q'' = D^-1 (tau - C v - G): (nv,) by the ABA."""
        try:
            return pin.aba(self.model, self.data, q, v, tau)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q, v=v, tau=tau) from None

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """The torques tau = D a + C v + G: (nv,) by the RNEA."""
        try:
            return pin.rnea(self.model, self.data, q, v, a)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q, v=v, a=a) from None

    # --- kinematics ---------------------------------------------------------------------------
    def _placement(self, q: np.ndarray, name: str) -> pin.SE3:
        fid = self.frame_id(name)
        try:
            pin.forwardKinematics(self.model, self.data, q)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q) from None
        return pin.updateFramePlacement(self.model, self.data, fid)

    def frame_position(self, q: np.ndarray, name: str) -> np.ndarray:
        """(x, z) of frame ``name`` [m]."""
        return self._placement(q, name).translation[_PLANE_LINEAR].copy()

    def frame_ids(self, names: tuple[str, ...] | list[str]) -> tuple[int, ...]:
        """Pinocchio's indices of frames ``names`` (`frame_id`; a tuple's are looked up once).

        Raises:
            UnknownNameError: for a name the model does not have.
        """
        ids = self._frame_id_lists.get(names) if isinstance(names, tuple) else None
        if ids is None:
            ids = tuple(self.frame_id(name) for name in names)
            if isinstance(names, tuple):
                self._frame_id_lists[names] = ids
        return ids

    def _frames_at(self, q: np.ndarray, names: tuple[str, ...] | list[str]) -> tuple[int, ...]:
        """The frames' ids, after a kinematics pass at ``q``."""
        ids = self.frame_ids(names)
        try:
            pin.forwardKinematics(self.model, self.data, q)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q) from None
        return ids

    def frame_positions(self, q: np.ndarray, names: tuple[str, ...] | list[str]) -> np.ndarray:
        """(len(names), 2): (x, z) of each frame [m] in one kinematics pass (`frame_position`)."""
        return np.array(self.frame_points(q, names), dtype=float).reshape(len(names), 2)

    def frame_points(
        self, q: np.ndarray, names: tuple[str, ...] | list[str]
    ) -> list[tuple[float, float]]:
        """`frame_positions` as (x, z) pairs of Python floats.

        For a few points read as floats, not written into an array: ~40 % cheaper a call.
        """
        ids = self._frames_at(q, names)
        model, data = self.model, self.data
        points = []
        for fid in ids:
            x, _, z = pin.updateFramePlacement(model, data, fid).translation.tolist()
            points.append((x, z))
        return points

    def frame_xs(self, q: np.ndarray, names: tuple[str, ...] | list[str]) -> list[float]:
        """The x of each frame [m]: `frame_positions`' first column, as Python floats.

        Read as one float per frame, not sliced into an array: ~40 % cheaper a tick.
        """
        ids = self._frames_at(q, names)
        model, data = self.model, self.data
        return [pin.updateFramePlacement(model, data, fid).translation.item(0) for fid in ids]

    def frame_pitch(self, q: np.ndarray, name: str) -> float:
        """Pitch of frame ``name`` about +y [rad] (0 when the link is as in the upright pose)."""
        R = self._placement(q, name).rotation
        return float(np.arctan2(R[0, 2], R[0, 0]))

    def frame_velocity(self, q: np.ndarray, v: np.ndarray, name: str) -> np.ndarray:
        """(x', z', pitch') of frame ``name``: its origin's velocity and its pitch rate."""
        fid = self.frame_id(name)
        try:
            pin.forwardKinematics(self.model, self.data, q, v)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q, v=v) from None
        twist = pin.getFrameVelocity(self.model, self.data, fid, _WORLD)
        return np.array([twist.linear[0], twist.linear[2], twist.angular[1]])

    def frame_state(self, q: np.ndarray, v: np.ndarray, name: str) -> tuple[np.ndarray, np.ndarray]:
        """((x, z, pitch), (x', z', pitch')) of frame ``name``, in one kinematics pass.

        The same numbers as `frame_position`, `frame_pitch` and `frame_velocity`.
        """
        fid = self.frame_id(name)
        try:
            pin.forwardKinematics(self.model, self.data, q, v)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q, v=v) from None
        placement = pin.updateFramePlacement(self.model, self.data, fid)
        x, _, z = placement.translation
        R = placement.rotation
        twist = pin.getFrameVelocity(self.model, self.data, fid, _WORLD)
        pose = np.array([x, z, np.arctan2(R[0, 2], R[0, 0])])
        return pose, np.array([twist.linear[0], twist.linear[2], twist.angular[1]])

    def contact_jacobian(self, q: np.ndarray, name: str) -> np.ndarray:
        """J: (2, nv) with (x', z') of the point ``name`` = J v (the paper's J_a of eq. 3-6)."""
        try:
            fid = self._frame_ids[name]
        except (KeyError, TypeError):
            raise UnknownNameError("frame", name, self.frame_names) from None
        try:
            J = pin.computeFrameJacobian(self.model, self.data, q, fid, _WORLD)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q) from None
        return J[_PLANE_LINEAR]  # a view of the fresh (6, nv) array Pinocchio returned

    def center_of_mass(self, q: np.ndarray) -> np.ndarray:
        """(x, z) of the whole robot's c.o.g., the fixed base's toe included [m]."""
        try:
            tree_com = pin.centerOfMass(self.model, self.data, q)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q) from None
        base = self.model.inertias[0]  # the support toe, merged into the universe when fixed
        tree_mass = self.data.mass[0]
        com = (tree_mass * tree_com + base.mass * base.lever) / (tree_mass + base.mass)
        return com[_PLANE_LINEAR].copy()

    def energy(self, q: np.ndarray, v: np.ndarray) -> tuple[float, float]:
        """(kinetic, potential) energy [J]; potential is m g z_cog (zero at the base height)."""
        try:
            kinetic = pin.computeKineticEnergy(self.model, self.data, q, v)
            potential = pin.computePotentialEnergy(self.model, self.data, q)
        except (ValueError, TypeError) as error:
            raise self._bad_input(error, q=q, v=v) from None
        return float(kinetic), float(potential)

    @property
    def total_mass(self) -> float:
        """Mass of all bodies, the base's included [kg]."""
        return float(sum(inertia.mass for inertia in self.model.inertias))


@dataclass
class PhaseModel(RigidBodyDynamics):
    """The biped's Pinocchio model for one (support, phase), built once and evaluated many times.

    Attributes:
        support: the support foot, "left" or "right".
        phase: "foot_flat" (7 dof), "kick" (8 dof) or "air" (11 dof: x, z, pitch of the support
            toe's frame at M, then the 8 joints).
        model: the Pinocchio model.
        data: its data (the model's scratch space; not thread-safe).
        joint_names: names of the actuated joints, in the order of q (after the root for "air").
    """

    support: str
    phase: str
    model: pin.Model
    data: pin.Data = field(repr=False)
    joint_names: tuple[str, ...]

    def __post_init__(self) -> None:
        self._index_frames()


def check_phase(phase: str) -> None:
    """Raise `UnknownNameError` unless ``phase`` is one of `PHASES`."""
    if phase not in PHASES:
        raise UnknownNameError("phase", phase, PHASES)
