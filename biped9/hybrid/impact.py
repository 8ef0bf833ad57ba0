"""Impacts: a point of a sole reaches the ground (Section 3.2.4, eqs. 3-6).

At a touchdown the robot is taken in the air model (the paper's D_a with x_T, y_T, Section
3.2.3) and the impact is plastic: the touching point stops, the points already on the ground
stay unless the impulse lifts them, and the ground only pushes (`lcp.solve_unilateral` on the
rows of all those points):

    v+ = v- + D_a^-1 J^T Lambda,   J_t v+ = 0,  Lambda_n >= 0,  J_n v+ >= 0,  Lambda_n J_n v+ = 0.

With one touching point and nothing else on the ground this is the paper's map
v+ = v- + D_a^-1 J^T (J D_a^-1 J^T)^-1 (-J v-) (eq. 4 at the toe B, eq. 6 at the heel A). A foot
lands the way its geometry says: a toe-first landing is an impact at B only, then the foot turns
about B until the heel lands (another impact, eq. 6, later). When several points touch at the
same instant (the references' flat touchdown), ``mode`` says how: "paper" stops them one at a
time, toe B first, then heel A, then M (eqs. 4 and 6, then the sole settles), "flat" stops them
together.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from biped9.errors import UnknownNameError, check_shape
from biped9.hybrid.contacts import ContactSet, Row, X, constraint_rows, point_side
from biped9.hybrid.lcp import solve_contact_rows
from biped9.model.phase_model import PhaseModel

IMPACT_MODES = ("flat", "paper")
#: The order in which "paper" stops points that touch at the same instant (eq. 4, eq. 6, settle).
PAPER_ORDER = ("B", "A", "M")
#: A point that an impact leaves moving away from the ground slower than this stays on it [m/s]:
#: rigid contacts would otherwise chatter in micro-bounces (a foot under hundreds of newtons
#: lifted at 0.2 mm/s by a toe tapping elsewhere) that a real, slightly compliant sole damps at
#: once. The impact's last stage then stops those points too ("settle").
REST_SPEED = 1e-3
_WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class ImpactStage:
    """One plastic impact: the points it stopped and what it did.

    Attributes:
        touching: the points that reached the ground (empty for the stage that settles the
            points left resting but still moving slower than `REST_SPEED`).
        impulses: per point on the ground during the impact, (Lambda_x, Lambda_z) [N s]; the x
            impulse of a foot sits on its first point.
        kinetic_energy: (before, after) [J].
    """

    touching: tuple[str, ...]
    impulses: dict[str, np.ndarray]
    kinetic_energy: tuple[float, float]


@dataclass(frozen=True)
class ImpactResult:
    """What a touchdown did, in the air model it was computed in.

    Attributes:
        mode: "paper" or "flat" (how simultaneous touchdowns were stopped).
        v_pre: (11,) velocity before.
        v_post: (11,) velocity after.
        stages: the plastic impacts, in order.
        contacts_after: the points resting on the ground afterwards.
    """

    mode: str
    v_pre: np.ndarray
    v_post: np.ndarray
    stages: tuple[ImpactStage, ...]
    contacts_after: ContactSet

    @property
    def energy_loss(self) -> float:
        """Kinetic energy lost [J] (>= 0 for a plastic impact)."""
        return self.stages[0].kinetic_energy[0] - self.stages[-1].kinetic_energy[1]

    def lifted(self, side: str) -> bool:
        """Whether none of ``side``'s points rests on the ground afterwards."""
        return not self.contacts_after.on(side)

    def friction_ratio(self, side: str) -> float:
        """Largest |Lambda_x| / Lambda_z of the ``side`` foot over the stages (0 if untouched)."""
        ratios = [0.0]
        for stage in self.stages:
            points = [p for p in stage.impulses if point_side(p) == side]
            normal = sum(stage.impulses[p][1] for p in points)
            tangential = abs(sum(stage.impulses[p][0] for p in points))
            if points and tangential > 0.0:
                ratios.append(tangential / normal if normal > 0.0 else float("inf"))
        return max(ratios)


def plastic_impact(
    air: PhaseModel,
    q: np.ndarray,
    v: np.ndarray,
    on_ground: ContactSet,
    touching: ContactSet,
    sticking: tuple[str, ...],
) -> tuple[np.ndarray, ImpactStage]:
    """One plastic impact of the ``touching`` points with the ``on_ground`` points unilateral.

    Args:
        air: the air model (11 dof) of the robot.
        q: (11,) configuration at the impact.
        v: (11,) velocity before.
        on_ground: the points already resting on the ground.
        touching: the points reaching the ground now.
        sticking: the feet whose contacts stick (`contacts.constraint_rows`).

    Returns:
        (v_post (11,), the `ImpactStage`).
    """
    points = (on_ground | touching).points
    rows, J = constraint_rows(air, q, points, sticking)
    D = air.mass_matrix(q)
    Dinv_JT = np.linalg.solve(D, J.T)
    kept, impulse = solve_contact_rows(rows, J @ Dinv_JT, J @ v)
    index = [rows.index(row) for row in kept]
    v_post = v + Dinv_JT[:, index] @ impulse
    return v_post, _stage(touching.points, points, kept, impulse, D, (v, v_post))


def resting(air: PhaseModel, q: np.ndarray, v: np.ndarray, candidates: ContactSet) -> ContactSet:
    """The ``candidates`` that do not move away from the ground (upward speed <= `REST_SPEED`)."""
    pin.forwardKinematics(air.model, air.data, q, v)
    kept = []
    for point in candidates.points:
        pin.updateFramePlacement(air.model, air.data, air.frame_id(point))
        speed = pin.getFrameVelocity(air.model, air.data, air.frame_id(point), _WORLD).linear[2]
        if speed <= REST_SPEED:
            kept.append(point)
    return ContactSet(tuple(kept))


def touchdown_impact(
    air: PhaseModel,
    q: np.ndarray,
    v: np.ndarray,
    on_ground: ContactSet,
    touching: ContactSet,
    sticking: tuple[str, ...],
    mode: str = "paper",
) -> ImpactResult:
    """The impacts of points that reach the ground at one instant (module doc).

    Args:
        air: the (true or nominal) robot's air model, 11 dof.
        q: (11,) configuration.
        v: (11,) velocity just before.
        on_ground: the points already on the ground (unilateral during the impact).
        touching: the points reaching the ground now.
        sticking: the feet whose contacts stick: the support, and a landing foot.
        mode: "paper" (one at a time: B, then A, then M) or "flat" (together).

    Returns:
        the `ImpactResult`; ``contacts_after`` are the points at rest on the ground after it.

    Raises:
        UnknownNameError: for an unknown mode.
        ShapeError: for q or v not of shape (11,).
    """
    if mode not in IMPACT_MODES:
        raise UnknownNameError("impact mode", mode, IMPACT_MODES)
    check_shape("q", np.asarray(q), (11,))
    check_shape("v", np.asarray(v), (11,))
    if mode == "flat":
        batches = [touching]
    else:
        order = sorted(touching.points, key=lambda p: PAPER_ORDER.index(p.split("_", 1)[1]))
        batches = [ContactSet.of(p) for p in order]
    stages = []
    v_now = np.asarray(v, dtype=float)
    ground = on_ground
    for batch in batches:
        v_now, stage = plastic_impact(air, q, v_now, ground, batch, sticking)
        stages.append(stage)
        ground = resting(air, q, v_now, ground | batch)
        if ground.points:
            v_now, settled = _settle(air, q, v_now, ground, sticking)
            if settled is not None:
                stages.append(settled)
    return ImpactResult(mode, np.asarray(v, dtype=float).copy(), v_now, tuple(stages), ground)


def _settle(
    air: PhaseModel, q: np.ndarray, v: np.ndarray, ground: ContactSet, sticking: tuple[str, ...]
) -> tuple[np.ndarray, ImpactStage | None]:
    """Stop the points that rest on the ground but still move (slower than `REST_SPEED`)."""
    rows, J = constraint_rows(air, q, ground.points, sticking)
    if np.abs(J @ v).max() == 0.0:
        return v, None
    D = air.mass_matrix(q)
    Dinv_JT = np.linalg.solve(D, J.T)
    impulse = np.linalg.solve(J @ Dinv_JT, -J @ v)
    v_post = v + Dinv_JT @ impulse
    return v_post, _stage((), ground.points, rows, impulse, D, (v, v_post))


def _stage(
    touching: tuple[str, ...],
    points: tuple[str, ...],
    rows: list[Row],
    impulse: np.ndarray,
    D: np.ndarray,
    velocities: tuple[np.ndarray, np.ndarray],
) -> ImpactStage:
    """The `ImpactStage` of ``impulse`` on the contact ``rows`` of ``points``.

    Args:
        touching: the points that reached the ground in this stage.
        points: every point the stage holds (each gets an impulse, zero if it has no row).
        rows: the (point, axis) of each entry of ``impulse``.
        impulse: the impulse of each row [N s].
        D: (11, 11) the mass matrix.
        velocities: (v_pre, v_post), (11,) each, for the kinetic energies before and after.
    """
    impulses = {p: np.zeros(2) for p in points}
    for (point, axis), value in zip(rows, impulse, strict=True):
        impulses[point][0 if axis == X else 1] += value
    v, v_post = velocities
    kinetic = (float(0.5 * v @ D @ v), float(0.5 * v_post @ D @ v_post))
    return ImpactStage(touching, impulses, kinetic)
