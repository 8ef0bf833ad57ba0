"""Maps with known answers for the stability tests: linear maps with chosen eigenvalues."""

from __future__ import annotations

import numpy as np

from biped9.stability import HybridSystem


def real_block_matrix(eigenvalues: list[complex], seed: int) -> np.ndarray:
    """A real matrix with these eigenvalues (complex ones with their conjugates next to them).

    Each real eigenvalue is a 1x1 block, each pair a +- i b a 2x2 block [[a, b], [-b, a]]; a
    seeded, well-conditioned change of basis hides the blocks.
    """
    blocks = []
    for z in eigenvalues:
        if z.imag == 0.0:
            blocks.append(np.array([[z.real]]))
        elif z.imag > 0.0:
            blocks.append(np.array([[z.real, z.imag], [-z.imag, z.real]]))
    n = sum(b.shape[0] for b in blocks)
    diagonal = np.zeros((n, n))
    i = 0
    for b in blocks:
        k = b.shape[0]
        diagonal[i : i + k, i : i + k] = b
        i += k
    rng = np.random.default_rng(seed)
    basis = np.linalg.qr(rng.standard_normal((n, n)))[0] @ np.diag(rng.uniform(0.5, 2.0, n))
    return basis @ diagonal @ np.linalg.inv(basis)


class LinearMap:
    """x -> A x + b, with its fixed point (I - A)^-1 b and eigenvalues known."""

    def __init__(self, eigenvalues: list[complex], seed: int = 0) -> None:
        self.eigenvalues = np.array(eigenvalues, dtype=complex)
        self.A = real_block_matrix(list(eigenvalues), seed)
        self.b = np.random.default_rng(seed + 1).uniform(-1.0, 1.0, self.A.shape[0])
        self.x_star = np.linalg.solve(np.eye(self.A.shape[0]) - self.A, self.b)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return self.A @ x + self.b


#: The linear maps of the tests: real eigenvalues; a complex pair; one outside the unit circle.
LINEAR_CASES = {
    "real": [0.5, -0.3, 0.8],
    "complex-pair": [0.6 + 0.5j, 0.6 - 0.5j, 0.2],
    "one-outside": [1.3, 0.4, -0.7 + 0.2j, -0.7 - 0.2j],
}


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
