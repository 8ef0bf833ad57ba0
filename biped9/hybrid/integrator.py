"""The one integrator and the one event locator of biped9 (plant, reference synthesis, tests).

`rk4_step` is classic RK4 on a second-order system q'' = f(t, q, q') whose coordinates add (the
phase models' joints are revolute or prismatic). `locate_event` finds, inside one step, the
first instant at which a guard function reaches zero, by Brent's method on the step size of the
same RK4 step: the located state is exactly the state the integrator reaches there.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

import numpy as np
from scipy.optimize import brentq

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
        (q, v) at t + h: new float64 arrays (rows of one block, which also holds the stages).
    """
    q, v = np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(v, dtype=float)
    half = 0.5 * h
    a1 = _floats(a_start if a_start is not None else acceleration(t, q, v))
    q2, v2, q3, v3, q4, v4, q_end, v_end = np.empty((8, len(q)))
    _stage(q, v, v, a1, half, q2, v2)
    a2 = _floats(acceleration(t + half, q2, v2))
    _stage(q, v, v2, a2, half, q3, v3)
    a3 = _floats(acceleration(t + half, q3, v3))
    _stage(q, v, v3, a3, h, q4, v4)
    a4 = _floats(acceleration(t + h, q4, v4))
    _combine(q, v, v2, v3, v4, a1, a2, a3, a4, h / 6.0, q_end, v_end)
    return q_end, v_end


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
