"""Contact events located inside the step: landings on the toe, the heel or the flat sole, and
lift-offs; their times agree with a 10x finer step, and the energy balances through them."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from drawn_robots import drawn_robot
from hypothesis import example, given, settings
from hypothesis import strategies as st

from biped9.hybrid.contacts import CONTACT_POINTS, ContactSet
from biped9.hybrid.energy import mechanical_energy
from biped9.hybrid.events import (
    TOUCHDOWN_DEPTH_M,
    _dips_below,
    advance,
    guards,
    lift_off,
    settle,
    touch_down,
)
from biped9.hybrid.plant import Plant, PlantState
from biped9.model import Robot

G = 9.81
#: The right leg is bent out of the way: only the left sole lands.
BENT = np.array([0.0, 0.0, 0.0, 0.0, -0.3, 0.6, -0.3, 0.0])


def dropped(plant: Plant, pitch: float, height: float) -> PlantState:
    """The robot at rest in the air, the left sole pitched by ``pitch`` (toe down if > 0), its
    lowest point ``height`` above the ground."""
    air = plant.robot.model("left", "air")
    q = np.concatenate(([0.0, 0.0, pitch], BENT))
    q[1] = height - min(air.frame_position(q, p)[1] for p in CONTACT_POINTS)
    mode = plant.mode_for(ContactSet(), ("left",), q, "left")
    return plant.from_air(mode, q, np.zeros(11), "left")


def simulate(plant: Plant, state: PlantState, h: float, duration: float):  # type: ignore[no-untyped-def]
    """Unpowered, the left foot sticking once it lands: (events, end state, impact losses)."""
    tau = np.zeros(8)
    t, events, losses = 0.0, [], 0.0
    while t < duration - 1e-12:
        state, event, done, _ = advance(plant, state, tau, "left", min(h, duration - t))
        t += done
        if event is None:
            continue
        events.append((t, event.kind, event.points))
        if event.kind == "touchdown":
            state, impact = touch_down(plant, state, event.points, "flat", ("left",))
            losses += impact.energy_loss
            state = settle(plant, state, tau, "left")
        else:
            state = lift_off(plant, state, event.points[0], tau, "left")
    return events, state, losses


def energy(plant: Plant, state: PlantState) -> float:
    return mechanical_energy(plant.robot.model("left", "air"), *plant.to_air(state, "left"))


@pytest.mark.parametrize(
    ("pitch", "first"),
    [(0.05, ("left_B",)), (-0.05, ("left_A",)), (0.0, ("left_A", "left_M", "left_B"))],
    ids=["toe-first", "heel-first", "flat"],
)
def test_a_sole_lands_the_way_it_is_pitched(robot: Robot, pitch: float, first: tuple) -> None:
    """Dropped from 1 cm: the first touchdown is the free fall's, sqrt(2 h / g) = 45.15 ms, to
    1e-9 s; toe first, then the foot turns until its heel lands (and the other way round); the
    event times agree with a 10x finer step to 1e-6 s, and no point goes deeper than 1e-10 m."""
    plant = Plant(robot)
    coarse, end, _ = simulate(plant, dropped(plant, pitch, 0.01), 1e-3, 0.08)
    fine, _, _ = simulate(plant, dropped(plant, pitch, 0.01), 1e-4, 0.08)
    assert coarse[0][1:] == ("touchdown", first)
    assert coarse[0][0] == pytest.approx(np.sqrt(2 * 0.01 / G), abs=1e-9)
    touchdowns = [(t, p) for t, kind, p in coarse if kind == "touchdown"]
    assert set().union(*(set(p) for _, p in touchdowns)) >= {"left_A", "left_B"}
    assert [e[1:] for e in coarse] == [e[1:] for e in fine]
    for (t_coarse, *_), (t_fine, *_) in zip(coarse, fine, strict=True):
        assert abs(t_coarse - t_fine) < 1e-6
    air = robot.model("left", "air")
    q, _ = plant.to_air(end, "left")
    assert min(air.frame_position(q, p)[1] for p in CONTACT_POINTS) > -1e-10


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), symmetric=st.booleans(), pitch=st.floats(-0.08, 0.08))
def test_the_energy_balances_through_landings(seed: int, symmetric: bool, pitch: float) -> None:
    """Robots drawn across the paper's box, dropped unpowered: no work is done, so the change
    of kinetic plus potential energy plus what the impacts took closes to 1e-8 of the energy,
    and no point goes below the ground."""
    plant = Plant(drawn_robot(seed, symmetric))
    start = dropped(plant, pitch, 0.005)
    events, end, losses = simulate(plant, start, 1e-3, 0.06)
    assert any(kind == "touchdown" for _, kind, _ in events)
    e0, e1 = energy(plant, start), energy(plant, end)
    assert abs(e1 - e0 + losses) < 1e-8 * e0
    air = plant.robot.model("left", "air")
    q, _ = plant.to_air(end, "left")
    assert min(air.frame_position(q, p)[1] for p in CONTACT_POINTS) > -1e-10


@pytest.mark.parametrize("depth", [0.0, 5e-12, 3e-11, 1e-9])
def test_a_point_that_starts_below_the_ground_is_watched_from_there(
    robot: Robot, depth: float
) -> None:
    """A mode change's snap can leave a released point a few touchdown depths below the ground
    (a 10 % mismatched robot's heel, 2.9e-11 m: tests/sim/test_simulator.py). Dropped from rest
    there, the toe tip B touches down within a touchdown depth of where it started, at the free
    fall's time to that depth; before, a start deeper than two depths was never seen again."""
    plant = Plant(robot)
    events, _, _ = simulate(plant, dropped(plant, 0.05, -depth), 1e-3, 0.01)
    t, kind, points = events[0]
    assert (kind, points) == ("touchdown", ("left_B",))
    fall = max(TOUCHDOWN_DEPTH_M, depth) + TOUCHDOWN_DEPTH_M - depth  # to the guard's zero
    assert t == pytest.approx(np.sqrt(2 * fall / G), rel=1e-3)


def test_a_load_that_reaches_zero_lifts_its_point(robot: Robot) -> None:
    """The flat left sole under the gravity torques, the hip pushing the trunk forward: the
    heel's load falls through zero (measured after 39 ms) and the heel lifts, an event of its
    own, at the same time to 1e-6 s with a 10x finer step."""
    plant = Plant(robot)
    q = np.concatenate((np.zeros(3), BENT))
    mode = plant.mode_for(ContactSet.flat("left"), ("left",), q, "left")
    tau = np.concatenate(([0.0], robot.model("left", "foot_flat").gravity(q[4:])))
    tau[3] += 30.0  # the hip pitches the trunk: the reaction moves the load off the heel

    def heel_lift(h: float) -> float:
        state = plant.from_air(mode, q, np.zeros(11), "left")
        t = 0.0
        while t < 0.5:
            state, event, done, _ = advance(plant, state, tau, "left", h)
            t += done
            if event is not None:
                assert (event.kind, event.points) == ("liftoff", ("left_A",))
                return t
        raise AssertionError("no lift-off in 0.5 s")

    t_coarse, t_fine = heel_lift(1e-3), heel_lift(1e-4)
    assert t_coarse == pytest.approx(0.0391, abs=1e-3)
    assert abs(t_coarse - t_fine) < 1e-6


@settings(max_examples=400, deadline=None)
# a foot rocking down and up within the step: the cubic's lowest point is h |w| / 4 = 2.5e-4 m
# below its ends (1e-4 or 2e-4 m up), which a quick exit looser than the Hermite basis's bound
# 4/27 h (|w0| + |w1|) would miss (1/27 does)
@example(z0=1e-4, z1=1e-4, w0=-1.0, w1=1.0, h=1e-3)
@example(z0=2e-4, z1=2e-4, w0=-1.0, w1=1.0, h=1e-3)
@given(
    z0=st.floats(-2e-4, 1e-3),
    z1=st.floats(-2e-4, 1e-3),
    w0=st.floats(-2.0, 2.0),
    w1=st.floats(-2.0, 2.0),
    h=st.sampled_from([1e-3, 5e-4, 2e-3]),
)
def test_a_dip_inside_a_step_is_where_the_cubic_goes_below_the_ground(
    z0: float, z1: float, w0: float, w1: float, h: float
) -> None:
    """`_dips_below` against the Hermite cubic sampled densely: a dip is reported where the
    sampled curve goes deeper than the touchdown depth, none where it stays above the ground
    (its quick exits, e.g. the Hermite bound for a point well above the ground, miss nothing)."""
    s = np.linspace(0.0, h, 20_001)
    t = s / h
    z = (
        z0 * (2 * t**3 - 3 * t**2 + 1)
        + z1 * (-2 * t**3 + 3 * t**2)
        + h * w0 * (t**3 - 2 * t**2 + t)
        + h * w1 * (t**3 - t**2)
    )
    lowest = float(z[1:-1].min())
    dip = _dips_below(z0, w0, z1, w1, h)
    if lowest > 0.0:
        assert dip is None
    elif lowest < -TOUCHDOWN_DEPTH_M - 1e-9 and min(z[0], z[-1]) > lowest + 1e-9:
        # a minimum inside the step, clearly below: found, near the sampled one
        assert dip is not None
        assert abs(dip - s[1 + int(np.argmin(z[1:-1]))]) <= 0.02 * h


def test_guards_are_a_frozen_value_of_their_fields(robot: Robot) -> None:
    # Guards writes its own __init__ (cheaper than the dataclass's): it must still set every
    # field and refuse assignment
    plant = Plant(robot)
    state = dropped(plant, 0.0, 0.01)
    g = guards(plant, state, np.zeros(8), "left")
    assert vars(g) == {f.name: getattr(g, f.name) for f in dataclasses.fields(g)}
    assert g.state is state
    assert dataclasses.replace(g, loads={}).heights is g.heights
    with pytest.raises(dataclasses.FrozenInstanceError, match="loads"):
        g.loads = {}  # type: ignore[misc]
