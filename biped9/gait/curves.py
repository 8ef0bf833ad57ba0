"""C2 curves through keyframes: piecewise quintic Hermite splines with analytic derivatives.

Each segment between two knots is the unique quintic that matches position, velocity and
acceleration at both ends, so the curve is C2 wherever the knots give one acceleration, and its
first and second derivatives are exact polynomials (the references' q_d' and q_d'' of eq. 13).
Before the first knot and after the last, the curve continues as the quadratic of the end knot's
position, velocity and acceleration (a curve that ends at rest holds its position).
"""

from __future__ import annotations

import bisect
import itertools
from dataclasses import dataclass

import numpy as np

from biped9.errors import ParameterError


@dataclass(frozen=True)
class Knot:
    """A keyframe: time [s], position, velocity and acceleration (rad, rad/s, rad/s^2)."""

    t: float
    q: float
    qd: float = 0.0
    qdd: float = 0.0


def _quintic_coefficients(k0: Knot, k1: Knot) -> np.ndarray:
    """Coefficients c0..c5 in the normalized time u = (t - t0)/h, scaled to position units."""
    h = k1.t - k0.t
    p0, v0, a0 = k0.q, k0.qd * h, k0.qdd * h * h
    p1, v1, a1 = k1.q, k1.qd * h, k1.qdd * h * h
    return np.array(
        [
            p0,
            v0,
            a0 / 2.0,
            10 * (p1 - p0) - 6 * v0 - 4 * v1 - 1.5 * a0 + 0.5 * a1,
            -15 * (p1 - p0) + 8 * v0 + 7 * v1 + 1.5 * a0 - a1,
            6 * (p1 - p0) - 3 * (v0 + v1) - 0.5 * (a0 - a1),
        ]
    )


class QuinticSpline:
    """A C2 curve through knots (strictly increasing times).

    Args:
        knots: at least two `Knot`s.

    Raises:
        ParameterError: fewer than two knots, or times not strictly increasing.
    """

    def __init__(self, knots: list[Knot] | tuple[Knot, ...]) -> None:
        if len(knots) < 2:
            raise ParameterError(f"a spline needs at least two knots, got {len(knots)}")
        times = np.array([k.t for k in knots], dtype=float)
        if np.any(np.diff(times) <= 0.0):
            raise ParameterError(f"knot times must be strictly increasing, got {times.tolist()}")
        self.knots = tuple(knots)
        self._t = times
        self._h = np.diff(times)
        self._c = np.array([_quintic_coefficients(a, b) for a, b in itertools.pairwise(knots)])
        # the same numbers as Python floats, for `values` (a scalar call in the synthesis' RK4)
        self._t_list, self._h_list = times.tolist(), self._h.tolist()
        self._c_list = [tuple(row) for row in self._c.tolist()]

    @property
    def t_start(self) -> float:
        """Time of the first knot [s]."""
        return float(self._t[0])

    @property
    def t_end(self) -> float:
        """Time of the last knot [s]."""
        return float(self._t[-1])

    def __call__(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration at ``t`` (scalar or array) [rad, rad/s, rad/s^2].

        Outside the knots the curve continues with the end knot's position, velocity and
        acceleration as a quadratic (so a curve ending at rest holds its position).
        """
        if isinstance(t, float):
            return self._at(t)
        t = np.asarray(t, dtype=float)
        seg = np.clip(np.searchsorted(self._t, t, side="right") - 1, 0, len(self._h) - 1)
        h = self._h[seg]
        u = np.clip((t - self._t[seg]) / h, 0.0, 1.0)
        c = self._c[seg].T if t.ndim else self._c[seg]
        pos = c[0] + u * (c[1] + u * (c[2] + u * (c[3] + u * (c[4] + u * c[5]))))
        vel = (c[1] + u * (2 * c[2] + u * (3 * c[3] + u * (4 * c[4] + u * 5 * c[5])))) / h
        acc = (2 * c[2] + u * (6 * c[3] + u * (12 * c[4] + u * 20 * c[5]))) / (h * h)
        # beyond the ends: a quadratic continuation with the end knot's rates
        first, last = self.knots[0], self.knots[-1]
        before, after = t < self._t[0], t > self._t[-1]
        if np.any(before) or np.any(after):
            dt = np.where(before, t - first.t, t - last.t)
            k_q = np.where(before, first.q, last.q)
            k_v = np.where(before, first.qd, last.qd)
            k_a = np.where(before, first.qdd, last.qdd)
            out = before | after
            pos = np.where(out, k_q + k_v * dt + 0.5 * k_a * dt * dt, pos)
            vel = np.where(out, k_v + k_a * dt, vel)
            acc = np.where(out, k_a, acc)
        return pos, vel, acc

    def values(self, t: float) -> tuple[float, float, float]:
        """Position, velocity, acceleration at a scalar ``t``, as Python floats.

        The same operations as `__call__`, on floats: the synthesis evaluates every task curve
        at each of its RK4 stages, where numpy's calls on single numbers cost more than the
        arithmetic.
        """
        times, last = self._t_list, len(self._h_list) - 1
        seg = min(max(bisect.bisect_right(times, t) - 1, 0), last)
        h = self._h_list[seg]
        u = min(max((t - times[seg]) / h, 0.0), 1.0)
        c0, c1, c2, c3, c4, c5 = self._c_list[seg]
        pos = c0 + u * (c1 + u * (c2 + u * (c3 + u * (c4 + u * c5))))
        vel = (c1 + u * (2 * c2 + u * (3 * c3 + u * (4 * c4 + u * 5 * c5)))) / h
        acc = (2 * c2 + u * (6 * c3 + u * (12 * c4 + u * 20 * c5))) / (h * h)
        if t < times[0] or t > times[-1]:
            knot = self.knots[0] if t < times[0] else self.knots[-1]
            dt = t - knot.t
            pos = knot.q + knot.qd * dt + 0.5 * knot.qdd * dt * dt
            vel, acc = knot.qd + knot.qdd * dt, knot.qdd
        return pos, vel, acc

    def _at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """`__call__` at a scalar ``t``: `values` as numpy scalars, as the array path returns."""
        values = np.array(self.values(t))
        return values[0], values[1], values[2]
