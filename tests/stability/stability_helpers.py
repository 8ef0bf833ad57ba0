"""A known case of the stability tests: a ball thrown to the ground, as a hybrid system."""

from __future__ import annotations

import numpy as np

from biped9.stability import HybridSystem


class ProjectileToGround(HybridSystem):
    """A ball thrown from height h with vertical rate v, bouncing with restitution e.

    State (h [m], v [m/s]); flow (v, -g); the step ends when h falls through 0 (guard -h); the
    bounce keeps h and reverses v times e. In closed form the step from (h, v) lands at
    (0, e s) with s = sqrt(v^2 + 2 g h) after (v + s) / g.
    """

    def __init__(self, restitution: float = 0.8, gravity: float = 9.81) -> None:
        self.e, self.g = restitution, gravity

    def flow(self, x: np.ndarray) -> np.ndarray:
        return np.array([x[1], -self.g])

    def flow_jacobian(self, x: np.ndarray) -> np.ndarray:
        return np.array([[0.0, 1.0], [0.0, 0.0]])

    def guard(self, x: np.ndarray) -> float:
        return float(-x[0])

    def guard_gradient(self, x: np.ndarray) -> np.ndarray:
        return np.array([-1.0, 0.0])

    def reset(self, x: np.ndarray) -> np.ndarray:
        return np.array([x[0], -self.e * x[1]])

    def reset_jacobian(self, x: np.ndarray) -> np.ndarray:
        return np.diag([1.0, -self.e])

    def landing_speed(self, x: np.ndarray) -> float:
        return float(np.sqrt(x[1] ** 2 + 2.0 * self.g * x[0]))

    def exact_jacobian(self, x: np.ndarray) -> np.ndarray:
        s = self.landing_speed(x)
        return np.array([[0.0, 0.0], [self.e * self.g / s, self.e * x[1] / s]])
