"""The desired motion handed to a controller at one instant: q_d, q_d', q_d''.

`check_state` checks that a controller's state and reference fit its model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped9.errors import ShapeError, check_shape
from biped9.model import RigidBodyDynamics

_FIELDS = ("q", "qd", "qdd")


@dataclass(frozen=True, eq=False)
class Reference:
    """Desired joint positions, velocities and accelerations at one instant (paper eq. 10-13).

    The arrays are copied to read-only float arrays, so a reference cannot change after it is
    handed to a controller (`handed_over` makes the arrays it is given read-only, uncopied).

    Attributes:
        q: (nv,) desired joint angles q_d [rad].
        qd: (nv,) desired joint velocities q_d' [rad/s].
        qdd: (nv,) desired joint accelerations q_d'' [rad/s^2].

    Raises:
        ShapeError: unless the three are 1-D and of the same shape.

    Example:
        >>> ref = Reference(q=[0.1, 0.2], qd=[0.0, 0.0], qdd=[0.0, 0.0])
        >>> ref.nv
        2
    """

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray

    def __post_init__(self) -> None:
        for name in _FIELDS:
            array = np.array(getattr(self, name), dtype=float)
            array.flags.writeable = False
            object.__setattr__(self, name, array)
        if self.q.ndim != 1:
            raise ShapeError(f"expected reference q of shape (nv,), got {self.q.shape}")
        for name in _FIELDS[1:]:
            shape = getattr(self, name).shape
            if shape != self.q.shape:
                raise ShapeError(f"expected reference {name} of shape {self.q.shape}, got {shape}")

    @property
    def nv(self) -> int:
        """Number of joints the reference is for."""
        return int(self.q.shape[0])

    @classmethod
    def handed_over(cls, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> Reference:
        """A reference of three C-contiguous float (nv,) arrays that nothing else holds, unchecked.

        They are made read-only, not copied or checked: for a control tick, which makes the
        arrays for the reference alone, and where the constructor's copies and checks cost
        more (~10 us) than the control law's arithmetic.
        """
        ref = object.__new__(cls)
        q.flags.writeable = qd.flags.writeable = qdd.flags.writeable = False
        object.__setattr__(ref, "q", q)
        object.__setattr__(ref, "qd", qd)
        object.__setattr__(ref, "qdd", qdd)
        return ref

    @classmethod
    def hold(cls, q: np.ndarray) -> Reference:
        """A set point: hold ``q`` (zero desired velocity and acceleration).

        Args:
            q: (nv,) joint angles to hold [rad].
        """
        q = np.asarray(q, dtype=float)
        return cls(q=q, qd=np.zeros_like(q), qdd=np.zeros_like(q))


def check_state(
    model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, ref: Reference
) -> tuple[np.ndarray, np.ndarray]:
    """Check a controller's inputs against ``model``; return q and v as C-contiguous float arrays.

    Raises:
        ShapeError: naming the array and giving the expected and actual shapes.
    """
    q = np.ascontiguousarray(q, dtype=float)
    v = np.ascontiguousarray(v, dtype=float)
    nv = model.nv
    check_shape("q", q, (model.nq,))
    check_shape("v", v, (nv,))
    if ref.q.shape != (nv,):
        raise ShapeError(f"expected reference of shape ({nv},), got {ref.q.shape}")
    return q, v
