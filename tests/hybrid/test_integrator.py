"""The one RK4 and the one event locator: energy, order, held torque, located events."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import Biped9Error
from biped9.hybrid.integrator import EVENT_TIME_TOL_S, brentq, locate_event, rk4_step
from biped9.model import PhaseModel, Robot
from biped9.sim.config import WalkConfig

#: The simulator's plant step: the control period over the RK4 substeps (1 ms).
H_SIM = WalkConfig().dt_control / WalkConfig().substeps
#: The touchdown pose (kick 19.9 deg, swing leg 27/27 deg) and the chain hanging from the toe.
TOUCHDOWN = np.array([0.3469, 0.0, 0.0, -0.3469, -0.471, 0.471, 0.0, 0.0])
HANGING = np.array([np.pi, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])


@pytest.fixture(scope="module")
def kick(robot: Robot) -> PhaseModel:
    return robot.model("left", "kick")


def integrate(
    model: PhaseModel, q: np.ndarray, v: np.ndarray, h: float, duration: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, v) after ``duration`` with zero torque, and the total energy at every step."""
    acceleration = unpowered(model)
    energy = [sum(model.energy(q, v))]
    for k in range(round(duration / h)):
        q, v = rk4_step(acceleration, k * h, q, v, h)
        energy.append(sum(model.energy(q, v)))
    return q, v, np.array(energy)


def unpowered(model: PhaseModel, tau: np.ndarray | None = None):  # type: ignore[no-untyped-def]
    held = np.zeros(model.nv) if tau is None else tau
    return lambda _t, q, v: pin.aba(model.model, model.data, q, v, held)


def test_simulator_step() -> None:
    assert pytest.approx(1e-3) == H_SIM


def test_energy_kept_while_falling_from_the_touchdown_pose(kick: PhaseModel) -> None:
    """1 s of unpowered collapse from rest: the light feet whip up to ~150 rad/s and the kinetic
    energy to ~1300 J, yet the total drifts by 1.3 J (1e-3 of it) at the simulator's 1 ms, and by
    0.12 J at 0.5 ms. The closed-loop walk is far gentler: its figures agree to 5 decimals
    between 1 ms and 0.5 ms."""
    q, v, energy = integrate(kick, TOUCHDOWN, np.zeros(8), H_SIM, 1.0)
    kinetic = kick.energy(q, v)[0]
    assert kinetic > 1000.0  # it did fall: the test is not trivial
    drift = np.abs(energy - energy[0]).max()
    assert drift < 2.0
    assert drift < 2e-3 * kinetic


def test_energy_kept_swinging_hanging_from_the_toe(kick: PhaseModel) -> None:
    """A bounded motion: the chain hanging from the toe, set swinging (~60 J kinetic)."""
    v0 = np.random.default_rng(1).uniform(-1.0, 1.0, 8)
    _, _, energy = integrate(kick, HANGING, v0, H_SIM, 1.0)
    drift = np.abs(energy - energy[0]).max()
    assert drift < 1e-2  # measured 7.0e-3 J of ~60 J at 1 ms
    # and it is the integrator's: doubling the step makes it an order of magnitude worse
    _, _, coarse = integrate(kick, HANGING, v0, 2 * H_SIM, 1.0)
    assert np.abs(coarse - coarse[0]).max() > 8 * drift


def test_fourth_order_convergence(kick: PhaseModel) -> None:
    """Halving h divides the error at t = 0.1 s by 2^4 = 16 (measured 16.01)."""
    duration = 0.1
    q_ref, v_ref, _ = integrate(kick, TOUCHDOWN, np.zeros(8), duration / 4096, duration)
    errors = []
    for h in (2e-3, 1e-3, 5e-4):
        q, v, _ = integrate(kick, TOUCHDOWN, np.zeros(8), h, duration)
        errors.append(np.abs(np.concatenate((q - q_ref, v - v_ref))).max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    np.testing.assert_allclose(ratios, 16.0, rtol=0.05)
    order = np.log2(ratios)
    assert np.all(np.abs(order - 4.0) < 0.1)
    assert errors[-1] < 1e-9  # at the simulator's step


def test_torque_is_held_over_the_step(kick: PhaseModel) -> None:
    """With the gravity torque held, the robot stays where it is (the torque enters every stage)."""
    q = TOUCHDOWN.copy()
    q_next, v_next = rk4_step(unpowered(kick, kick.gravity(q)), 0.0, q, np.zeros(8), H_SIM)
    np.testing.assert_allclose(q_next, q, atol=1e-14)
    np.testing.assert_allclose(v_next, 0.0, atol=1e-12)


def test_time_reaches_the_acceleration() -> None:
    """q'' = t: one step from rest gives q = h^3 / 6, v = h^2 / 2 exactly (RK4 is exact here)."""
    q, v = rk4_step(lambda t, q, v: np.array([t]), 0.0, np.zeros(1), np.zeros(1), 0.1)
    np.testing.assert_allclose((q[0], v[0]), (0.1**3 / 6, 0.1**2 / 2), rtol=1e-12)


def falling(z0: float):  # type: ignore[no-untyped-def]
    """A point falling from z0 at rest under g: advance(s) -> (z, z') after s seconds."""

    def advance(s: float) -> tuple[np.ndarray, np.ndarray]:
        return rk4_step(lambda t, q, v: np.array([-9.81]), 0.0, np.array([z0]), np.zeros(1), s)

    return advance


def test_locates_a_touchdown_inside_the_step() -> None:
    """A point 1 mm up reaches the ground at sqrt(2 z0 / g) = 14.28 ms, located to 1e-12 s, on
    the far side of the ground (never before it happened)."""
    z0 = 1e-3
    exact = np.sqrt(2 * z0 / 9.81)
    s, (z, _) = locate_event(falling(z0), lambda state: float(state[0][0]), 0.02)
    assert abs(s - exact) < 2 * EVENT_TIME_TOL_S
    assert -1e-9 < z[0] <= 0.0


def test_a_guard_already_down_is_an_event_at_once() -> None:
    s, _ = locate_event(falling(0.0), lambda state: float(state[0][0]) - 1e-12, 0.01)
    assert s == 0.0


def test_a_guard_that_did_not_cross_is_refused() -> None:
    with pytest.raises(Biped9Error, match="did not cross zero"):
        locate_event(falling(1.0), lambda state: float(state[0][0]), 0.01)


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=5),
    st.floats(0.1, 5.0),
    st.floats(-2.0, 2.0),
    st.sampled_from([2e-12, 1e-9, 1e-3]),
)
def test_brentq_is_scipys_to_the_bit(
    roots: list[float], scale: float, shift: float, xtol: float
) -> None:
    """On polynomials and their sines, brackets from drawn numbers: the same root, or error."""
    import scipy.optimize

    def f(x: float) -> float:
        return float(np.sin(scale * np.prod([x - r for r in roots])) + 0.01 * shift)

    for a, b in ((-4.0, 4.0), (min(roots) - 0.5, max(roots) + 0.3), (shift, 4.0)):
        try:
            want: float | type[Exception] = scipy.optimize.brentq(f, a, b, xtol=xtol)
        except (ValueError, RuntimeError) as error:
            want = type(error)
        try:
            got: float | type[Exception] = brentq(f, a, b, xtol=xtol)
        except (ValueError, RuntimeError) as error:
            got = type(error)
        assert got == want and type(got) is type(want)


def test_brentq_refuses_what_scipy_refuses() -> None:
    with pytest.raises(ValueError, match="different signs"):
        brentq(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(ValueError, match="NaN"):
        brentq(lambda x: math.nan, -1.0, 1.0)
    with pytest.raises(ValueError, match="xtol"):
        brentq(lambda x: x, -1.0, 1.0, xtol=0.0)
    with pytest.raises(RuntimeError, match="no convergence"):
        brentq(lambda x: x**3 - 0.3, -1.0, 1.0, maxiter=2)
    assert brentq(lambda x: x, 0.0, 1.0) == 0.0  # a root at an end
