"""The true robot on the ground: its dynamics for every set of contacts, in one state.

The plant's continuous state is the whole robot in the world. How it is integrated depends on
the contacts (`PlantMode`): when a foot's toe segment is held (its M and B on the ground), the
robot is that foot's fixed-base phase model (`Robot.model(side, "foot_flat" | "kick")`, exact,
no drift); the contacts of the other foot, or all contacts when no toe is held (the robot pivots
on a point, or is in the air), are constraint rows on the tree, solved with the dynamics by
Pinocchio's constrained forward dynamics (the KKT system of M a + b = tau + J^T lambda,
J a + J' v = 0). Relabelling the tree (another root foot) only changes coordinates: every
point keeps its place and velocity (`to_air`, `from_air`).

Contact forces come from one formula in every mode: the air model's inverse dynamics of the
motion, RNEA(q, v, a) - tau = J_c^T lambda, solved for the contact points' forces.

(Longer than most modules, ~430 lines, on purpose: the modes, their tree coordinates, the
dynamics, the contact forces and the drift projection all work on the same per-mode tree and
its anchors; apart, each would need the others' coordinate maps.)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin
from scipy.linalg.lapack import dpotrf, dpotrs

from biped9.errors import Biped9Error
from biped9.hybrid.contacts import (
    CONTACT_POINTS,
    ContactSet,
    Row,
    X,
    Z,
    constraint_rows,
    held_both_ways,
)
from biped9.hybrid.integrator import Acceleration
from biped9.hybrid.lcp import solve_contact_rows
from biped9.model.coordinates import swap_support
from biped9.model.phase_model import PhaseModel
from biped9.model.robot import Robot
from biped9.model.urdf import other_side
from biped9.native import dot_in_order

_WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
#: A fixed-base tree is entered only from a state whose root is at rest on the ground: setting
#: its residual pose and velocity to zero may move no point by more than this [m, m/s]
#: (`PlantState.snap` says how far it did).
ROOT_TOL = 1e-8


class PlantStateError(Biped9Error):
    """A state does not fit the mode it is put in (a bug, not a user error)."""


@dataclass(frozen=True)
class PlantMode:
    """How the plant is integrated while a set of contacts holds.

    Attributes:
        contacts: the points on the ground.
        side: the foot the tree is rooted at.
        phase: the tree: "foot_flat" (the side's sole flat: A, M, B), "kick" (its toe held:
            M, B) or "air" (no toe held: a planar floating root at the side's toe).
        sticking: the feet whose contacts stick (`contacts.constraint_rows`): the support, and
            a landing foot until it is flat.
        rows: the constraints beyond the tree's own, (frame, axis) with axis `X` or `Z`.
        anchors: (len(rows),) where each row's coordinate is held: 0 for z, the point's x at
            the mode's start for x [m] (in the tree's base frame).
    """

    contacts: ContactSet
    side: str
    phase: str
    sticking: tuple[str, ...]
    rows: tuple[Row, ...]
    anchors: tuple[float, ...]

    def describe(self) -> str:
        """A summary such as "left kick + right_B"."""
        extra = sorted({frame for frame, _ in self.rows})
        return f"{self.side} {self.phase}" + (f" + {' '.join(extra)}" if extra else "")


@dataclass(frozen=True)
class PlantState:
    """The plant's continuous state in its mode's coordinates.

    Attributes:
        mode: the `PlantMode`.
        q: tree coordinates (7, 8 or 11).
        v: their rates.
        x_base: world x of the tree's root (the side's M) for fixed-base trees [m]; 0 for air.
        snap: how far entering this state's fixed-base tree moved any point of the robot (or
            changed its velocity), at most [m, m/s]: the landed root's residual height, pitch
            and rates, which the tree sets to zero (0 for air).
    """

    mode: PlantMode
    q: np.ndarray
    v: np.ndarray
    x_base: float = 0.0
    snap: float = 0.0

    def __init__(
        self, mode: PlantMode, q: np.ndarray, v: np.ndarray, x_base: float = 0.0, snap: float = 0.0
    ) -> None:
        # a frozen dataclass's own __init__ sets each field by object.__setattr__ (~1,000
        # instructions each): the walk builds a state per substep
        self.__dict__.update(mode=mode, q=q, v=v, x_base=x_base, snap=snap)


class Plant:
    """The true robot's hybrid dynamics (module doc).

    Args:
        robot: the true robot.
    """

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self._air = {side: robot.model(side, "air") for side in ("left", "right")}
        self._trees: dict[tuple[str, str], PhaseModel] = {}
        # the last state `to_air` converted, per side, and its (q, v) there
        self._world: dict[str, tuple[PlantState, np.ndarray, np.ndarray]] = {}
        # the last fixed-base mode's force slots and solver (`_force_solver`)
        self._solver: tuple[PlantMode, tuple[int, ...], np.ndarray] | None = None
        # the last mode asked for its contact forces, and what they need of it (`force_plan`)
        self._plan: _ForcePlan | None = None

    # --- modes ---------------------------------------------------------------------------------
    def tree(self, mode: PlantMode) -> PhaseModel:
        """The Pinocchio model the mode integrates."""
        key = (mode.side, mode.phase)
        tree = self._trees.get(key)
        if tree is None:
            tree = self._trees[key] = self.robot.model(mode.side, mode.phase)
        return tree

    def mode_for(
        self,
        contacts: ContactSet,
        sticking: tuple[str, ...],
        q_air: np.ndarray,
        side_of_q: str,
        prefer: str | None = None,
    ) -> PlantMode:
        """The mode for ``contacts`` with the ``sticking`` feet held from sliding.

        The tree is the fixed-base phase model of a sticking foot whose toe is held (``prefer``
        first, then the other), else the air model rooted at ``prefer``; the other contacts are
        rows (`contacts.constraint_rows`).

        Args:
            contacts: the points on the ground.
            sticking: the feet whose contacts stick.
            q_air: (11,) the current configuration in the air model rooted at ``side_of_q``
                (to place the x anchors).
            side_of_q: the root of ``q_air``.
            prefer: the foot to root the tree at (default: ``side_of_q``).
        """
        prefer = prefer if prefer is not None else side_of_q
        sticking = tuple(sticking)
        held = [s for s in (prefer, other_side(prefer)) if s in sticking and contacts.holds_toe(s)]
        side = held[0] if held else prefer
        if held:
            phase = "foot_flat" if contacts.is_flat(side) else "kick"
            implied = set(contacts.on(side))
        else:
            phase, implied = "air", set()
        q_side = (
            q_air
            if side_of_q == side
            else swap_support(self.robot, side_of_q, q_air, np.zeros(11))[0]
        )
        mode = PlantMode(contacts, side, phase, sticking, (), ())
        q_tree, _ = self._tree_q(mode, q_side)
        model = self.tree(mode)
        free = tuple(p for p in contacts.points if p not in implied)
        # a held toe sticks by being the tree's fixed base: its own x row is implied
        rows, _ = constraint_rows(
            model, q_tree, free, tuple(s for s in sticking if phase == "air" or s != side)
        )
        anchors = tuple(
            float(model.frame_position(q_tree, f)[0]) if axis == X else 0.0 for f, axis in rows
        )
        return PlantMode(contacts, side, phase, sticking, tuple(rows), anchors)

    # --- coordinates ---------------------------------------------------------------------------
    def _tree_q(self, mode: PlantMode, q_side: np.ndarray) -> tuple[np.ndarray, float]:
        if mode.phase == "air":
            return q_side.copy(), 0.0
        j = q_side[3:]
        return (j[1:].copy() if mode.phase == "foot_flat" else j.copy()), float(q_side[0])

    def to_air(self, state: PlantState, side: str) -> tuple[np.ndarray, np.ndarray]:
        """(q, v) of the air model rooted at ``side``'s toe: the whole robot in the world, (11,)."""
        _, q_air, v_air = self._air_of(state, side)
        return q_air.copy(), v_air.copy()

    def _air_of(self, state: PlantState, side: str) -> tuple[PlantState, np.ndarray, np.ndarray]:
        """`to_air`'s memo of ``state``: (state, q, v), arrays that no one may write.

        The walk asks for the same state's coordinates several times per tick (its contact
        forces, then its joints): converted once.
        """
        memo = self._world.get(side)
        if memo is None or memo[0] is not state:
            q_air, v_air = self._own_air(state)
            if side != state.mode.side:
                q_air, v_air = swap_support(self.robot, state.mode.side, q_air, v_air)
            elif state.mode.phase == "air":  # the state's own arrays: the memo keeps its copy
                q_air, v_air = q_air.copy(), v_air.copy()
            memo = self._world[side] = (state, q_air, v_air)
        return memo

    def _own_air(self, state: PlantState) -> tuple[np.ndarray, np.ndarray]:
        """(q, v) of the air model rooted at the mode's side; the state's own arrays for air."""
        if state.mode.phase == "air":
            return state.q, state.v
        # the root (x_base, 0, 0) and, for a flat foot, the locked metatarsal at 0
        q_air = _padded(state.q)
        q_air[0] = state.x_base
        return q_air, _padded(state.v)

    def from_air(
        self, mode: PlantMode, q_air: np.ndarray, v_air: np.ndarray, side_of_q: str
    ) -> PlantState:
        """The state in ``mode``'s coordinates from the ``side_of_q``-rooted air model's.

        Raises:
            PlantStateError: if ``mode`` fixes a root the state does not have at rest on the
                ground (beyond `ROOT_TOL`).
        """
        if side_of_q != mode.side:
            q_air, v_air = swap_support(self.robot, side_of_q, q_air, v_air)
        if mode.phase == "air":
            return PlantState(mode, q_air.copy(), v_air.copy(), 0.0)
        q_tree, x_base = self._tree_q(mode, q_air)
        jd = v_air[3:]
        v_tree = (jd[1:] if mode.phase == "foot_flat" else jd).copy()
        snapped = PlantState(mode, q_tree, v_tree, x_base)
        snap = self._moved(mode.side, (q_air, v_air), self.to_air(snapped, mode.side))
        if snap > ROOT_TOL:
            raise PlantStateError(
                f"the {mode.side} toe is not at rest on the ground for mode {mode.describe()} "
                f"(a point would move by {snap:.2e}: root x, z, pitch, mtp "
                f"{np.round(q_air[:4], 12).tolist()}, rates {np.round(v_air[:4], 12).tolist()})"
            )
        return replace(snapped, snap=snap)

    def _moved(
        self,
        side: str,
        before: tuple[np.ndarray, np.ndarray],
        after: tuple[np.ndarray, np.ndarray],
    ) -> float:
        """How far any contact point or the trunk's top moved, or changed its velocity [m, m/s]."""
        air = self._air[side]
        (q0, v0), (q1, v1) = before, after
        moved = 0.0
        for frame in (*CONTACT_POINTS, "trunk_top"):
            place = air.frame_position(q0, frame) - air.frame_position(q1, frame)
            speed = air.frame_velocity(q0, v0, frame)[:2] - air.frame_velocity(q1, v1, frame)[:2]
            moved = max(moved, float(np.abs(place).max()), float(np.abs(speed).max()))
        return moved

    def tree_torque(self, mode: PlantMode, tau: np.ndarray, side_of_tau: str) -> np.ndarray:
        """The tree's generalized forces from the 8 joint torques of the ``side_of_tau`` chain."""
        tau = tau if side_of_tau == mode.side else -tau[::-1]
        if mode.phase == "air":
            return np.concatenate((np.zeros(3), tau))
        return tau[1:].copy() if mode.phase == "foot_flat" else tau.copy()

    # --- dynamics ------------------------------------------------------------------------------
    def _jacobian(self, mode: PlantMode, q: np.ndarray) -> np.ndarray:
        """J (rows, nv) of the mode's rows at q."""
        model = self.tree(mode)
        pm, data = model.model, model.data
        pin.computeJointJacobians(pm, data, q)
        J = np.empty((len(mode.rows), model.nv))
        for i, (frame, axis) in enumerate(mode.rows):
            J[i] = pin.getFrameJacobian(pm, data, model.frame_id(frame), _WORLD)[axis]
        return J

    def _rows(self, mode: PlantMode, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """J (rows, nv) and J' v (rows,) of the mode's rows at (q, v)."""
        J = self._jacobian(mode, q)
        model = self.tree(mode)
        pm, data = model.model, model.data
        pin.forwardKinematics(pm, data, q, v, np.zeros(model.nv))
        drift = np.array(
            [
                pin.getFrameClassicalAcceleration(pm, data, model.frame_id(f), _WORLD).linear[axis]
                for f, axis in mode.rows
            ]
        )
        return J, drift

    def acceleration(
        self, mode: PlantMode, q: np.ndarray, v: np.ndarray, tau_tree: np.ndarray
    ) -> np.ndarray:
        """The tree's accelerations under ``tau_tree`` with the mode's rows held."""
        model = self.tree(mode)
        if not mode.rows:
            return pin.aba(model.model, model.data, q, v, tau_tree)
        J, drift = self._rows(mode, q, v)
        return pin.forwardDynamics(model.model, model.data, q, v, tau_tree, J, drift, 0.0).copy()

    def dynamics(self, mode: PlantMode, tau_tree: np.ndarray) -> Acceleration:
        """`acceleration` under the held ``tau_tree`` as f(t, q, v), for `integrator.rk4_step`.

        Without rows it is the tree's ABA itself, without the `acceleration` and `tree` calls
        around it: RK4 calls it three times a substep, and the walk is mostly in such modes.
        """
        if mode.rows:
            return lambda _t, q, v: self.acceleration(mode, q, v, tau_tree)
        model = self.tree(mode)
        pm, data, aba = model.model, model.data, pin.aba
        return lambda _t, q, v: aba(pm, data, q, v, tau_tree)

    def contact_forces(
        self, state: PlantState, a: np.ndarray, tau: np.ndarray, side_of_tau: str
    ) -> dict[str, np.ndarray]:
        """The ground's force (F_x, F_z) [N] on each contact point of the mode.

        The air model's RNEA of the motion, minus the joint torques, is what the ground gives:
        J_c^T lambda. A foot's x force is carried by its first point on the ground
        (`contacts.constraint_rows`; the foot's total is what friction is checked against).

        Args:
            state: the plant's state.
            a: the tree's accelerations at that state (`acceleration`).
            tau: the 8 joint torques of the ``side_of_tau`` chain.
            side_of_tau: the chain ``tau`` is ordered in.
        """
        mode = state.mode
        if not mode.contacts.points:
            return {}
        plan = self.force_plan(mode)
        _, q_air, v_air = self._air_of(state, mode.side)
        a_air, a_tail = plan.a_air, plan.a_tail
        if a_air is None or a_tail is None:  # an air mode: its own
            a_air = a
        else:  # the fixed base's accelerations are zero: only the tail is written
            a_tail[...] = a
        generalized = pin.rnea(plan.model, plan.data, q_air, v_air, a_air)
        generalized[3:] -= tau if side_of_tau == mode.side else -tau[::-1]
        return self.forces_of(mode, q_air, generalized)

    def forces_of(
        self, mode: PlantMode, q_air: np.ndarray, generalized: np.ndarray
    ) -> dict[str, np.ndarray]:
        """`contact_forces` from the ground's generalized force J_c^T lambda (11,) at ``q_air``.

        lambda = solver @ generalized (`_force_solver`) as a sum over the air model's joints in
        their order, in Python floats: the compiled substep (`_substep.cpp`) computes the same
        sums in the same order, and this product no longer depends on the CPU, as BLAS's does
        (its kernels are chosen at run time). The solver itself still is LAPACK's (OpenBLAS):
        computed once per fixed-base mode, at each call in a mode with rows.

        Args:
            mode: the mode; its contacts are the points.
            q_air: (11,) the air model's configuration, rooted at the mode's side.
            generalized: the air model's RNEA of the motion minus the joint torques.
        """
        points = mode.contacts.points
        slots, solver = self._force_solver(mode, q_air)
        flat = [0.0] * (2 * len(points))
        terms = generalized.tolist()
        for slot, row in zip(slots, solver.tolist(), strict=True):
            flat[slot] = dot_in_order(row, terms)
        return forces_by_point(points, np.array(flat).reshape(len(points), 2))

    def force_solver(self, state: PlantState) -> tuple[tuple[int, ...], np.ndarray]:
        """`_force_solver` of ``state``'s fixed-base mode without rows, for the compiled substep.

        The mode's constant: ``state``'s air coordinates are computed only the first time.
        """
        known = self._solver
        if known is not None and known[0] is state.mode:
            return known[1], known[2]
        return self._force_solver(state.mode, self._air_of(state, state.mode.side)[1])

    def force_plan(self, mode: PlantMode) -> _ForcePlan:
        """What the contact forces of ``mode`` need of it (`_ForcePlan`), kept while it lasts."""
        plan = self._plan
        if plan is None or plan.mode is not mode:
            plan = self._plan = _ForcePlan(mode, self._air[mode.side], self.tree(mode).nv)
        return plan

    def remember_air(self, state: PlantState, q_air: np.ndarray, v_air: np.ndarray) -> None:
        """Take (q_air, v_air), computed elsewhere, as `to_air`'s coordinates of ``state``.

        They must be those of the air model rooted at the state's side (as `_own_air` gives):
        arrays that no one writes afterwards.
        """
        self._world[state.mode.side] = (state, q_air, v_air)

    def _force_solver(
        self, mode: PlantMode, q_air: np.ndarray
    ) -> tuple[tuple[int, ...], np.ndarray]:
        """The rows' places in the forces (`_force_slots`) and (J J^T)^-1 J: RNEA - tau to forces.

        J^T lambda = RNEA - tau holds exactly (the motion keeps the rows) and J has full row
        rank, so lambda = (J J^T)^-1 J (RNEA - tau). A fixed-base tree without extra rows has
        its contacts on its root foot, at rest on the ground with its metatarsal at 0 (locked)
        or its toe's points alone on the root: J is the mode's constant, computed once.
        The factorization and solve stay LAPACK's (once per fixed-base mode; at each call in a
        mode with rows); the solver is (rows, 11), C-ordered, as the compiled substep reads it.

        Raises:
            PlantStateError: if the rows are not independent (a bug in the contact set).
        """
        fixed = mode.phase != "air" and not mode.rows
        if fixed and self._solver is not None and self._solver[0] is mode:
            return self._solver[1], self._solver[2]
        points = mode.contacts.points
        rows, J = constraint_rows(self._air[mode.side], q_air, points, mode.sticking)
        factor, info = dpotrf(np.dot(J, J.T))
        if info != 0:
            raise PlantStateError(f"the contact rows {rows} are not independent (LAPACK {info})")
        slots = _force_slots(tuple(rows), points)
        solver = np.ascontiguousarray(dpotrs(factor, J)[0])
        if fixed:
            self._solver = (mode, slots, solver)
        return slots, solver

    def with_contacts(
        self, state: PlantState, contacts: ContactSet, sticking: tuple[str, ...] | None = None
    ) -> PlantState:
        """The same physical state in the mode of ``contacts``.

        ``sticking`` defaults to the mode's; the tree stays at its foot if it can.
        """
        mode = state.mode
        q_air, v_air = self.to_air(state, mode.side)
        sticking = sticking if sticking is not None else mode.sticking
        return self.from_air(
            self.mode_for(contacts, sticking, q_air, mode.side), q_air, v_air, mode.side
        )

    def loaded(
        self,
        state: PlantState,
        tau: np.ndarray,
        side_of_tau: str,
        candidates: ContactSet | None = None,
    ) -> ContactSet:
        """The ``candidates`` (default: the mode's contacts) the ground pushes on under ``tau``.

        The acceleration-level contact problem (`lcp.solve_contact_rows`) over the candidates,
        all resting on the ground: a point whose force would pull leaves it, one the torques
        press on takes a load. Used where the contact set may change: when a torque changes,
        after impacts and at lift-off events.
        """
        side = state.mode.side
        air = self._air[side]
        q_air, v_air = self.to_air(state, side)
        points = (candidates if candidates is not None else state.mode.contacts).points
        if not points:
            return ContactSet()
        rows, J = constraint_rows(air, q_air, points, state.mode.sticking)
        tau_side = tau if side_of_tau == side else -tau[::-1]
        a_free = pin.aba(air.model, air.data, q_air, v_air, np.concatenate((np.zeros(3), tau_side)))
        pin.forwardKinematics(air.model, air.data, q_air, v_air, np.zeros(11))
        drift = np.array(
            [
                pin.getFrameClassicalAcceleration(
                    air.model, air.data, air.frame_id(f), _WORLD
                ).linear[axis]
                for f, axis in rows
            ]
        )
        Dinv_JT = np.linalg.solve(air.mass_matrix(q_air), J.T)
        kept, force = solve_contact_rows(rows, J @ Dinv_JT, J @ a_free + drift)
        pushing = {p for (p, axis), f in zip(kept, force, strict=True) if axis == Z and f > 0.0}
        kept_points = tuple(p for p in points if p in pushing or held_both_ways(p, (*pushing, p)))
        return ContactSet(kept_points)

    # --- drift ---------------------------------------------------------------------------------
    def project(self, state: PlantState) -> PlantState:
        """Put the rows back on their anchors and their velocities to zero (RK4's drift).

        Positions by Gauss-Newton on the rows' residuals, velocities by the inertia-weighted
        projection (the plastic impulse that stops the rows, eqs. 3-6): so the energy lost is the
        kinetic energy of the drift only.
        """
        mode = state.mode
        if not mode.rows:
            return state
        model = self.tree(mode)
        anchors = np.array(mode.anchors)
        q = state.q
        for _ in range(2):
            J = self._jacobian(mode, q)
            residual = self._row_positions(mode, q) - anchors
            q = q - np.linalg.lstsq(J, residual, rcond=None)[0]
        J = self._jacobian(mode, q)
        D = model.mass_matrix(q)
        Dinv_JT = np.linalg.solve(D, J.T)
        v = state.v - Dinv_JT @ np.linalg.solve(J @ Dinv_JT, J @ state.v)
        return replace(state, q=q, v=v)

    def _row_positions(self, mode: PlantMode, q: np.ndarray) -> np.ndarray:
        """The rows' coordinates (x or z of each row's frame) at q, in one kinematics pass."""
        points = self.tree(mode).frame_points(q, tuple(f for f, _ in mode.rows))
        return np.array([point[0 if axis == X else 1] for point, (_, axis) in
                         zip(points, mode.rows, strict=True)])  # fmt: skip

    def row_residual(self, state: PlantState) -> float:
        """Largest distance of a row from its anchor [m] (0 without rows)."""
        mode = state.mode
        if not mode.rows:
            return 0.0
        return float(np.abs(self._row_positions(mode, state.q) - np.array(mode.anchors)).max())


def forces_by_point(points: tuple[str, ...], rows: np.ndarray) -> dict[str, np.ndarray]:
    """{point: its (F_x, F_z) row} of the forces (len(points), 2), one row per point."""
    # a row per point by construction; zip(strict=True) would index past the array's end to
    # check, an IndexError raised and caught at every call
    return dict(zip(points, rows, strict=False))


class _ForcePlan:
    """What `Plant.contact_forces` needs of a mode, looked up once while the mode lasts.

    Args:
        mode: the mode.
        air: the air model rooted at the mode's side.
        nv: the mode's tree's number of joints.

    Attributes:
        mode: the mode.
        model, data: the Pinocchio model and data of the air model rooted at the mode's side.
        a_air: (11,) the air model's accelerations for a fixed-base tree's (zeros in front of
            ``a_tail``, which each call writes), or None for an air mode (its own).
        a_tail: the view of ``a_air`` that holds the tree's accelerations.
    """

    __slots__ = ("a_air", "a_tail", "data", "mode", "model")

    def __init__(self, mode: PlantMode, air: PhaseModel, nv: int) -> None:
        self.mode, self.model, self.data = mode, air.model, air.data
        self.a_air: np.ndarray | None = None
        self.a_tail: np.ndarray | None = None
        if mode.phase != "air":  # the tree's nv joints are the air model's last, as `_padded`
            self.a_air = np.zeros(air.nv)
            self.a_tail = self.a_air[air.nv - nv :]


@functools.cache
def _force_slots(rows: tuple[Row, ...], points: tuple[str, ...]) -> tuple[int, ...]:
    """Where each row's force goes in the (len(points), 2) array of (F_x, F_z), flattened."""
    return tuple(2 * points.index(frame) + (0 if axis == X else 1) for frame, axis in rows)


def _padded(x: np.ndarray) -> np.ndarray:
    """A fixed-base tree's (7,) or (8,) joint vector as the air model's (11,): zeros in front."""
    padded = np.zeros(11)
    padded[11 - len(x) :] = x
    return padded
