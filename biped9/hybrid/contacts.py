"""The ground contacts: the points of the soles, their heights, and which of them touch.

Each foot touches the ground at three points of its sole (our reading of the paper's Figure 5,
docs/model.md): the heel point A, the metatarsal joint M and the toe tip B. Every point is a
unilateral contact: it may be in the air (height > 0) or on the ground, where the ground pushes
(normal force >= 0) and, in the ideal plant, holds it from sliding (sticking; the friction this
needs is reported against mu, not simulated). The set of points on the ground is the hybrid
system's discrete state.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from biped9.errors import UnknownNameError
from biped9.model.parameters import SIDES
from biped9.model.phase_model import RigidBodyDynamics
from biped9.model.urdf import check_side

#: The contact points of a sole, heel to toe.
SOLE_POINTS = ("A", "M", "B")
#: Every contact point of the robot, as frame names: left_A, left_M, left_B, right_A, ...
CONTACT_POINTS = tuple(f"{side}_{p}" for side in SIDES for p in SOLE_POINTS)
#: Rows of a frame's 6-D Jacobian: 0 is x (tangential), 2 is z (normal).
X, Z = 0, 2
_WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
#: A constraint row: (contact point, `X` or `Z`).
Row = tuple[str, int]


def point_side(point: str) -> str:
    """The foot a contact point belongs to ("left_B" -> "left").

    Raises:
        UnknownNameError: for a name that is not one of `CONTACT_POINTS`.
    """
    if point not in CONTACT_POINTS:
        raise UnknownNameError("contact point", point, CONTACT_POINTS)
    return point.split("_", 1)[0]


def sole_heights(model: RigidBodyDynamics, q: np.ndarray, side: str) -> np.ndarray:
    """Heights of the ``side`` sole's points A, M, B above the ground [m], (3,).

    ``model`` is any phase model whose base frame is the world's: an air model, or a
    fixed-base model whose support foot lies flat at the origin.
    """
    check_side(side)
    return np.array([model.frame_position(q, f"{side}_{p}")[1] for p in SOLE_POINTS])


def sole_height(model: RigidBodyDynamics, q: np.ndarray, side: str) -> float:
    """Height of the lowest point of the ``side`` sole [m] (see `sole_heights`)."""
    return float(sole_heights(model, q, side).min())


@dataclass(frozen=True)
class ContactSet:
    """The contact points that are on the ground.

    Attributes:
        points: names from `CONTACT_POINTS`, in that order.

    Raises:
        UnknownNameError: for a name that is not a contact point.
    """

    points: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for point in self.points:
            point_side(point)
        ordered = tuple(p for p in CONTACT_POINTS if p in self.points)
        object.__setattr__(self, "points", ordered)

    @classmethod
    def of(cls, *points: str) -> ContactSet:
        """The set of the given points ("left_A", "left_M", ...)."""
        return cls(tuple(points))

    @classmethod
    def flat(cls, side: str) -> ContactSet:
        """The ``side`` sole flat on the ground: its A, M and B."""
        check_side(side)
        return cls(tuple(f"{side}_{p}" for p in SOLE_POINTS))

    def __contains__(self, point: object) -> bool:
        return point in self.points

    def __len__(self) -> int:
        return len(self.points)

    def __or__(self, other: ContactSet) -> ContactSet:
        return ContactSet(self.points + other.points)

    def without(self, *points: str) -> ContactSet:
        """This set minus ``points``."""
        return ContactSet(tuple(p for p in self.points if p not in points))

    def on(self, side: str) -> tuple[str, ...]:
        """The points of the ``side`` foot in the set."""
        return _on(self.points, side)

    def holds_toe(self, side: str) -> bool:
        """Whether the ``side`` toe segment is held: both its M and its B are on the ground."""
        return f"{side}_M" in self.points and f"{side}_B" in self.points

    def is_flat(self, side: str) -> bool:
        """Whether the whole ``side`` sole (A, M and B) is on the ground."""
        return self.holds_toe(side) and f"{side}_A" in self.points

    def describe(self) -> str:
        """A short human-readable form: "left A M B, right B" ("air" when empty)."""
        parts = []
        for side in SIDES:
            on = [p.split("_", 1)[1] for p in self.on(side)]
            if on:
                parts.append(f"{side} {' '.join(on)}")
        return ", ".join(parts) if parts else "air"


@functools.cache
def _on(points: tuple[str, ...], side: str) -> tuple[str, ...]:
    """`ContactSet.on` (the walk asks it several times a tick: computed once per set)."""
    check_side(side)
    return tuple(p for p in points if p.startswith(f"{side}_"))


def held_both_ways(point: str, points: tuple[str, ...]) -> bool:
    """Whether ``point`` is a metatarsal joint M whose heel A and toe B are on the ground too.

    The sole does not fold upward at M (the foot's arch is a stop, as the paper's foot joint
    goes from 110 deg flat up to 130 deg in the kick, never below): with its heel and toe on the
    ground, M's row holds in both directions, pulling as the joint's stop when the ground would
    not push, and M never lifts off on its own.
    """
    side, name = point.split("_", 1)
    return name == "M" and f"{side}_A" in points and f"{side}_B" in points


def constraint_rows(
    model: RigidBodyDynamics, q: np.ndarray, points: tuple[str, ...], sticking: tuple[str, ...]
) -> tuple[list[Row], np.ndarray]:
    """The constraints of ``points`` resting on the ground, and their Jacobian.

    Every point's z row (the ground pushes, never pulls). A ``sticking`` foot (the support, and
    a landing foot from its first touch: the paper's eq. 4 stops the toe in x and z) also has one
    x row, at its first point on the ground: the ground holds it from sliding, and its points on
    the ground move together in x (a flat sole's A, M and B have one x-velocity), so one row
    holds it. The other foot (the old support after the exchange, resting on the ground until
    it lifts) is held in z only: frictionless, as in the paper, where it is in the air the
    instant the new support lands.

    Args:
        model: the model whose coordinates the rows are in.
        q: its configuration.
        points: the contact points, in `CONTACT_POINTS` order.
        sticking: the feet whose contacts stick.

    Returns:
        (rows, J) with J of shape (len(rows), nv).
    """
    rows = _rows(tuple(points), tuple(sticking))
    pin.computeJointJacobians(model.model, model.data, q)
    J = np.empty((len(rows), model.nv))
    for i, (p, axis) in enumerate(rows):
        J[i] = pin.getFrameJacobian(model.model, model.data, model.frame_id(p), _WORLD)[axis]
    return list(rows), J


@functools.cache
def _rows(points: tuple[str, ...], sticking: tuple[str, ...]) -> tuple[Row, ...]:
    """The rows of `constraint_rows` (they depend on the names only: computed once)."""
    rows: list[Row] = [(p, Z) for p in points]
    for side in SIDES:
        if side in sticking:
            rows += [(p, X) for p in points if point_side(p) == side][:1]
    return tuple(rows)


def heights_and_rates(
    model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, points: Sequence[str]
) -> tuple[dict[str, float], dict[str, float]]:
    """({point: height [m]}, {point: vertical velocity [m/s]}) of ``points``, one kinematics pass.

    ``model``'s base frame is the world's or a fixed-base tree's (as for `sole_heights`).
    """
    pm, data = model.model, model.data
    pin.forwardKinematics(pm, data, q, v)
    heights, rates = {}, {}
    for p in points:
        fid = model.frame_id(p)
        heights[p] = pin.updateFramePlacement(pm, data, fid).translation.item(2)
        rates[p] = pin.getFrameVelocity(pm, data, fid, _WORLD).linear.item(2)
    return heights, rates
