"""The energy audit: work = change of kinetic plus potential energy + impact losses + residual."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.hybrid.energy import EnergyAudit, mechanical_energy
from biped9.model import Robot


def test_the_balance_of_a_step() -> None:
    audit = EnergyAudit(700.0)
    audit.add_work(np.array([2.0, 0.0, 1.0]), np.array([0.5, 3.0, -1.0]))  # 1 - 1 = 0
    audit.add_work(np.array([10.0]), np.array([0.3]))  # 3 J
    audit.add_impact(1.25)
    audit.see(730.0)
    balance = audit.close(701.0)
    assert balance.work == pytest.approx(3.0)
    assert balance.delta == pytest.approx(1.0)
    assert balance.impact_loss == pytest.approx(1.25)
    assert balance.residual == pytest.approx(0.75)
    assert balance.energy == 730.0
    assert balance.relative_residual == pytest.approx(0.75 / 730.0)


def test_mechanical_energy_is_m_g_z_at_rest(robot: Robot) -> None:
    """Standing upright at rest, 1 m up: 75.76 kg x 9.81 m/s^2 x (z_cog + 1 m)."""
    air = robot.model("left", "air")
    q = np.zeros(11)
    z = air.center_of_mass(q)[1]
    assert mechanical_energy(air, q, np.zeros(11)) == pytest.approx(75.76 * 9.81 * z, rel=1e-9)
    q[1] = 1.0
    assert mechanical_energy(air, q, np.zeros(11)) == pytest.approx(
        75.76 * 9.81 * (z + 1.0), rel=1e-9
    )
