"""The flat support foot's metatarsal torque: the load shared over A, M and B."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.control.flat_foot import FlatFootSharing, max_min_loads
from biped9.model import Robot

X_A, X_B = -0.0986, 0.1077


@settings(max_examples=100, deadline=None)
@given(cop=st.floats(X_A, X_B), total=st.floats(10.0, 2000.0))
def test_the_sharing_balances_and_its_least_load_is_largest(cop: float, total: float) -> None:
    """The loads carry the total at the centre of pressure, and no other sharing that does has
    a larger smallest load (checked against a fine scan of the one free parameter)."""
    loads = max_min_loads(total, cop, X_A, X_B)
    assert loads.sum() == pytest.approx(total, rel=1e-12)
    assert X_A * loads[0] + X_B * loads[2] == pytest.approx(cop * total, abs=1e-9 * total)
    f_B = np.linspace(0.0, total, 20001)
    f_A = (cop * total - X_B * f_B) / X_A
    least = np.minimum.reduce([f_A, total - f_A - f_B, f_B]).max()
    assert loads.min() >= least - 1e-3 * total


def test_the_sharing_moves_the_load_to_the_toe_as_the_cop_moves_ahead() -> None:
    """CoP at M: about a third each (the heel 35 %, M and the toe tip 32 % each); 70 mm ahead
    of M (the foot flat's end): the heel and M 12 % each, the toe tip 76 %."""
    np.testing.assert_allclose(max_min_loads(1.0, 0.0, X_A, X_B), [0.353, 0.323, 0.323], atol=1e-3)
    np.testing.assert_allclose(max_min_loads(1.0, 0.07, X_A, X_B), [0.12, 0.12, 0.76], atol=5e-3)


def test_the_torque_corrects_the_measured_heel_load(robot: Robot) -> None:
    """Deadbeat on the heel: each tick moves tau_1 by (dz_A/dq_1)(f_A - f_A,target)."""
    sharing = FlatFootSharing(robot)
    assert sharing.torque("left", None) == 0.0  # nothing measured: the paper's free joint
    foot = robot.foot("left")
    x_A = float(foot.A[0])
    measured = np.array([500.0, 200.0, 40.0])
    total = measured.sum()
    cop = (x_A * measured[0] + float(foot.B[0]) * measured[2]) / total
    target = max_min_loads(total, cop, x_A, float(foot.B[0]))
    tau = sharing.torque("left", measured)
    assert tau == pytest.approx(-x_A * (measured[0] - target[0]), rel=1e-12)
    sharing.reset()
    assert sharing.torque("left", None) == 0.0
