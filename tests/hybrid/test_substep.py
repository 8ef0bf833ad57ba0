"""The compiled plant substep: the same bits as its Python twins, on robots drawn in the box.

`substep` and `guard_terms` (C++ around Pinocchio's library) and their twins (Pinocchio's
bindings) must agree to the bit on the state, the accelerations, the heights and rates of the
points in the air and the ground's forces, in every mode without rows: a flat sole, a held toe,
the robot in the air; the torques given in either chain.
"""

from __future__ import annotations

import numpy as np
import pytest
from bits import same_bits
from drawn_robots import drawn_robot
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.hybrid import substep as substep_module
from biped9.hybrid.contacts import CONTACT_POINTS, ContactSet
from biped9.hybrid.plant import Plant, PlantState
from biped9.hybrid.substep import guard_terms, guard_terms_py, substep, substep_py

pytest.importorskip("biped9.hybrid._substep", reason="not built (no C++ compiler or Pinocchio)")
seeds = st.integers(0, 2**32 - 1)
modes = st.sampled_from(["flat", "kick", "air"])


def drawn_state(plant: Plant, kind: str, side: str, seed: int) -> PlantState:
    """A random state of the ``side``-rooted tree: its sole flat, its toe held, or in the air."""
    rng = np.random.default_rng(seed)
    j, jd = rng.uniform(-0.5, 0.5, 8), rng.uniform(-2.0, 2.0, 8)
    if kind == "air":
        root = np.array([rng.uniform(-1, 1), rng.uniform(0.05, 0.3), rng.uniform(-0.3, 0.3)])
        q_air, v_air = np.concatenate((root, j)), np.concatenate((rng.uniform(-1, 1, 3), jd))
        contacts, sticking = ContactSet(), ()
    else:
        if kind == "flat":
            j[0], jd[0] = 0.0, 0.0  # the metatarsal locked
        q_air = np.concatenate(([rng.uniform(-1, 1), 0.0, 0.0], j))
        v_air = np.concatenate((np.zeros(3), jd))
        points = ("A", "M", "B") if kind == "flat" else ("M", "B")
        contacts, sticking = ContactSet.of(*(f"{side}_{p}" for p in points)), (side,)
    mode = plant.mode_for(contacts, sticking, q_air, side)
    assert not mode.rows
    return plant.from_air(mode, q_air, v_air, side)


def both(plant: Plant, state: PlantState, tau: np.ndarray, side_of_tau: str, h: float):  # type: ignore[no-untyped-def]
    """(compiled, twin) of `substep`, then (compiled, twin) of `guard_terms` at the start."""
    tau_tree = plant.tree_torque(state.mode, tau, side_of_tau)
    in_air = tuple(p for p in CONTACT_POINTS if p not in state.mode.contacts)
    a_start = plant.acceleration(state.mode, state.q, state.v, tau_tree)
    args = (plant, state, tau, side_of_tau, tau_tree, in_air)
    return (
        (substep(*args, h, a_start), substep_py(*args, h, a_start)),
        (guard_terms(*args), guard_terms_py(*args)),
    )


def assert_same_terms(terms, twin) -> None:  # type: ignore[no-untyped-def]
    (a, heights, rates, forces), (a_py, heights_py, rates_py, forces_py) = terms, twin
    assert same_bits(a, a_py)
    assert list(heights) == list(heights_py) and list(rates) == list(rates_py)
    assert same_bits(np.array(list(heights.values())), np.array(list(heights_py.values())))
    assert same_bits(np.array(list(rates.values())), np.array(list(rates_py.values())))
    assert list(forces) == list(forces_py)
    for point in forces:
        assert same_bits(forces[point], forces_py[point])


@settings(max_examples=40, deadline=None)
@given(robot=st.tuples(seeds, st.booleans()), kind=modes, seed=seeds, flip=st.booleans())
def test_the_compiled_substep_is_its_twin_to_the_bit(
    robot: tuple[int, bool], kind: str, seed: int, flip: bool
) -> None:
    plant = Plant(drawn_robot(*robot))
    side = "right" if flip else "left"
    state = drawn_state(plant, kind, side, seed)
    rng = np.random.default_rng(seed + 1)
    tau, h = rng.uniform(-40, 40, 8), float(rng.choice([1e-3, 2e-3, rng.uniform(1e-6, 1e-3)]))
    for side_of_tau in ("left", "right"):
        ((end, terms), (end_py, terms_py)), (at_start, at_start_py) = both(
            plant, state, tau, side_of_tau, h
        )
        assert same_bits(end.q, end_py.q) and same_bits(end.v, end_py.v)
        assert (end.x_base, end.snap, end.mode) == (end_py.x_base, end_py.snap, end_py.mode)
        assert_same_terms(terms, terms_py)
        assert list(terms[3]) == list(state.mode.contacts.points)
        assert_same_terms(at_start, at_start_py)


def test_the_air_coordinates_it_leaves_are_to_air_s() -> None:
    """The end state's air coordinates the compiled substep hands the plant (its `to_air` memo)
    are those `to_air` computes afresh."""
    plant = Plant(drawn_robot(3, False))
    state = drawn_state(plant, "flat", "left", 3)
    ((end, _), _), _ = both(plant, state, np.full(8, 5.0), "left", 1e-3)
    remembered = plant.to_air(end, "left")
    fresh = Plant(plant.robot).to_air(end, "left")
    assert same_bits(remembered[0], fresh[0]) and same_bits(remembered[1], fresh[1])


def test_modes_with_rows_take_the_twin(monkeypatch: pytest.MonkeyPatch) -> None:
    """A mode with constraint rows (its drift projection solves least squares) never reaches the
    kernel."""
    plant = Plant(drawn_robot(5, True))
    q_air = np.concatenate(([0.1, 0.0, 0.0], np.zeros(8)))
    mode = plant.mode_for(ContactSet.of("left_B"), ("left",), q_air, "left")
    assert mode.rows
    state = plant.from_air(mode, q_air, np.zeros(11), "left")

    class Refusing:
        def substep(self, *args: object) -> None:
            raise AssertionError("the kernel was called for a mode with rows")

    monkeypatch.setattr(substep_module, "_native", Refusing())
    tau_tree = plant.tree_torque(mode, np.zeros(8), "left")
    a_start = plant.acceleration(mode, state.q, state.v, tau_tree)
    args = (plant, state, np.zeros(8), "left", tau_tree, ())
    end, _ = substep(*args, 1e-3, a_start)
    assert np.all(np.isfinite(end.q))
    assert same_bits(guard_terms(*args)[0], a_start)


def test_it_refuses_what_is_not_a_pinocchio_model() -> None:
    from biped9.hybrid import _substep  # type: ignore[attr-defined]

    empty = np.empty(7)
    with pytest.raises(TypeError, match="tree_model is not a pinocchio Model"):
        _substep.guard_terms(
            object(), None, empty, empty, empty, (), None, None, 0.0, None,
            empty, np.empty(0), np.empty(0), None, None, None,
        )  # fmt: skip
    with pytest.raises(TypeError, match="takes 20 arguments"):
        _substep.substep(object())
