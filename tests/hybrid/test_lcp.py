"""The unilateral contact problem: complementarity to rounding, for random problems."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.hybrid.contacts import X, Z
from biped9.hybrid.lcp import solve_contact_rows, solve_unilateral


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(1, 8))
def test_complementarity_for_random_problems(seed: int, m: int) -> None:
    """x_n >= 0, w_n >= 0, x_n w_n = 0 and w_t = 0, to 1e-8, for random positive definite G."""
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(m, m))
    G = A @ A.T + 0.01 * np.eye(m)
    c = rng.normal(size=m) * 10.0 ** rng.uniform(-6, 3)
    normal = rng.random(m) < 0.7
    x = solve_unilateral(G, c, normal)
    w = G @ x + c
    scale = max(1.0, np.abs(c).max())
    assert np.all(x[normal] >= -1e-8 * scale)
    assert np.all(w[normal] >= -1e-8 * scale)
    assert np.all(np.abs(x[normal] * w[normal]) <= 1e-8 * scale**2)
    np.testing.assert_allclose(w[~normal], 0.0, atol=1e-8 * scale)


def test_tiny_problems_are_solved_to_their_own_scale() -> None:
    """The solver's tolerance is absolute: a problem at the micro-scale (a foot resting with
    micrometres per second) is scaled first, so its answer is as exact as a big one's."""
    G = np.array([[2.0, 0.5], [0.5, 1.0]])
    c = np.array([-3e-7, 2e-7])
    x = solve_unilateral(G, c, np.array([True, True]))
    np.testing.assert_allclose(x, [1.5e-7, 0.0], rtol=1e-9, atol=1e-18)


def test_a_foot_that_leaves_takes_no_tangential_force() -> None:
    """Both of its normal rows unloaded: its x row is dropped, so it is not held in x."""
    rows = [("left_M", Z), ("left_B", Z), ("left_M", X)]
    G = np.eye(3) + 0.1
    c = np.array([1.0, 1.0, -5.0])  # moving up at both points, sliding in x
    kept, x = solve_contact_rows(rows, G, c)
    assert kept == rows[:2]
    np.testing.assert_allclose(x, 0.0, atol=1e-12)


def test_a_stop_that_pulls_while_its_heel_leaves_is_dropped() -> None:
    """The sole's stop (M held both ways) pulls only while A and B both push.

    Here the bilateral answer pulls at M and lets A go; with A gone the stop holds nothing, so
    the answer is the all-unilateral one: M pushes nothing and no row pulls.
    """
    rows = [("left_A", Z), ("left_M", Z), ("left_B", Z), ("left_A", X)]
    G = np.eye(4) + 0.1
    c = np.array([1.0, 1.0, -1.0, 0.0])
    # with the stop: M pulls and A, whose acceleration is then up, takes nothing
    x_stop = solve_unilateral(G, c, np.array([True, False, True, False]))
    assert x_stop[1] < 0.0 and x_stop[0] == 0.0
    kept, x = solve_contact_rows(rows, G, c)
    assert kept == rows
    w = G @ x + c
    assert np.all(x[:3] >= -1e-12) and np.all(w[:3] >= -1e-12)
    np.testing.assert_allclose(x[:3] * w[:3], 0.0, atol=1e-12)
    assert x[0] == 0.0 and x[1] == 0.0 and x[2] > 0.0


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_the_stop_pulls_only_while_heel_and_toe_push(seed: int) -> None:
    """For random flat-sole problems the answer never pulls at M unless A and B both push."""
    rng = np.random.default_rng(seed)
    rows = [("left_A", Z), ("left_M", Z), ("left_B", Z), ("left_A", X)]
    A = rng.normal(size=(4, 4))
    G = A @ A.T + 0.01 * np.eye(4)
    c = rng.normal(size=4)
    kept, x = solve_contact_rows(rows, G, c)
    if len(kept) < len(rows):
        return  # the foot left: no force at all
    if x[1] < -1e-9:
        assert x[0] > 0.0 and x[2] > 0.0
