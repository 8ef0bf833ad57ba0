"""Maps with known answers for the stability tests: linear maps with chosen eigenvalues."""

from __future__ import annotations

import numpy as np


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
