"""Fixtures of the controller tests: models, perturbed copies and a small closed loop."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest

from biped9.control import Controller, Reference, SlidingModeController, model_error
from biped9.model import PhaseModel, RigidBodyDynamics, Robot


@pytest.fixture(scope="session")
def kick(robot: Robot) -> PhaseModel:
    return robot.model("left", "kick")


@pytest.fixture(scope="session")
def foot_flat(robot: Robot) -> PhaseModel:
    return robot.model("left", "foot_flat")


@pytest.fixture(scope="session")
def double_pendulum() -> RigidBodyDynamics:
    example_robot_data = pytest.importorskip("example_robot_data")
    return RigidBodyDynamics(example_robot_data.load("double_pendulum").model)


@pytest.fixture(scope="session")
def chains(
    kick: PhaseModel, foot_flat: PhaseModel, double_pendulum: RigidBodyDynamics
) -> dict[str, RigidBodyDynamics]:
    """The planar serial chains the bounds are checked on, by name."""
    return {"kick": kick, "foot_flat": foot_flat, "double_pendulum": double_pendulum}


def perturbed(
    model: pin.Model,
    mass: np.ndarray | float = 1.0,
    inertia: np.ndarray | float = 1.0,
    length: np.ndarray | float = 1.0,
    com: np.ndarray | float = 1.0,
) -> RigidBodyDynamics:
    """A copy of ``model`` with each moving body's mass, rotational inertia and c.o.g. lever,
    and each joint placement's translation, scaled by the given factors (scalar or one per
    joint, in joint order)."""
    n = model.njoints - 1
    factors = [
        np.broadcast_to(np.asarray(f, dtype=float), (n,)) for f in (mass, inertia, length, com)
    ]
    true = pin.Model(model)
    for k in range(1, n + 1):
        body = true.inertias[k]
        f_mass, f_inertia, f_length, f_com = (f[k - 1] for f in factors)
        true.inertias[k] = pin.Inertia(
            body.mass * f_mass, body.lever * f_com, body.inertia * f_inertia
        )
        placement = true.jointPlacements[k]
        true.jointPlacements[k] = pin.SE3(placement.rotation, placement.translation * f_length)
    return RigidBodyDynamics(true)


@dataclass(frozen=True)
class Run:
    """A closed-loop run sampled at the control instants."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    q_ref: np.ndarray
    tau: np.ndarray
    premise_violations: int

    @property
    def max_error(self) -> float:
        return float(np.abs(self.q - self.q_ref).max())


def simulate(
    plant: RigidBodyDynamics,
    nominal: RigidBodyDynamics,
    controller: Controller,
    reference: Callable[[float], Reference],
    duration_s: float,
    dt_control_s: float = 2e-3,
    substeps: int = 8,
) -> Run:
    """Zero-order-hold control at ``dt_control_s``, plant integrated by RK4 at dt/substeps,
    starting on the reference."""
    ref = reference(0.0)
    h = dt_control_s / substeps
    steps = round(duration_s / dt_control_s)
    ts, qs, vs, refs, taus = [], [], [], [], []
    violations = 0

    def f(x: np.ndarray, tau: np.ndarray) -> np.ndarray:
        nq = plant.nq
        return np.concatenate([x[nq:], plant.forward_dynamics(x[:nq], x[nq:], tau)])

    x = np.concatenate([ref.q, ref.qd])
    for step in range(steps + 1):
        t = step * dt_control_s
        ref = reference(t)
        nq = plant.nq
        tau = controller.torque(t, nominal, x[:nq], x[nq:], ref)
        if isinstance(controller, SlidingModeController) and controller.state is not None:
            state = controller.state
            error = model_error(plant, nominal, x[:nq], x[nq:], state.qd_r, state.qdd_r)
            violations += state.premise_violations(error)
        ts.append(t)
        qs.append(x[:nq].copy())
        vs.append(x[nq:].copy())
        refs.append(ref.q)
        taus.append(tau)
        if step == steps:
            break
        for _ in range(substeps):
            k1 = f(x, tau)
            k2 = f(x + 0.5 * h * k1, tau)
            k3 = f(x + 0.5 * h * k2, tau)
            k4 = f(x + h * k3, tau)
            x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return Run(*(np.array(a) for a in (ts, qs, vs, refs, taus)), premise_violations=violations)


def sine_reference(
    amplitude: np.ndarray, omega: np.ndarray, phase: np.ndarray, offset: np.ndarray
) -> Callable[[float], Reference]:
    """q_d(t) = offset + amplitude sin(omega t + phase), with its exact derivatives."""

    def reference(t: float) -> Reference:
        arg = omega * t + phase
        return Reference(
            q=offset + amplitude * np.sin(arg),
            qd=amplitude * omega * np.cos(arg),
            qdd=-amplitude * omega**2 * np.sin(arg),
        )

    return reference


@pytest.fixture(scope="session")
def pendulum_reference() -> Callable[[float], Reference]:
    """A smooth swing of both joints of the (upright) double pendulum: 0.5 Hz and 0.3 Hz."""
    return sine_reference(
        amplitude=np.array([0.5, 0.7]),
        omega=np.array([2.0 * np.pi * 0.5, 2.0 * np.pi * 0.3]),
        phase=np.array([0.0, 0.7]),
        offset=np.array([0.3, -0.2]),
    )


@pytest.fixture(scope="session")
def perturb() -> Callable[..., RigidBodyDynamics]:
    """`perturbed`, as a fixture (test modules do not import conftest)."""
    return perturbed


@pytest.fixture(scope="session")
def pendulum_in_the_box(double_pendulum: RigidBodyDynamics) -> RigidBodyDynamics:
    """The double pendulum made wrong inside the paper's box, the plant of the robustness tests:
    masses and inertias x1.4, link lengths x1.08, c.o.g. offsets x1.15."""
    return perturbed(double_pendulum.model, mass=1.4, inertia=1.4, length=1.08, com=1.15)


@pytest.fixture(scope="session")
def closed_loop() -> Callable[..., Run]:
    """`simulate`, as a fixture."""
    return simulate
