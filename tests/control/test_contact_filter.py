"""The contact-aware filter: its wrench map is the model's inverse dynamics, and it moves the
torques the least to a wrench the sole can give."""

from __future__ import annotations

import numpy as np
import pytest
from drawn_robots import drawn_robot
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import nnls

from biped9.control.contact_filter import ContactFilter
from biped9.hybrid.ground_reaction import GroundReactionModel
from biped9.model import Robot
from biped9.sim.control_tick import phase_slice

seeds = st.integers(0, 2**31 - 1)
phases = st.sampled_from(["foot_flat", "kick"])


def random_state(seed: int, phase: str) -> tuple[np.ndarray, np.ndarray, slice]:
    rng = np.random.default_rng(seed)
    j, jd = rng.uniform(-0.3, 0.3, 8), rng.uniform(-1.0, 1.0, 8)
    cut = phase_slice(phase)
    if phase == "foot_flat":
        j[0] = jd[0] = 0.0  # the sole straight, the locked metatarsal at rest
    return j, jd, cut


@settings(max_examples=12, deadline=None)
@given(seed=seeds, phase=phases, symmetric=st.booleans())
def test_the_wrench_map_is_the_air_models_inverse_dynamics(
    seed: int, phase: str, symmetric: bool
) -> None:
    """S tau + c is the root wrench of the air model at the phase model's accelerations under
    tau, for robots drawn across the box (the filter's model may be any robot), and so is the
    prediction the screen reads (`_prediction`, computed without S), the lock row too."""
    robot = drawn_robot(seed, symmetric)
    j, jd, cut = random_state(seed, phase)
    model = robot.model("left", phase)
    tau = np.random.default_rng(seed + 1).uniform(-50.0, 50.0, model.nv)
    S, c, _, _ = ContactFilter(robot).conditions("left", phase, j, jd, cut)
    a = np.zeros(8)
    a[cut] = model.forward_dynamics(j[cut], jd[cut], tau)
    expected = GroundReactionModel(robot, "left").wrench(j, jd, a)
    np.testing.assert_allclose(S @ tau + c, expected, atol=1e-8 * np.abs(expected).max())
    contact = ContactFilter(robot)
    S4, c4, _ = contact._affine("left", phase, j, jd, cut)
    predicted = np.array(contact._prediction("left", phase, j, jd, cut, tau))
    np.testing.assert_allclose(
        predicted, S4 @ tau + c4, rtol=0, atol=1e-11 * np.abs(predicted).max()
    )


@settings(max_examples=12, deadline=None)
@given(seed=seeds, phase=phases, spread=st.floats(0.0, 400.0))
def test_the_filtered_wrench_is_feasible_and_a_feasible_one_passes(
    robot: Robot, seed: int, phase: str, spread: float
) -> None:
    """Torques around the static ones: a feasible wrench is not touched; any other comes out on
    the conditions' boundary (within the solver's tolerance)."""
    j, jd, cut = random_state(seed, phase)
    model = robot.model("left", phase)
    static = model.nonlinear_effects(j[cut], jd[cut])
    tau_c = static + np.random.default_rng(seed + 2).uniform(-spread, spread, model.nv)
    contact = ContactFilter(robot)
    S, c, G, h = contact.conditions("left", phase, j, jd, cut)
    result = contact.filter("left", phase, j, jd, cut, tau_c, None)
    slack = G @ (S @ result.tau + c) - h
    if not result.active:
        assert np.all(G @ (S @ tau_c + c) <= h)
        np.testing.assert_array_equal(result.tau, tau_c)
    else:
        assert slack.max() <= 1e-6 * max(np.abs(tau_c).max(), 1.0)
        assert slack.max() >= -1e-6 * max(np.abs(tau_c).max(), 1.0)  # on the boundary
        assert result.change == pytest.approx(np.abs(result.tau - tau_c).max())


@pytest.mark.parametrize("phase", ["foot_flat", "kick"])
def test_the_filter_moves_the_torques_least_in_the_kinetic_metric(robot: Robot, phase: str) -> None:
    """The result satisfies the QP's optimality (KKT) conditions to rounding: the cost's gradient
    2 D^-1 (tau - tau_c) is minus a non-negative combination of the active conditions' normals,
    a certificate of the global minimum of a convex QP. (ProxQP's answer met them to 1e-6 only,
    and lay off its active conditions by more than 1e-9.)"""
    j, jd, cut = random_state(7, phase)
    model = robot.model("left", phase)
    tau_c = model.nonlinear_effects(j[cut], jd[cut])
    tau_c[1 if phase == "foot_flat" else 2] += 300.0  # an ankle torque the foot cannot give
    contact = ContactFilter(robot)
    S, c, G, h = contact.conditions("left", phase, j, jd, cut)
    assert np.any(G @ (S @ tau_c + c) > h)
    result = contact.filter("left", phase, j, jd, cut, tau_c, None)
    A = G @ S
    active = G @ (S @ result.tau + c) - h > -1e-9 * np.abs(tau_c).max()
    assert active.any()
    gradient = 2 * np.linalg.inv(model.mass_matrix(j[cut])) @ (result.tau - tau_c)
    multipliers, residual = nnls(A[active].T, -gradient)
    assert residual <= 1e-10 * np.linalg.norm(gradient)
    assert multipliers.max() > 0.0


def test_the_measured_sole_corrects_the_models_wrench(robot: Robot) -> None:
    """A sole measured to push 200 N less and 30 N m more than the model predicted for the last
    torques shifts the conditions by that bias: the same torques now need filtering, and the
    result satisfies the shifted conditions. A reset forgets the prediction."""
    j, jd, cut = random_state(3, "foot_flat")  # its torques pass, the biased ones do not
    model = robot.model("left", "foot_flat")
    tau_c = model.nonlinear_effects(j[cut], jd[cut])
    contact = ContactFilter(robot)
    S, c, G, h = contact.conditions("left", "foot_flat", j, jd, cut)
    first = contact.filter("left", "foot_flat", j, jd, cut, tau_c, None)
    predicted = S @ first.tau + c
    bias = np.array([0.0, -200.0, 30.0])
    x_A, x_B = float(robot.foot("left").A[0]), float(robot.foot("left").B[0])
    # forces at A, M, B whose wrench is predicted + bias: a third of F_z on M
    F_x, F_z, M_y = predicted + bias
    f_A, f_B = np.linalg.solve([[1.0, 1.0], [x_A, x_B]], [2 * F_z / 3, -M_y])
    sole = np.array([[F_x, f_A], [0.0, F_z / 3], [0.0, f_B]])
    np.testing.assert_allclose(contact.measured_wrench("left", sole), predicted + bias, atol=1e-9)
    second = contact.filter("left", "foot_flat", j, jd, cut, first.tau, sole)
    assert second.active
    slack = G @ (S @ second.tau + c + bias) - h
    assert slack.max() <= 1e-6 * np.abs(first.tau).max()
    contact.reset()
    again = contact.filter("left", "foot_flat", j, jd, cut, first.tau, sole)
    np.testing.assert_allclose(again.tau, first.tau)  # no prediction: no bias


@settings(max_examples=12, deadline=None)
@given(seed=seeds, symmetric=st.booleans(), tau_1=st.floats(-40.0, 40.0))
def test_the_point_loads_balance_the_feet_segments(
    seed: int, symmetric: bool, tau_1: float
) -> None:
    """The loads (f_A, f_B) the filter predicts, with f_M what is left of F_z and F_x at M, are
    ground forces under which the air model's equations hold with the root and the metatarsal
    at rest: its first four rows (the toe segment's wrench and the metatarsal joint, eq. 1 with
    external forces) balance to rounding, for robots drawn across the box."""
    import pinocchio as pin

    robot = drawn_robot(seed, symmetric)
    j, jd, cut = random_state(seed, "foot_flat")
    model = robot.model("left", "foot_flat")
    tau = model.nonlinear_effects(j[cut], jd[cut])
    tau += np.random.default_rng(seed + 3).uniform(-30.0, 30.0, model.nv)
    contact = ContactFilter(robot)
    S, c, _ = contact._affine("left", "foot_flat", j, jd, cut)
    L, l = map(np.array, contact._point_loads("left", S, c))
    f_A, f_B = L @ np.append(tau, tau_1) + l
    F_x, F_z, _ = (S @ tau + c)[:3]
    air = robot.model("left", "air")
    q, v, a = np.zeros(11), np.zeros(11), np.zeros(11)
    q[3:], v[3:] = j, jd
    a[4:] = model.forward_dynamics(j[cut], jd[cut], tau)
    for p in "AMB":  # the sole lies on the ground
        assert abs(air.frame_position(q, f"left_{p}")[1]) < 1e-12
    pin.computeJointJacobians(air.model, air.data, q)
    generalized = pin.rnea(air.model, air.data, q, v, a).copy()
    for p, force in (("A", (0.0, f_A)), ("M", (F_x, F_z - f_A - f_B)), ("B", (0.0, f_B))):
        J = pin.getFrameJacobian(
            air.model, air.data, air.frame_id(f"left_{p}"), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        generalized -= J[0] * force[0] + J[2] * force[1]
    scale = np.abs(generalized[:4]).max() + abs(F_z)
    np.testing.assert_allclose(generalized[:4], [0.0, 0.0, 0.0, tau_1], atol=1e-9 * scale)


def test_a_sharing_that_would_lift_the_heel_is_moved(robot: Robot) -> None:
    """A metatarsal torque that would unload the heel (the sharing's one-tick lag while the
    ankle torque ramps) is moved until A and B each keep `MIN_POINT_FORCE_N`; the body's
    torques and the wrench are left alone, since tau_1 only shares the load between the foot's
    segments."""
    from biped9.control.contact_filter import MIN_POINT_FORCE_N

    model = robot.model("left", "foot_flat")
    contact = ContactFilter(robot)
    for seed in range(100):  # a state whose wrench the sole can give (most lean too far)
        j, jd, cut = random_state(seed, "foot_flat")
        tau_c = model.nonlinear_effects(j[cut], jd[cut])
        S, c, G, h = contact.conditions("left", "foot_flat", j, jd, cut)
        if np.all(G @ (S @ tau_c + c) <= h):
            break
    S, c, _ = contact._affine("left", "foot_flat", j, jd, cut)
    L, l = map(np.array, contact._point_loads("left", S, c))
    lock = (S @ tau_c + c)[3]  # tau_1 = lock unloads the heel exactly
    # tau_1 trades the loads of A and B against M's: raising it unloads both
    for tau_1c in (lock, lock + 50.0):
        result = contact.filter("left", "foot_flat", j, jd, cut, tau_c, None, tau_1c)
        assert result.active and result.tau_1 is not None and result.tau_1 < tau_1c
        loads = L @ np.append(result.tau, result.tau_1) + l
        assert loads.min() == pytest.approx(MIN_POINT_FORCE_N, abs=1e-6)
        np.testing.assert_allclose(result.tau, tau_c, atol=1e-6 * np.abs(tau_c).max())
        contact.reset()
    n = len(tau_c)
    loaded = min((50.0 - L[i, :n] @ tau_c - l[i]) / L[i, n] for i in range(2))  # both >= 50 N
    kept = contact.filter("left", "foot_flat", j, jd, cut, tau_c, None, loaded)
    assert not kept.active and kept.tau_1 == loaded
    in_the_kick = contact.filter("left", "kick", *random_state(5, "kick"), np.zeros(8), None, 0.0)
    assert in_the_kick.tau_1 is None


@settings(max_examples=40, deadline=None)
@given(
    seed=seeds, phase=phases, symmetric=st.booleans(), spread=st.floats(0.0, 400.0),
    lean=st.floats(0.0, 1.0), measured=st.booleans(),
)  # fmt: skip
def test_the_screen_changes_nothing(
    seed: int, phase: str, symmetric: bool, spread: float, lean: float, measured: bool
) -> None:
    """`filter` (which passes most ticks' torques after `_screen`) gives the exact
    path's torques, metatarsal torque and next prediction to the bit, feasible or not, for
    robots drawn across the box (``lean`` scales the state: near upright, most pass)."""
    robot = drawn_robot(seed, symmetric)
    j, jd, cut = random_state(seed, phase)
    j, jd = lean * j, lean * jd
    model = robot.model("left", phase)
    rng = np.random.default_rng(seed + 3)
    tau_c = model.nonlinear_effects(j[cut], jd[cut]) + rng.uniform(-spread, spread, model.nv)
    sole = rng.uniform(0.0, 300.0, (3, 2)) if measured else None
    screened, exact = ContactFilter(robot), ContactFilter(robot)
    tau_1c = None
    if phase == "foot_flat":  # around the lock torque, where the heel's load changes sign
        lock = exact._prediction("left", phase, j, jd, cut, tau_c)[3]
        tau_1c = lock + float(rng.uniform(-40.0, 10.0))
    for contact in (screened, exact):  # the same last prediction: the bias is measured - it
        contact.filter("left", phase, j, jd, cut, tau_c * 0.9, None, tau_1c)
    result = screened.filter("left", phase, j, jd, cut, tau_c, sole, tau_1c)
    bias = None
    if sole is not None:
        bias = [m - p for m, p in zip(exact._measured("left", sole), exact._predicted, strict=True)]
    predicted = exact._prediction("left", phase, j, jd, cut, tau_c)
    expected = exact._moved("left", phase, j, jd, cut, bias, tau_c, tau_1c, predicted)
    assert result.tau.tobytes() == expected.tau.tobytes()
    assert (result.active, result.change, result.tau_1) == (
        expected.active, expected.change, expected.tau_1,
    )  # fmt: skip
    assert screened._predicted == exact._predicted


def test_the_screen_passes_a_feasible_flat_stance(robot: Robot) -> None:
    """The upright nominal robot's static torques, the heel and toe each loaded, clear the
    screen: the common tick takes the short path, unchanged."""
    j, jd, cut = np.zeros(8), np.zeros(8), phase_slice("foot_flat")
    tau_c = robot.model("left", "foot_flat").nonlinear_effects(j[cut], jd[cut])
    contact = ContactFilter(robot)
    F_x, F_z, M_y, lock = contact._prediction("left", "foot_flat", j, jd, cut, tau_c)
    assert M_y > 0.0  # the c.o.g. behind M
    share = lock - 2.0 * M_y  # heel A: 2 M_y / -x_A, toe tip B: M_y / x_B (`_point_loads`)
    slack, margin = contact._screen("left", "foot_flat", [F_x, F_z, M_y, lock], None, share)
    assert min(slack) > margin
    result = contact.filter("left", "foot_flat", j, jd, cut, tau_c, None, share)
    assert not result.active and result.tau.tobytes() == tau_c.tobytes()


def _exact_slack(
    contact: ContactFilter,
    phase: str,
    j: np.ndarray,
    jd: np.ndarray,
    cut: slice,
    tau: np.ndarray,
    tau_1: float | None,
) -> np.ndarray:
    """The conditions' slack for (tau, tau_1) from S and c, with numpy (the exact path's)."""
    S, c, _ = contact._affine("left", phase, j, jd, cut)
    G, h = contact._bounds["left", phase]
    slack = h - G @ (S[:3] @ tau + c[:3])
    if tau_1 is None:
        return slack
    L, l = map(np.array, contact._point_loads("left", S, c))
    return np.concatenate([slack, L @ np.append(tau, tau_1) + l - 20.0])


@settings(max_examples=40, deadline=None)
@given(
    seed=seeds, phase=phases, symmetric=st.booleans(), wide=st.sampled_from([1.0, 5.0, 30.0]),
)  # fmt: skip
def test_the_screens_slack_is_the_exact_one_far_within_its_margin(
    seed: int, phase: str, symmetric: bool, wide: float
) -> None:
    """The screen's slack (from `_prediction`, on floats) and the exact one (from S and c)
    differ by less than a hundredth of the screen's margin, for robots drawn across the box, a
    flat sole's metatarsal off 0 (a soft floor), and states up to 30x a walk's rates and
    torques (a diverging walk's)."""
    robot = drawn_robot(seed, symmetric)
    j, jd, cut = random_state(seed, phase)
    jd = wide * jd
    if phase == "foot_flat":  # a soft floor's flat sole: its metatarsal near 0, not at it
        j[0], jd[0] = 1.6e-4, 5.7e-3
    rng = np.random.default_rng(seed + 5)
    model = robot.model("left", phase)
    tau = model.nonlinear_effects(j[cut], jd[cut]) + wide * rng.uniform(-100.0, 100.0, model.nv)
    tau_1 = float(rng.uniform(-50.0, 50.0)) if phase == "foot_flat" else None
    contact = ContactFilter(robot)
    predicted = contact._prediction("left", phase, j, jd, cut, tau)
    slack, margin = contact._screen("left", phase, predicted, None, tau_1)
    exact = _exact_slack(contact, phase, j, jd, cut, tau, tau_1)
    assert np.abs(np.array(slack) - exact).max() < margin / 100


@pytest.mark.parametrize("phase", ["foot_flat", "kick"])
def test_the_screen_leaves_the_boundary_to_the_exact_path(robot: Robot, phase: str) -> None:
    """The tightest wrench condition's bound moved until its exact slack is -1e-9 .. 2x the
    margin: the screen passes none whose exact slack is < 0, nor one within its margin, and
    passes one clear of it by twice that."""
    j, jd, cut = np.zeros(8), np.zeros(8), phase_slice(phase)
    # stances the sole holds well inside every condition (found by a scan of two joints)
    if phase == "kick":
        j[0], j[1] = -0.4, 0.5  # the heel up, the body over the toe segment
    else:
        j[1], j[2] = 0.35, -0.6
    contact = ContactFilter(robot)
    model = robot.model("left", phase)
    tau = model.nonlinear_effects(j[cut], jd[cut])
    tau_1 = None
    if phase == "foot_flat":  # the heel and the toe tip each loaded 30 N m / arm above the least
        *_, M_y, lock = contact._prediction("left", phase, j, jd, cut, tau)
        x_A, x_B = contact._feet["left"]
        tau_1 = lock - max(20.0 * -x_A, M_y + 20.0 * x_B) - 30.0
    slack_0 = _exact_slack(contact, phase, j, jd, cut, tau, tau_1)
    assert slack_0.min() > 10.0  # well inside
    tight = int(np.argmin(slack_0[:5]))  # of the wrench's conditions (G w <= h)
    predicted = contact._prediction("left", phase, j, jd, cut, tau)
    G, h = contact._bounds["left", phase]
    for target, passes in ((-1e-9, False), (0.0, False), (1e-9, False), (0.5, False), (2.0, True)):
        shifted = h.copy()
        _, margin = contact._screen("left", phase, predicted, None, tau_1)
        value = target * margin if abs(target) >= 0.5 else target
        shifted[tight] -= slack_0[tight] - value
        contact._bounds["left", phase] = (G, shifted)
        contact._screens["left", phase] = (G.tolist(), shifted.tolist())
        exact = _exact_slack(contact, phase, j, jd, cut, tau, tau_1)
        assert abs(exact[tight] - value) < 1e-3 * margin and exact.argmin() == tight
        slack, margin = contact._screen("left", phase, predicted, None, tau_1)
        assert (min(slack) > margin) == passes
        assert contact.filter("left", phase, j, jd, cut, tau, None, tau_1).active == (value < 0)
        contact.reset()
