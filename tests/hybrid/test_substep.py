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
from biped9.hybrid.substep import (
    GuardTerms,
    guard_terms,
    guard_terms_py,
    substep,
    substep_py,
)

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


Stepped = tuple[PlantState, GuardTerms]


def both(
    plant: Plant, state: PlantState, tau: np.ndarray, side_of_tau: str, h: float
) -> tuple[tuple[Stepped, Stepped], tuple[GuardTerms, GuardTerms]]:
    """(compiled, twin) of `substep`, then (compiled, twin) of `guard_terms` at the start."""
    tau_tree = plant.tree_torque(state.mode, tau, side_of_tau)
    in_air = tuple(p for p in CONTACT_POINTS if p not in state.mode.contacts)
    a_start = plant.acceleration(state.mode, state.q, state.v, tau_tree)
    args = (plant, state, tau, side_of_tau, tau_tree, in_air)
    return (
        (substep(*args, h, a_start), substep_py(*args, h, a_start)),
        (guard_terms(*args), guard_terms_py(*args)),
    )


def assert_same_terms(terms: GuardTerms, twin: GuardTerms) -> None:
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


def test_the_air_coordinates_it_leaves_are_to_air_s(monkeypatch: pytest.MonkeyPatch) -> None:
    """The end state's air coordinates the compiled substep hands the plant (its `to_air` memo)
    are those `to_air` computes afresh."""
    monkeypatch.setattr(substep_module._compiled, "unchecked", set())  # no twin after it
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

    monkeypatch.setattr(substep_module._compiled, "module", Refusing())
    tau_tree = plant.tree_torque(mode, np.zeros(8), "left")
    a_start = plant.acceleration(mode, state.q, state.v, tau_tree)
    args = (plant, state, np.zeros(8), "left", tau_tree, ())
    end, _ = substep(*args, 1e-3, a_start)
    assert np.all(np.isfinite(end.q))
    assert same_bits(guard_terms(*args)[0], a_start)


def kernel_arguments(plant: Plant, state: PlantState) -> list:  # type: ignore[type-arg]
    """`_substep.guard_terms`' 17 arguments for ``state`` (a flat sole: with the air model)."""
    tree, air = plant.tree(state.mode), plant.force_plan(state.mode)
    slots, solver = plant.force_solver(state)
    return [
        tree.model, tree.data, state.q, state.v, np.zeros(tree.nv), tree.frame_ids(("right_A",)),
        air.model, air.data, state.x_base, np.zeros(8), np.empty(tree.nv), ("right_A",),
        np.empty(11), np.empty(11), slots, solver, np.empty((3, 2)),
    ]  # fmt: skip


@pytest.mark.parametrize(
    ("index", "value", "error", "message"),
    [
        (0, object(), TypeError, "tree_model is not a pinocchio Model"),
        (1, "air", ValueError, "tree_data was not made by its model's createData"),
        (5, (10_000,), ValueError, "frame id 10000 out of range"),
        (2, np.zeros(8), ValueError, "q: expected 7 values, got 8"),
        (3, np.zeros(7, dtype=np.int64), ValueError, "v: expected an array of float64"),
        (9, None, TypeError, "NoneType"),
        (11, ("right_A", "right_M"), ValueError, "names must be a tuple with a name per point"),
        (13, np.empty(3), ValueError, "v_air: expected 11 values, got 3"),
        (14, [0, 1], TypeError, "slots must be a tuple of slots"),
        (14, (0, -1, 2, 3), ValueError, "slot -1 out of range"),
        (14, (0, 1, 2, 6), ValueError, "slot 6 out of range of 6 forces"),
        (15, np.empty((3, 11)), ValueError, r"solver: expected a \(4, 11\) matrix"),
        (15, np.empty((11, 4)), ValueError, r"solver: expected a \(4, 11\) matrix"),
        (15, np.empty((11, 4)).T, ValueError, "ndarray is not C-contiguous"),
        (16, np.empty((3, 2), dtype=np.int64), ValueError, "forces: expected an array of float"),
    ],
)
def test_the_kernel_refuses_what_does_not_fit(
    index: int, value: object, error: type[Exception], message: str
) -> None:
    """Each argument that does not fit raises, naming it (no read past an array's end)."""
    from biped9.hybrid import _substep  # type: ignore[attr-defined]

    plant = Plant(drawn_robot(1, True))
    state = drawn_state(plant, "flat", "left", 1)
    args = kernel_arguments(plant, state)
    args[index] = plant.force_plan(state.mode).data if isinstance(value, str) else value
    with pytest.raises(error, match=message):
        _substep.guard_terms(*args)
    with pytest.raises(TypeError, match="takes 21 arguments"):
        _substep.substep(*args)


@pytest.mark.parametrize("output", [19, 16], ids=["q_end", "forces"])
def test_a_kernel_that_differs_from_its_twin_is_set_aside(
    monkeypatch: pytest.MonkeyPatch, output: int
) -> None:
    """A kernel's calls are checked against its twin until one reads every term: one that gives
    other bits (another Pinocchio build or CPU) in its state or its forces warns, returns the
    twin's values, and the compiled substep is not called again."""
    from biped9.hybrid import _substep  # type: ignore[attr-defined]

    class Off:
        PINOCCHIO_VERSION = _substep.PINOCCHIO_VERSION
        guard_terms = staticmethod(_substep.guard_terms)

        @staticmethod
        def substep(*args: object) -> object:
            heights_and_rates = _substep.substep(*args)
            written = args[output]
            assert isinstance(written, np.ndarray)
            written.flat[1] = np.nextafter(written.flat[1], np.inf)  # one bit off
            return heights_and_rates

    monkeypatch.setattr(substep_module._compiled, "module", Off())
    monkeypatch.setattr(substep_module._compiled, "unchecked", {"substep", "guard_terms"})
    plant = Plant(drawn_robot(2, False))
    state = drawn_state(plant, "kick", "left", 2)
    with pytest.warns(RuntimeWarning, match="does not give its twin's bits here"):
        ((end, terms), (end_py, terms_py)), _ = both(plant, state, np.full(8, 3.0), "left", 1e-3)
    assert same_bits(end.q, end_py.q) and same_bits(end.v, end_py.v)
    assert_same_terms(terms, terms_py)
    assert substep_module._compiled.module is None


def test_a_kernel_is_checked_until_a_call_reads_every_term(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A call without points in the air or on the ground leaves its kernel unchecked; one that
    reads heights and forces checks it, and the twins are not run after."""
    monkeypatch.setattr(substep_module._compiled, "unchecked", {"substep", "guard_terms"})
    plant = Plant(drawn_robot(4, True))
    air = drawn_state(plant, "air", "right", 4)  # no contacts: no forces to compare
    both(plant, air, np.full(8, -2.0), "right", 1e-3)
    assert substep_module._compiled.unchecked == {"substep", "guard_terms"}
    flat = drawn_state(plant, "flat", "right", 4)
    both(plant, flat, np.full(8, -2.0), "right", 1e-3)
    assert substep_module._compiled.unchecked == set()
    assert substep_module._compiled.module is not None
