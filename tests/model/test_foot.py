"""The foot reconstruction: the heel triangle K-A-M and the toe segment M-B (docs/model.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from biped9.model import SIDES, RobotParameters, foot_geometry


def interior_angle(vertex: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    u, w = a - vertex, b - vertex
    return math.acos(float(u @ w) / float(np.linalg.norm(u) * np.linalg.norm(w)))


@pytest.mark.parametrize("side", SIDES)
def test_dimensions(nominal: RobotParameters, side: str) -> None:
    foot = foot_geometry(nominal, side)
    assert np.linalg.norm(foot.K - foot.A) == pytest.approx(0.0766, abs=1e-4)
    assert np.linalg.norm(foot.M - foot.A) == pytest.approx(0.0985, abs=2e-4)
    assert np.linalg.norm(foot.K - foot.M) == pytest.approx(0.05, abs=1e-12)  # L_heel
    assert foot.ankle_height == pytest.approx(0.0383, abs=1e-4)
    assert -foot.K[0] == pytest.approx(0.032, abs=5e-4)  # K behind M
    assert foot.length == pytest.approx(0.206, abs=5e-4)
    assert foot.B[0] == pytest.approx(0.1077)  # the toe segment, M to B
    np.testing.assert_array_equal(foot.M, [0.0, 0.0])
    assert foot.A[1] == foot.B[1] == 0.0  # A, M, B on the sole


def test_interior_angles_and_what_gamma_is(nominal: RobotParameters) -> None:
    """Angles alpha at A, delta at M and pi - gamma at K.

    The paper's angles are 30, 50, 80 and 140 degrees to three or four decimals (alpha = 0.523,
    delta = 0.872 are truncated): gamma = alpha + delta (the exterior angle at K) to 1e-3 rad,
    and epsilon = pi/2 + delta to 1e-3 rad. The model builds the triangle from alpha and delta,
    so its angle at K is pi - alpha - delta, 0.001 rad off pi - gamma.
    """
    foot = foot_geometry(nominal, "left")
    heel = nominal.heel
    assert interior_angle(foot.A, foot.K, foot.M) == pytest.approx(heel.alpha, abs=1e-12)
    assert interior_angle(foot.M, foot.K, foot.A) == pytest.approx(heel.delta, abs=1e-12)
    at_K = interior_angle(foot.K, foot.A, foot.M)
    assert at_K == pytest.approx(math.pi - heel.alpha - heel.delta, abs=1e-12)
    assert at_K == pytest.approx(math.pi - heel.gamma, abs=1.5e-3)
    assert heel.gamma == pytest.approx(heel.alpha + heel.delta, abs=1.5e-3)
    assert heel.epsilon == pytest.approx(math.pi / 2 + heel.delta, abs=1.5e-3)
    for angle, degrees in (
        (heel.alpha, 30),
        (heel.delta, 50),
        (heel.gamma, 80),
        (heel.epsilon, 140),
    ):
        assert math.degrees(angle) == pytest.approx(degrees, abs=0.05)


def test_heel_cog_from_d_and_d_prime(nominal: RobotParameters) -> None:
    """The heel's c.o.g. is d = 0.056 from M and d' = 0.05 from A, above the sole."""
    foot = foot_geometry(nominal, "left")
    assert np.linalg.norm(foot.heel_com - foot.M) == pytest.approx(0.056, abs=1e-12)
    assert np.linalg.norm(foot.heel_com - foot.A) == pytest.approx(0.05, abs=1e-12)
    assert foot.heel_com[1] > 0.0
    np.testing.assert_allclose(foot.toe_com, [0.0828, 0.0])
