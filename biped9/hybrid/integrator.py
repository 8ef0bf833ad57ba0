"""The one integrator and the one event locator of biped9 (plant, reference synthesis, tests).

`rk4_step` is classic RK4 on a second-order system q'' = f(t, q, q') whose coordinates add (the
phase models' joints are revolute or prismatic). `locate_event` finds, inside one step, the
first instant at which a guard function reaches zero, by Brent's method on the step size of the
same RK4 step: the located state is exactly the state the integrator reaches there.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TypeVar

import numpy as np

from biped9 import native
from biped9.errors import Biped9Error

#: q'' = f(t, q, q'): accelerations from time [s], positions and velocities.
Acceleration = Callable[[float, np.ndarray, np.ndarray], np.ndarray]

#: Event times are located to this precision [s]: a point then lands within ~1e-12 m of the
#: ground, so fixing a landed foot's pose moves no point by more than ~1e-11 m.
EVENT_TIME_TOL_S = 1e-12

S = TypeVar("S")


def rk4_stage_py(
    q: np.ndarray,
    v: np.ndarray,
    w: np.ndarray,
    a: np.ndarray,
    c: float,
    q_out: np.ndarray,
    v_out: np.ndarray,
) -> None:
    """Write q + c w into q_out and v + c a into v_out (a stage's start: numpy's operations)."""
    q_out[:], v_out[:] = q + c * w, v + c * a


def rk4_combine_py(
    q: np.ndarray,
    v: np.ndarray,
    v2: np.ndarray,
    v3: np.ndarray,
    v4: np.ndarray,
    a1: np.ndarray,
    a2: np.ndarray,
    a3: np.ndarray,
    a4: np.ndarray,
    sixth: float,
    q_out: np.ndarray,
    v_out: np.ndarray,
) -> None:
    """Write RK4's q + h/6 (v + 2 (v2 + v3) + v4) and v + h/6 (a1 + 2 (a2 + a3) + a4)."""
    q_out[:] = q + sixth * (v + 2.0 * (v2 + v3) + v4)
    v_out[:] = v + sixth * (a1 + 2.0 * (a2 + a3) + a4)


_native = native.load("biped9.hybrid._rk4_kernel")
# the compiled twins: the same operations on each element, without numpy's ~0.6 us per
# operation on a dozen numbers (RK4's arithmetic was half of a plant substep's glue)
_stage = _native.rk4_stage if _native else rk4_stage_py
_combine = _native.rk4_combine if _native else rk4_combine_py


def _floats(a: np.ndarray) -> np.ndarray:
    """``a`` as the kernels read it: C-contiguous float64 (itself when it is, as ABA's are)."""
    return np.ascontiguousarray(a, dtype=float)


def rk4_step(
    acceleration: Acceleration,
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    h: float,
    a_start: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """One classic RK4 step of q'' = acceleration(t, q, q') over h.

    The arithmetic is in float64 (what biped9's models give and take).

    Args:
        acceleration: f(t, q, v) -> (n,) accelerations.
        t: time at the start [s].
        q: (n,) positions.
        v: (n,) velocities.
        h: step [s].
        a_start: acceleration(t, q, v), if the caller has it (the first stage is then free).

    Returns:
        (q, v) at t + h: new float64 arrays.
    """
    q, v = np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(v, dtype=float)
    half = 0.5 * h
    a1 = _floats(a_start if a_start is not None else acceleration(t, q, v))
    # eight arrays, not the rows of one block: unpacking a block's rows costs twice as much
    n, empty = len(q), np.empty
    q2, v2, q3, v3 = empty(n), empty(n), empty(n), empty(n)
    q4, v4, q_end, v_end = empty(n), empty(n), empty(n), empty(n)
    _stage(q, v, v, a1, half, q2, v2)
    a2 = _floats(acceleration(t + half, q2, v2))
    _stage(q, v, v2, a2, half, q3, v3)
    a3 = _floats(acceleration(t + half, q3, v3))
    _stage(q, v, v3, a3, h, q4, v4)
    a4 = _floats(acceleration(t + h, q4, v4))
    _combine(q, v, v2, v3, v4, a1, a2, a3, a4, h / 6.0, q_end, v_end)
    return q_end, v_end


def _signbit(x: float) -> bool:
    return math.copysign(1.0, x) < 0.0


def brentq(
    f: Callable[[float], float],
    a: float,
    b: float,
    xtol: float = 2e-12,
    rtol: float = 4 * np.finfo(float).eps,
    maxiter: int = 100,
) -> float:
    """A root of f in [a, b] by Brent's method: scipy.optimize.brentq's, to the bit.

    The same algorithm as scipy's (Brent 1973, chapter 4, as scipy's ``brentq.c`` writes it:
    inverse quadratic interpolation or the secant, else bisection), operation for operation,
    so that it returns the same doubles (the tests compare the two on drawn functions). Here
    so that a walk does not import scipy.optimize, a quarter of a second of `biped9 walk`'s
    start.

    Args:
        f: the function; f(a) and f(b) of opposite signs (or one of them zero).
        a: one end of the bracket.
        b: the other end.
        xtol: absolute tolerance on the root (> 0).
        rtol: relative tolerance on the root (>= 4 eps).
        maxiter: the most iterations.

    Returns:
        x with |x - root| <= xtol + rtol |x| (or f(x) == 0).

    Raises:
        ValueError: for f(a), f(b) of the same sign, a NaN value, or tolerances out of range.
        RuntimeError: if it did not converge within maxiter iterations.
    """
    if maxiter < 0:
        raise ValueError("maxiter must be >= 0")
    if xtol <= 0:
        raise ValueError(f"xtol too small ({xtol:g} <= 0)")
    if rtol < 4 * np.finfo(float).eps:
        raise ValueError(f"rtol too small ({rtol:g} < {4 * np.finfo(float).eps:g})")

    xtol, rtol = float(xtol), float(rtol)  # Python floats throughout, as scipy's C doubles

    def value(x: float) -> float:
        fx = float(f(x))
        if math.isnan(fx):
            raise ValueError(f"the function is NaN at x={x!r}")
        return fx

    x_pre, x_cur = float(a), float(b)
    x_blk, f_blk, s_pre, s_cur = 0.0, 0.0, 0.0, 0.0
    f_pre, f_cur = value(x_pre), value(x_cur)
    if f_pre * f_cur > 0:  # scipy's test (its product may underflow to 0: then no error)
        raise ValueError("f(a) and f(b) must have different signs")
    if f_pre == 0:
        return x_pre
    if f_cur == 0:
        return x_cur
    for _ in range(maxiter):
        if f_pre != 0 and f_cur != 0 and _signbit(f_pre) != _signbit(f_cur):
            x_blk, f_blk = x_pre, f_pre
            s_pre = s_cur = x_cur - x_pre
        if abs(f_blk) < abs(f_cur):
            x_pre, x_cur, x_blk = x_cur, x_blk, x_cur
            f_pre, f_cur, f_blk = f_cur, f_blk, f_cur
        delta = (xtol + rtol * abs(x_cur)) / 2
        s_bis = (x_blk - x_cur) / 2
        if f_cur == 0 or abs(s_bis) < delta:
            return x_cur
        if abs(s_pre) > delta and abs(f_cur) < abs(f_pre):
            if x_pre == x_blk:  # interpolate (secant)
                s_try = -f_cur * (x_cur - x_pre) / (f_cur - f_pre)
            else:  # extrapolate (inverse quadratic)
                d_pre = (f_pre - f_cur) / (x_pre - x_cur)
                d_blk = (f_blk - f_cur) / (x_blk - x_cur)
                s_try = -f_cur * (f_blk * d_blk - f_pre * d_pre) / (d_blk * d_pre * (f_blk - f_pre))
            limit = abs(s_pre) if abs(s_pre) < 3 * abs(s_bis) - delta else 3 * abs(s_bis) - delta
            if 2 * abs(s_try) < limit:  # a good short step
                s_pre, s_cur = s_cur, s_try
            else:
                s_pre = s_cur = s_bis
        else:
            s_pre = s_cur = s_bis
        x_pre, f_pre = x_cur, f_cur
        x_cur += s_cur if abs(s_cur) > delta else (delta if s_bis > 0 else -delta)
        f_cur = value(x_cur)
    raise RuntimeError(f"brentq: no convergence in {maxiter} iterations (at x={x_cur!r})")


def locate_event(
    advance: Callable[[float], S],
    guard: Callable[[S], float],
    h: float,
    tol: float = EVENT_TIME_TOL_S,
) -> tuple[float, S]:
    """The first time in (0, h] at which ``guard(advance(s))`` reaches zero, and the state there.

    The guard must be > 0 at s = 0 and <= 0 at s = h (the caller saw it cross). The state
    returned is on the far side of the root (guard <= 0, to within ``tol``), so an event is
    never returned before it happened.

    Args:
        advance: s -> the state after integrating a step of length s from the step's start.
        guard: state -> a scalar that crosses zero at the event.
        h: the step in which the guard crossed [s].
        tol: precision of the located time [s].

    Returns:
        (s_event, state at s_event).

    Raises:
        Biped9Error: if the guard is still positive at s = h (the caller's contract).
    """
    value_at_end = guard(advance(h))
    if value_at_end > 0.0:
        raise Biped9Error(f"the guard did not cross zero in the step (it is {value_at_end:g})")
    if value_at_end == 0.0:
        return h, advance(h)
    if guard(advance(0.0)) <= 0.0:  # already there (a guard that starts at zero)
        return 0.0, advance(0.0)
    s = brentq(lambda s: guard(advance(s)), 0.0, h, xtol=tol, rtol=4 * np.finfo(float).eps)
    # brentq returns a point within tol of the root; step to the side where the event happened
    s_event = min(h, s + tol) if guard(advance(s)) > 0.0 else s
    return s_event, advance(s_event)
