"""The errors of the stability analysis: a return map that failed, and input it cannot use."""

from __future__ import annotations

import numbers

import numpy as np

from biped9.errors import Biped9Error


class StabilityError(Biped9Error, ValueError):
    """The analysis cannot run as asked (bad tolerance, step, basis); the message says why."""


class ReturnMapFailedError(Biped9Error):
    """The return map could not take the step from the state it was given.

    This is how a return map signals that the system did not reach the section again: the robot
    fell, the rimless wheel stalled and rolled back, the integrator gave up. Every function of
    `biped9.stability` that iterates a map catches it and reports it in its result.

    Attributes:
        reason: what happened ("fell at t = 0.41 s: hip below 0.3 m").
    """

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


def check_positive(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise `StabilityError` unless it is finite and > 0.

    Args:
        name: what the value is, for the message ("tol", "difference step").
        value: the value to check.

    Returns:
        ``value`` as a float.

    Raises:
        StabilityError: "tol must be finite and > 0, got -1".
    """
    number = float(value)
    if not (np.isfinite(number) and number > 0.0):
        raise StabilityError(f"{name} must be finite and > 0, got {value!r}")
    return number


def check_count(name: str, value: int) -> int:
    """Return ``value``, or raise `StabilityError` unless it is an integer >= 1.

    Args:
        name: what the value is, for the message ("max_iterations").
        value: the value to check.

    Returns:
        ``value`` as an int.

    Raises:
        StabilityError: "max_iterations must be an integer >= 1, got 0".
    """
    if not isinstance(value, numbers.Integral) or isinstance(value, bool) or value < 1:
        raise StabilityError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)
