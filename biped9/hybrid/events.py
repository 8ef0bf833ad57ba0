"""Contact events: a point reaches the ground (touchdown) or its load reaches zero (lift-off).

`advance` integrates the plant over one step with the torques held and watches two kinds of
guard: the height of every point in the air, and the normal force of every point on the
ground. When one crosses zero inside the step, the event is located (`integrator.locate_event`,
to `EVENT_TIME_TOL_S`) and the plant stops there; `touch_down` and `lift_off` then give the
state after it, in the mode of the new contacts.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from biped9.hybrid.contacts import CONTACT_POINTS, ContactSet, heights_and_rates, held_both_ways
from biped9.hybrid.impact import ImpactResult, touchdown_impact
from biped9.hybrid.integrator import locate_event
from biped9.hybrid.plant import Plant, PlantState
from biped9.hybrid.substep import compiled, guard_terms, rk4_substep, substep

#: A point in the air touches down when it is this deep [m]: a point that just left the ground
#: with (numerically) no acceleration does not flicker back at once.
TOUCHDOWN_DEPTH_M = 1e-11
#: A point in the air this close to the ground and this slow rests on it [m/s] (an impact or a
#: lift-off left it there): a new torque may press it (`settle`).
RESTING_SPEED = 1e-9
#: Points this close to the ground when another lands count as landing with it [m].
SIMULTANEOUS_M = 3 * TOUCHDOWN_DEPTH_M


@dataclass(frozen=True)
class Event:
    """A contact event.

    Attributes:
        kind: "touchdown" or "liftoff".
        points: the points it concerns (several touch down together at a flat landing).
        after: time from the start of the step at which it happened [s].
    """

    kind: str
    points: tuple[str, ...]
    after: float


@dataclass(frozen=True)
class Guards:
    """Guard values at one state: heights of the points in the air, loads of those on the ground.

    Attributes:
        heights: {point: height above the ground [m]} for the points in the air; the guard is
            the height plus `TOUCHDOWN_DEPTH_M`.
        rates: {point: vertical velocity [m/s]} for the points in the air.
        loads: {point: normal force [N]} for the points on the ground.
        forces: {point: (F_x, F_z) [N]} for the points on the ground.
        a: the tree's accelerations at the state.
        state: the state they are the guards of.
    """

    heights: dict[str, float]
    rates: dict[str, float]
    loads: dict[str, float]
    forces: dict[str, np.ndarray]
    a: np.ndarray
    state: PlantState

    def __init__(
        self,
        heights: dict[str, float],
        rates: dict[str, float],
        loads: dict[str, float],
        forces: dict[str, np.ndarray],
        a: np.ndarray,
        state: PlantState,
    ) -> None:
        # a frozen dataclass's own __init__ sets each field by object.__setattr__ (~1,000
        # instructions each): the walk builds three Guards a tick
        self.__dict__.update(
            heights=heights, rates=rates, loads=loads, forces=forces, a=a, state=state
        )


def guards(
    plant: Plant,
    state: PlantState,
    tau: np.ndarray,
    side_of_tau: str,
    known: Guards | None = None,
) -> Guards:
    """The guards of ``state`` under the held torques ``tau`` (8, ``side_of_tau``'s chain).

    ``known``: guards under other torques; if they are of this same ``state``, their heights
    and rates (which the torques do not change) are taken, not computed again.
    """
    return _guards(
        plant, state, tau, side_of_tau, plant.tree_torque(state.mode, tau, side_of_tau), known
    )


def _guards(
    plant: Plant,
    state: PlantState,
    tau: np.ndarray,
    side_of_tau: str,
    tau_tree: np.ndarray,
    known: Guards | None = None,
) -> Guards:
    """`guards`, given the tree's generalized forces (`Plant.tree_torque`) of ``tau``.

    `advance` has them already for its dynamics: not computed again at each state it watches.
    """
    in_air, lifting = _guarded(state.mode.contacts.points)
    if known is not None and known.state is state:
        a, _, _, forces = guard_terms(plant, state, tau, side_of_tau, tau_tree, ())
        heights, rates = known.heights, known.rates
    else:
        a, heights, rates, forces = guard_terms(plant, state, tau, side_of_tau, tau_tree, in_air)
    loads = {p: forces[p].item(1) for p in lifting}
    return Guards(heights, rates, loads, forces, a, state)


def _stepped(
    plant: Plant,
    state: PlantState,
    tau: np.ndarray,
    side_of_tau: str,
    tau_tree: np.ndarray,
    h: float,
    start: Guards,
) -> tuple[PlantState, Guards]:
    """The state a whole substep of ``h`` [s] from ``state`` reaches, and its guards.

    `_guards` of the end of `substep` (which computes them with the step, in one compiled call
    where it can).
    """
    in_air, lifting = _guarded(state.mode.contacts.points)
    end, (a, heights, rates, forces) = substep(
        plant, state, tau, side_of_tau, tau_tree, in_air, h, start.a
    )
    loads = {p: forces[p].item(1) for p in lifting}
    return end, Guards(heights, rates, loads, forces, a, end)


@functools.cache
def _guarded(points: tuple[str, ...]) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(the points in the air, the contacts that may lift off) of a contact set's ``points``.

    A metatarsal held both ways by its sole's stop has no lift-off of its own. Keyed by the
    points, not the `ContactSet`: a tuple of names hashes in C, the dataclass in Python.
    """
    in_air = tuple(p for p in CONTACT_POINTS if p not in points)
    return in_air, tuple(p for p in points if not held_both_ways(p, points))


def _dips_below(z0: float, w0: float, z1: float, w1: float, h: float) -> float | None:
    """Where the cubic through (z0, w0) at 0 and (z1, w1) at h is lowest, if it is below zero.

    Both ends above the ground do not prove a point stayed there: a light foot that rocks can
    touch and come back within a step. The cubic Hermite interpolant of its height and vertical
    velocity says whether (and about when) it may have.
    """
    if w0 >= 0.0 and w1 <= 0.0:
        return None  # rising then falling, or monotone: the ends are the lowest points
    # the Hermite basis bounds the cubic on [0, h]: z >= min(z0, z1) - 4/27 h (|w0| + |w1|),
    # so a point well above the ground (the swing foot, most steps) is cleared at once
    if min(z0, z1) - 4.0 / 27.0 * h * (abs(w0) + abs(w1)) > 0.0:
        return None
    # z(s) = z0 + w0 s + c2 s^2 + c3 s^3 on [0, h]; its minimum is where z'(s) = 0
    c2 = (3 * (z1 - z0) - (2 * w0 + w1) * h) / h**2
    c3 = (2 * (z0 - z1) + (w0 + w1) * h) / h**3
    a, b, c = 3 * c3, 2 * c2, w0
    if abs(a) < 1e-300:
        candidates = [-c / b] if b != 0.0 else []
    else:
        disc = b * b - 4 * a * c
        if disc < 0.0:
            return None
        root = math.sqrt(disc)
        candidates = [(-b - root) / (2 * a), (-b + root) / (2 * a)]
    inside = [float(x) for x in candidates if 0.0 < x < h and 2 * a * x + b > 0.0]  # minima
    if not inside:
        return None
    s = inside[0]
    if z0 + w0 * s + c2 * s**2 + c3 * s**3 > -TOUCHDOWN_DEPTH_M:
        return None
    return s


def advance(
    plant: Plant,
    state: PlantState,
    tau: np.ndarray,
    side_of_tau: str,
    h: float,
    start: Guards | None = None,
) -> tuple[PlantState, Event | None, float, Guards]:
    """Integrate the plant for up to ``h`` [s] with ``tau`` held, stopping at the first event.

    Args:
        plant: the plant.
        state: the state at the start.
        tau: (8,) joint torques of the ``side_of_tau`` chain [N m].
        side_of_tau: the chain ``tau`` is ordered in.
        h: the step [s].
        start: the guards at ``state`` under ``tau``, if the caller has them (their
            accelerations are RK4's first stage).

    Returns:
        (state, event or None, time integrated [s], guards there): the state at the end of the
        step, or at the event (located to `EVENT_TIME_TOL_S`) before it is applied.
    """
    mode = state.mode
    tau_tree = plant.tree_torque(mode, tau, side_of_tau)
    start_guards = start if start is not None else _guards(plant, state, tau, side_of_tau, tau_tree)

    end_state, end_guards = _stepped(plant, state, tau, side_of_tau, tau_tree, h, start_guards)
    # the guards of the last state `step` made, where the compiled substep made them with it;
    # where it is not compiled (a mode with rows, or no build) a step is RK4's state alone, and
    # the guard computes only what it reads
    last = [end_guards]

    def step(s: float) -> PlantState:
        if not compiled(state):
            return rk4_substep(plant, state, tau_tree, s, start_guards.a)
        end, there = _stepped(plant, state, tau, side_of_tau, tau_tree, s, start_guards)
        last[0] = there
        return end

    def known(s: PlantState) -> Guards | None:
        return last[0] if last[0].state is s else None

    # a point left at the ground (its guard ~0) is watched one more depth down from where it
    # starts: a mode change's snap (`Plant.from_air`, up to `ROOT_TOL`) can leave a released
    # point a few depths below the ground, whose guard would otherwise start <= 0 and never
    # cross (a 10 % mismatched robot's heel then sank 0.12 mm through the floor unseen)
    shift = {p: max(TOUCHDOWN_DEPTH_M, -z) for p, z in start_guards.heights.items() if z <= 0.0}
    # (point, where its guard is known to be <= 0): crossed by the end, or dipped inside; each
    # point's guard (a height plus the touchdown depth, and the shift; or a load) is read point
    # by point, not built as dicts twice a substep
    crossed: list[tuple[str, float]] = []
    dipped: list[tuple[str, float]] = []
    for p, z1 in end_guards.heights.items():
        z0, lift = start_guards.heights[p], shift.get(p)
        before, at_end = z0 + TOUCHDOWN_DEPTH_M, z1 + TOUCHDOWN_DEPTH_M
        if lift is not None:
            before, at_end = before + lift, at_end + lift
        if not before > 0.0:  # (a nan guard brackets nothing)
            continue
        if at_end <= 0.0:
            crossed.append((p, h))
        elif at_end > 0.0:
            dip = _dips_below(z0, start_guards.rates[p], z1, end_guards.rates[p], h)
            if dip is not None:
                dipped.append((p, dip))
    crossed += [
        (p, h) for p, f1 in end_guards.loads.items() if f1 <= 0.0 and start_guards.loads[p] > 0.0
    ]
    brackets = crossed + dipped
    first: tuple[float, str, PlantState] | None = None
    for point, upper in brackets:

        def guard(s: PlantState, point: str = point) -> float:
            there = known(s)
            if point in start_guards.heights:  # a point in the air: its height alone
                z = (
                    there.heights[point]
                    if there is not None
                    else heights_and_rates(plant.tree(mode), s.q, s.v, (point,))[0][point]
                )
                return z + TOUCHDOWN_DEPTH_M + shift.get(point, 0.0)
            there = there if there is not None else _guards(plant, s, tau, side_of_tau, tau_tree)
            return there.loads[point] + shift.get(point, 0.0)

        if upper < h and guard(step(upper)) > 0.0:
            continue  # the cubic dipped, the trajectory did not
        after, at = locate_event(step, guard, upper)
        if first is None or after < first[0]:
            first = (after, point, at)
    if first is None:
        return end_state, None, h, end_guards
    after, point, at = first
    at_guards = known(at) or _guards(plant, at, tau, side_of_tau, tau_tree)
    if point in mode.contacts:
        return at, Event("liftoff", (point,), after), after, at_guards
    together = tuple(p for p, z in at_guards.heights.items() if z <= SIMULTANEOUS_M)
    return at, Event("touchdown", together or (point,), after), after, at_guards


def touch_down(
    plant: Plant,
    state: PlantState,
    points: tuple[str, ...],
    impact_mode: str,
    sticking: tuple[str, ...] | None = None,
) -> tuple[PlantState, ImpactResult]:
    """The state after ``points`` land (`impact.touchdown_impact`).

    The state is in the mode of the points at rest on the ground afterwards.

    Args:
        plant: the plant.
        state: the state at the touchdown.
        points: the points that reach the ground.
        impact_mode: "paper" or "flat" (simultaneous touchdowns).
        sticking: the feet whose contacts stick from the impact on (default: the mode's).

    Which of the points the torques keep loaded is `settle`'s question: ask it with the torques
    that act next.
    """
    side = state.mode.side
    sticking = sticking if sticking is not None else state.mode.sticking
    air = plant.robot.model(side, "air")
    q_air, v_air = plant.to_air(state, side)
    impact = touchdown_impact(
        air, q_air, v_air, state.mode.contacts, ContactSet(points), sticking, impact_mode
    )
    mode = plant.mode_for(impact.contacts_after, sticking, q_air, side)
    return plant.from_air(mode, q_air, impact.v_post, side), impact


def lift_off(
    plant: Plant, state: PlantState, point: str, tau: np.ndarray, side_of_tau: str
) -> PlantState:
    """The state after ``point``'s load reached zero.

    It leaves the ground, and so does any other point the torques no longer press on it.
    """
    return settle(
        plant, plant.with_contacts(state, state.mode.contacts.without(point)), tau, side_of_tau
    )


def settle(plant: Plant, state: PlantState, tau: np.ndarray, side_of_tau: str) -> PlantState:
    """``state`` in the mode of the points the torques press on the ground (`Plant.loaded`).

    The candidates are the mode's contacts and the points that rest on the ground without a
    load (left there, at rest, by an impact or a lift-off): a new torque may press them.
    """
    model = plant.tree(state.mode)
    resting = tuple(
        p
        for p in CONTACT_POINTS
        if p not in state.mode.contacts
        and abs(model.frame_position(state.q, p)[1]) <= 2 * TOUCHDOWN_DEPTH_M
        and abs(model.frame_velocity(state.q, state.v, p)[1]) <= RESTING_SPEED
    )
    loaded = plant.loaded(state, tau, side_of_tau, state.mode.contacts | ContactSet(resting))
    if loaded == state.mode.contacts:
        return state
    return plant.with_contacts(state, loaded)
