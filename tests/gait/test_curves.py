"""C2 quintic splines through keyframes: knots, continuity, exact derivatives, extrapolation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import ParameterError
from biped9.gait.curves import Knot, QuinticSpline

values = st.floats(min_value=-3.0, max_value=3.0, allow_nan=False)
rates = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False)
accelerations = st.floats(min_value=-20.0, max_value=20.0, allow_nan=False)
gaps = st.floats(min_value=0.05, max_value=1.0, allow_nan=False)


@st.composite
def splines(draw: st.DrawFn) -> QuinticSpline:
    """A spline through 2..6 knots at increasing times with arbitrary states."""
    n = draw(st.integers(min_value=2, max_value=6))
    t0 = draw(st.floats(min_value=-1.0, max_value=1.0))
    times = t0 + np.concatenate(([0.0], np.cumsum([draw(gaps) for _ in range(n - 1)])))
    return QuinticSpline(
        [Knot(float(t), draw(values), draw(rates), draw(accelerations)) for t in times]
    )


def state(spline: QuinticSpline, t: float) -> np.ndarray:
    """(q, q', q'') at t as one array."""
    return np.array([float(x) for x in spline(t)])


@settings(max_examples=60, deadline=None)
@given(spline=splines())
def test_knot_states_are_matched(spline: QuinticSpline) -> None:
    for knot in spline.knots[:-1]:
        q, qd, qdd = spline(knot.t)
        assert float(q) == knot.q  # the segment starts at the knot: c0 is the position itself
        assert float(qd) == pytest.approx(knot.qd, rel=1e-14, abs=1e-14)
        assert float(qdd) == pytest.approx(knot.qdd, rel=1e-14, abs=1e-13)
    last = spline.knots[-1]
    np.testing.assert_allclose(
        state(spline, last.t), [last.q, last.qd, last.qdd], rtol=1e-12, atol=1e-10
    )


@settings(max_examples=60, deadline=None)
@given(spline=splines())
def test_c2_at_interior_knots(spline: QuinticSpline) -> None:
    """The segment that ends at a knot and the one that starts there agree in q, q', q''."""
    for knot in spline.knots[1:-1]:
        left = state(spline, float(np.nextafter(knot.t, -np.inf)))  # end of the earlier segment
        right = state(spline, knot.t)  # start of the next
        np.testing.assert_allclose(left, right, rtol=1e-10, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(
    spline=splines(),
    segment=st.integers(min_value=0, max_value=4),
    u=st.floats(min_value=0.02, max_value=0.98),
)
def test_derivatives_equal_finite_differences(
    spline: QuinticSpline, segment: int, u: float
) -> None:
    times = [k.t for k in spline.knots]
    i = min(segment, len(times) - 2)
    h = times[i + 1] - times[i]
    t = times[i] + u * h
    delta = 1e-5 * h
    (q_minus, qd_minus, _), (q_plus, qd_plus, _) = spline(t - delta), spline(t + delta)
    _, qd, qdd = spline(t)
    # central differences: error ~ delta^2 q''' / 6, with q''' ~ 1e4 at most for these knots
    assert float(qd) == pytest.approx(float(q_plus - q_minus) / (2 * delta), abs=1e-5)
    assert float(qdd) == pytest.approx(float(qd_plus - qd_minus) / (2 * delta), abs=1e-4)


@settings(max_examples=40, deadline=None)
@given(
    coefficients=st.lists(values, min_size=6, max_size=6),
    t0=st.floats(min_value=-1.0, max_value=1.0),
    h=gaps,
)
def test_reproduces_a_quintic_polynomial(coefficients: list[float], t0: float, h: float) -> None:
    """Two knots taken from a quintic give back that quintic in between (the Hermite basis)."""
    p = np.polynomial.Polynomial(coefficients)
    pd, pdd = p.deriv(1), p.deriv(2)
    spline = QuinticSpline(
        [Knot(t, float(p(t)), float(pd(t)), float(pdd(t))) for t in (t0, t0 + h)]
    )
    t = t0 + np.linspace(0.0, h, 11)
    q, qd, qdd = spline(t)
    scale = 1.0 + np.abs(coefficients).sum() * 20.0
    np.testing.assert_allclose(q, p(t), atol=1e-11 * scale)
    np.testing.assert_allclose(qd, pd(t), atol=1e-10 * scale / h)
    np.testing.assert_allclose(qdd, pdd(t), atol=1e-9 * scale / h**2)


def test_extrapolates_with_the_end_states() -> None:
    spline = QuinticSpline(
        [Knot(0.0, 1.0, 2.0, -4.0), Knot(1.0, 0.5, 0.0, 0.0), Knot(2.0, 3.0, -1.0, 6.0)]
    )
    # after the end: the quadratic q + q' dt + q'' dt^2 / 2 of the last knot
    dt = np.array([0.1, 0.5, 2.0])
    q, qd, qdd = spline(2.0 + dt)
    np.testing.assert_allclose(q, 3.0 - dt + 3.0 * dt**2, rtol=1e-14)
    np.testing.assert_allclose(qd, -1.0 + 6.0 * dt, rtol=1e-14)
    np.testing.assert_allclose(qdd, 6.0)
    # before the start: the quadratic of the first knot, backwards
    q, qd, qdd = spline(-dt)
    np.testing.assert_allclose(q, 1.0 - 2.0 * dt - 2.0 * dt**2, rtol=1e-14)
    np.testing.assert_allclose(qd, 2.0 + 4.0 * dt, rtol=1e-14)
    np.testing.assert_allclose(qdd, -4.0)


def test_a_curve_that_ends_at_rest_holds_its_position() -> None:
    spline = QuinticSpline([Knot(0.0, 0.0, 1.0), Knot(0.7, 0.3)])
    q, qd, qdd = spline(np.array([0.7, 1.0, 10.0, 1e3]))
    np.testing.assert_array_equal(q[1:], 0.3)
    np.testing.assert_array_equal(qd[1:], 0.0)
    np.testing.assert_array_equal(qdd[1:], 0.0)
    assert q[0] == pytest.approx(0.3, abs=1e-15)


def test_array_and_scalar_evaluation_agree() -> None:
    spline = QuinticSpline([Knot(0.0, 0.0), Knot(0.4, 1.0, 0.5, -2.0), Knot(1.0, -0.2)])
    t = np.array([-0.3, 0.0, 0.13, 0.4, 0.77, 1.0, 1.5])
    q, qd, qdd = spline(t)
    assert q.shape == qd.shape == qdd.shape == t.shape
    for k, tk in enumerate(t):
        np.testing.assert_allclose(state(spline, float(tk)), [q[k], qd[k], qdd[k]], rtol=1e-15)
    assert np.ndim(spline(0.13)[0]) == 0
    assert (spline.t_start, spline.t_end) == (0.0, 1.0)


@pytest.mark.parametrize(
    ("knots", "match"),
    [
        ([], r"at least two knots, got 0"),
        ([Knot(0.0, 1.0)], r"at least two knots, got 1"),
        ([Knot(0.0, 0.0), Knot(0.0, 1.0)], r"strictly increasing, got \[0\.0, 0\.0\]"),
        ([Knot(0.0, 0.0), Knot(1.0, 1.0), Knot(0.5, 0.0)], r"strictly increasing"),
    ],
)
def test_bad_knots_raise(knots: list[Knot], match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        QuinticSpline(knots)
