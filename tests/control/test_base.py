"""The controller contract: a small ABC, with a diagnostics hook the walk reads."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import biped9.control.base
from biped9.control import (
    NO_DIAGNOSTICS,
    ComputedTorqueController,
    Controller,
    ControllerDiagnostics,
    Reference,
)
from biped9.model import RigidBodyDynamics
from biped9.sim.config import WalkConfig


class Hold(Controller):
    """The least controller: zero torque."""

    def torque(
        self, t: float, model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, ref: Reference
    ) -> np.ndarray:
        return np.zeros(model.nv)


def test_the_contract_file_imports_no_controller() -> None:
    """base.py holds the contract only: no registry, no concrete controller (no import cycle)."""
    tree = ast.parse(Path(biped9.control.base.__file__).read_text())
    imported = {
        node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.module
    }
    assert imported <= {
        "__future__",
        "abc",
        "dataclasses",
        "numpy",
        "biped9.control.reference",
        "biped9.model",
    }, imported


def test_diagnostics_default_to_nothing_to_report(kick: RigidBodyDynamics) -> None:
    controller = Hold()
    q = np.zeros(8)
    controller.torque(0.0, kick, q, q, Reference.hold(q))
    assert controller.diagnostics(kick, q, q) == ControllerDiagnostics() == NO_DIAGNOSTICS
    assert NO_DIAGNOSTICS.sliding_violations == 0


def test_torque_and_diagnostics_default_to_torque_then_diagnostics(
    kick: RigidBodyDynamics,
) -> None:
    """The base default: a controller that overrides `diagnostics` alone is asked it."""

    class Reporting(Hold):
        def diagnostics(
            self, plant: RigidBodyDynamics, q: np.ndarray, v: np.ndarray
        ) -> ControllerDiagnostics:
            return ControllerDiagnostics(sliding_violations=int(q[0]))

    q = np.full(8, 3.0)
    tau, diagnostics = Reporting().torque_and_diagnostics(0.0, kick, kick, q, q, Reference.hold(q))
    assert np.array_equal(tau, np.zeros(8))
    assert diagnostics == ControllerDiagnostics(sliding_violations=3)


@pytest.mark.slow
def test_the_walk_counts_what_the_diagnostics_report(monkeypatch: pytest.MonkeyPatch) -> None:
    """The walk asks the contract, not the controller's class: a computed-torque controller
    that reports one violation per tick gets every tick counted."""
    from biped9.sim import simulator

    class Reporting(ComputedTorqueController):
        def diagnostics(
            self, plant: RigidBodyDynamics, q: np.ndarray, v: np.ndarray
        ) -> ControllerDiagnostics:
            return ControllerDiagnostics(sliding_violations=1)

    monkeypatch.setattr(simulator, "make_controller", lambda name, settings: Reporting(settings))
    metrics = simulator.walk(
        WalkConfig(steps=1, controller="computed-torque", record=False)
    ).metrics
    assert metrics.status == "ok", metrics.reason
    assert metrics.sliding_violation_ticks == metrics.control_ticks > 0
