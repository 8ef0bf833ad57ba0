"""The biped's Poincare section: the states just after a touchdown's exchange, in a chart.

Just after the exchange the robot is the air model rooted at the new support's toe (11 dof),
with some contact points resting on the ground: the landed foot's, sticking (eq. 4), and the
old support's, frictionless. Its horizontal place does not matter (the ground is level), so a
state is z = (q_air[1:], v_air), (21,), in the support-relabelled coordinates. The resting points
fix some of it: each point's height is 0 and each contact row's velocity J v is 0 (the plastic
impact, eqs. 3-6). These states form a manifold M of dimension m = 21 - rows - points (14 for
the closed loop's landing on its toe tip with the old toe still down).

The section's coordinates are a chart of M: y = B^T (z - z0), (m,), with B an orthonormal basis of
M's tangent at an origin z0 on M; a y is read back as the z on M with B^T (z - z0) = y (Newton on
the constraints together with the chart's equations). A return map in y is then a map of R^m to
itself whose Jacobian's eigenvalues are the multipliers, with no directions the section cannot
hold.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from biped9.hybrid.contacts import CONTACT_POINTS, ContactSet, constraint_rows, point_side
from biped9.hybrid.events import TOUCHDOWN_DEPTH_M
from biped9.hybrid.plant import Plant, PlantState
from biped9.model.urdf import other_side
from biped9.stability.errors import ReturnMapFailedError

#: Newton on the chart stops when the constraints and the chart hold to this [m, m/s, rad].
CHART_TOL = 1e-12
#: Newton iterations the chart may take (it converges quadratically from a nearby state).
CHART_ITERATIONS = 20
#: Difference step of the constraints' Jacobian (cheap kinematics, no walking) [m, rad, rad/s].
CONSTRAINT_STEP = 1e-7


def mirrored(contacts: ContactSet) -> ContactSet:
    """The same points on the other feet ("left_B" <-> "right_B")."""
    points = contacts.points
    return ContactSet.of(*(f"{other_side(point_side(p))}{p[p.index('_') :]}" for p in points))


@dataclass(frozen=True, eq=False)
class BipedSection:
    """The section of the states just after a touchdown of ``support``, resting on ``contacts``.

    Attributes:
        plant: the true robot's plant.
        support: the new support foot (the root of the coordinates).
        contacts: the points resting on the ground just after the exchange.
        sticking: the feet whose contacts stick (the new support).
        origin: (21,) z0, the chart's origin on the section.
        basis: (21, m) B, an orthonormal basis of the section's tangent at z0.
    """

    plant: Plant
    support: str
    contacts: ContactSet
    sticking: tuple[str, ...]
    origin: np.ndarray
    basis: np.ndarray

    @classmethod
    def through(cls, plant: Plant, support: str, state: PlantState) -> BipedSection:
        """The section through ``state``, a state just after ``support`` landed, as origin."""
        z0 = full_coordinates(plant, state, support)
        contacts, sticking = state.mode.contacts, state.mode.sticking
        constraints = functools.partial(_constraints, plant, support, contacts, sticking)
        jacobian = _constraint_jacobian(constraints, z0)
        basis = scipy.linalg.null_space(jacobian)
        return cls(plant, support, contacts, sticking, z0, basis)

    @property
    def dimension(self) -> int:
        """m, the section's dimension."""
        return int(self.basis.shape[1])

    def chart(self, z: np.ndarray) -> np.ndarray:
        """(m,) y = B^T (z - z0) of a state z (21,) on the section."""
        return np.asarray(self.basis.T @ (z - self.origin))

    def point(self, y: np.ndarray) -> np.ndarray:
        """(21,) the state z on the section whose chart coordinates are ``y`` (m,).

        Raises:
            ReturnMapFailedError: no such state near the chart's origin (Newton did not
                converge: y is too far out for the section's chart).
        """
        z = self.origin + self.basis @ y
        for _ in range(CHART_ITERATIONS):
            residual = np.concatenate((self.constraints(z), self.chart(z) - y))
            if np.max(np.abs(residual)) <= CHART_TOL:
                return z
            jacobian = np.vstack(
                (
                    _constraint_jacobian(self.constraints, z),
                    self.basis.T,
                )
            )
            z = z - np.linalg.solve(jacobian, residual)
        raise ReturnMapFailedError(
            f"no state on the section has chart coordinates |y| = {np.linalg.norm(y):.3g} "
            f"(the constraints' Newton did not converge)"
        )

    def constraints(self, z: np.ndarray) -> np.ndarray:
        """The heights [m] of the resting points and their rows' velocities [m/s] at z (21,)."""
        return _constraints(self.plant, self.support, self.contacts, self.sticking, z)

    def state(self, y: np.ndarray) -> PlantState:
        """The plant's state on the section at chart coordinates ``y`` (m,), in its mode.

        Raises:
            ReturnMapFailedError: no state of the chart there, or one with a point that is not
                resting on the ground deeper than `TOUCHDOWN_DEPTH_M` below it (a landing grazes
                the section: its other sole points are a few um up, so a large perturbation puts
                them into the ground).
        """
        q_air, v_air = air_coordinates(self.point(y))
        air = self.plant.robot.model(self.support, "air")
        for point in CONTACT_POINTS:
            height = air.frame_position(q_air, point)[1]
            # as deep as the walk lets a point in the air be before it touches down (a landing
            # state had its M 1.7e-12 m down)
            if point not in self.contacts and height < -TOUCHDOWN_DEPTH_M:
                raise ReturnMapFailedError(
                    f"{point} is {-height * 1e6:.3g} um below the ground at |y| = "
                    f"{np.linalg.norm(y):.3g}"
                )
        mode = self.plant.mode_for(self.contacts, self.sticking, q_air, self.support)
        return self.plant.from_air(mode, q_air, v_air, self.support)


def full_coordinates(plant: Plant, state: PlantState, support: str) -> np.ndarray:
    """(21,) z = (q_air[1:], v_air) of ``state`` in the air model rooted at ``support``."""
    q_air, v_air = plant.to_air(state, support)
    return np.concatenate((q_air[1:], v_air))


def air_coordinates(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(q_air, v_air), (11,) each, of z (21,), with the root's horizontal place at 0."""
    return np.concatenate(([0.0], z[:10])), z[10:].copy()


def _constraints(
    plant: Plant,
    support: str,
    contacts: ContactSet,
    sticking: tuple[str, ...],
    z: np.ndarray,
) -> np.ndarray:
    air = plant.robot.model(support, "air")
    q_air, v_air = air_coordinates(z)
    heights = [air.frame_position(q_air, p)[1] for p in contacts.points]
    _, J = constraint_rows(air, q_air, contacts.points, sticking)
    return np.concatenate((heights, J @ v_air))


def _constraint_jacobian(
    constraints: Callable[[np.ndarray], np.ndarray], z: np.ndarray
) -> np.ndarray:
    """The Jacobian of ``constraints`` (z -> (rows + points,)) at z by central differences."""
    columns = []
    for i in range(z.size):
        dz = np.zeros(z.size)
        dz[i] = CONSTRAINT_STEP
        columns.append((constraints(z + dz) - constraints(z - dz)) / (2.0 * CONSTRAINT_STEP))
    return np.stack(columns, axis=1)
