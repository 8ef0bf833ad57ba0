"""A linear return map x -> A x + b with chosen eigenvalues: the simplest case with known answers.

Its fixed point is (I - A)^-1 b and its multipliers are the eigenvalues of A, exactly; central
differences of it are exact up to round-off. The tests and docs/stability.md use it to show that
Newton and the multipliers recover what was put in.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from biped9.stability.errors import StabilityError

#: The linear maps of the tests and docs: real eigenvalues; a complex pair; one outside the unit
#: circle (with a complex pair inside).
LINEAR_CASES: dict[str, tuple[complex, ...]] = {
    "real": (0.5, -0.3, 0.8),
    "complex-pair": (0.6 + 0.5j, 0.6 - 0.5j, 0.2),
    "one-outside": (1.3, 0.4, -0.7 + 0.2j, -0.7 - 0.2j),
}


class LinearMap:
    """x -> A x + b, with A real, of the given eigenvalues, in a seeded basis.

    Each real eigenvalue is a 1x1 block, each complex pair a +- i b the block [[a, b], [-b, a]];
    a random orthogonal matrix times a diagonal in [0.5, 2] (condition <= 4) hides the blocks.

    Attributes:
        eigenvalues: (n,) the eigenvalues, complex.
        A: (n, n) the matrix.
        b: (n,) the offset, uniform in [-1, 1].
        x_star: (n,) the fixed point (I - A)^-1 b.

    Args:
        eigenvalues: real numbers and complex conjugate pairs (each pair given both ways).
        seed: seed of the basis and of b.

    Raises:
        StabilityError: a complex eigenvalue without its conjugate, or an eigenvalue 1 (no
            unique fixed point).
    """

    def __init__(self, eigenvalues: Sequence[complex], seed: int = 0) -> None:
        values = np.array(eigenvalues, dtype=complex)
        upper = sorted(z for z in values if z.imag > 0.0)
        lower = sorted(z.conjugate() for z in values if z.imag < 0.0)
        if len(upper) != len(lower) or not np.array_equal(upper, lower):
            raise StabilityError(f"complex eigenvalues must come in conjugate pairs, got {values}")
        if np.any(np.isclose(values, 1.0, rtol=0.0, atol=1e-12)):
            raise StabilityError("an eigenvalue 1 leaves the fixed point undetermined")
        blocks = [np.array([[z.real]]) for z in values if z.imag == 0.0]
        blocks += [np.array([[z.real, z.imag], [-z.imag, z.real]]) for z in upper]
        n = values.size
        block_diagonal = np.zeros((n, n))
        i = 0
        for block in blocks:
            k = block.shape[0]
            block_diagonal[i : i + k, i : i + k] = block
            i += k
        rng = np.random.default_rng(seed)
        orthogonal = np.linalg.qr(rng.standard_normal((n, n)))[0]
        basis = orthogonal @ np.diag(rng.uniform(0.5, 2.0, n))
        self.eigenvalues = values
        self.A = basis @ block_diagonal @ np.linalg.inv(basis)
        self.b = rng.uniform(-1.0, 1.0, n)
        self.x_star = np.linalg.solve(np.eye(n) - self.A, self.b)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """A x + b, (n,)."""
        return np.asarray(self.A @ x + self.b)
