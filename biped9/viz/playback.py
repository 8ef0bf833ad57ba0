"""A trajectory checked at the boundary and resampled at the display rate, for playback.

The simulator gives samples at its own (possibly uneven) times: ``t`` (N,), ``q_world`` (N, 11)
configurations of the left-rooted air model (the whole robot's world pose, whatever the support)
and ``support`` (N,) strings. Playback needs them on a uniform clock: configurations are
interpolated linearly (they are continuous, also across impacts and support exchanges), the
support is held from the last sample at or before each display time.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from biped9.errors import ShapeError, UnknownNameError, check_shape
from biped9.model.parameters import SIDES
from biped9.viz.errors import TrajectoryError

#: Frames per second of the playback when none is given (meshcat's default).
DEFAULT_FPS = 30.0


@dataclass(frozen=True)
class Playback:
    """A trajectory on the display clock.

    Attributes:
        times_s: (F,) display times from the trajectory's first sample [s], uniform, from 0 to
            the trajectory's duration.
        q_world: (F, nq) configurations of the left-rooted air model at those times.
        support: (F,) the support foot at those times, "left" or "right".
        fps: display frames per second [1/s].
    """

    times_s: np.ndarray
    q_world: np.ndarray
    support: tuple[str, ...]
    fps: float

    @property
    def n_frames(self) -> int:
        """Number of display frames F."""
        return int(self.times_s.shape[0])

    @property
    def duration_s(self) -> float:
        """Duration of the playback [s] (the trajectory's last time minus its first)."""
        return float(self.times_s[-1])

    @property
    def frame_numbers(self) -> np.ndarray:
        """(F,) the times in frames (``times_s * fps``), the unit of meshcat's key frames."""
        return self.times_s * self.fps


def check_trajectory(
    t: object, q_world: object, support: object, nq: int
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Check a trajectory to animate and return it as arrays.

    Args:
        t: (N,) sample times [s], non-decreasing (a repeated time is allowed: an impact gives two
            samples at one instant), N >= 2, with t[-1] > t[0].
        q_world: (N, nq) configurations of the left-rooted air model.
        support: (N,) "left" or "right" per sample.
        nq: the air model's configuration size (11).

    Returns:
        (t, q_world, support) as float arrays and a tuple of strings.

    Raises:
        ShapeError: for arrays of the wrong shape ("expected q_world of shape (200, 11), ...").
        UnknownNameError: for a support that is neither "left" nor "right".
        TrajectoryError: for times that go back or span no time, or non-finite values.
    """
    t_arr = np.asarray(t, dtype=float)
    if t_arr.ndim != 1 or t_arr.shape[0] < 2:
        raise ShapeError(f"expected t of shape (N,) with N >= 2, got {t_arr.shape}")
    n = t_arr.shape[0]
    q_arr = np.asarray(q_world, dtype=float)
    check_shape("q_world", q_arr, (n, nq))
    supports = _support_tuple(support, n)
    for name, values in (("t", t_arr), ("q_world", q_arr)):
        if not np.all(np.isfinite(values)):
            bad = np.argwhere(~np.isfinite(values))[0]
            raise TrajectoryError(f"{name} is not finite at index {tuple(int(i) for i in bad)}")
    steps = np.diff(t_arr)
    if np.any(steps < 0):
        i = int(np.argmax(steps < 0))
        raise TrajectoryError(
            f"t must not decrease: t[{i}] = {t_arr[i]:g} s > t[{i + 1}] = {t_arr[i + 1]:g} s"
        )
    if t_arr[-1] <= t_arr[0]:
        raise TrajectoryError(f"t spans no time: from {t_arr[0]:g} s to {t_arr[-1]:g} s")
    return t_arr, q_arr, supports


def _support_tuple(support: object, n: int) -> tuple[str, ...]:
    if isinstance(support, str):
        raise ShapeError(f"expected support of shape ({n},) (one side per sample), got a string")
    values = np.asarray(support, dtype=object)
    if values.shape != (n,):
        raise ShapeError(f"expected support of shape ({n},), got {values.shape}")
    result = tuple(str(s) if isinstance(s, str | np.str_) else repr(s) for s in values)
    for side in result:
        if side not in SIDES:
            raise UnknownNameError("support", side, SIDES)
    return result


def resample(
    t: object,
    q_world: object,
    support: object,
    nq: int,
    fps: float = DEFAULT_FPS,
) -> Playback:
    """Check a trajectory (`check_trajectory`) and put it on a uniform clock of ``fps`` frames/s.

    Args:
        t: (N,) sample times [s].
        q_world: (N, nq) configurations of the left-rooted air model.
        support: (N,) "left" / "right" per sample.
        nq: the air model's configuration size.
        fps: display frames per second, > 0. The last display time is the trajectory's duration
            exactly, so playback lasts as long as the motion (real time).

    Returns:
        the `Playback`, with times from 0 (the trajectory's first sample).

    Raises:
        ShapeError, UnknownNameError, TrajectoryError: see `check_trajectory`; TrajectoryError
            also for a non-positive ``fps``.
    """
    if not (np.isfinite(fps) and fps > 0):
        raise TrajectoryError(f"fps must be a positive number, got {fps!r}")
    t_arr, q_arr, supports = check_trajectory(t, q_world, support, nq)
    duration = float(t_arr[-1] - t_arr[0])
    n_frames = int(np.ceil(duration * fps - 1e-9)) + 1
    times = np.linspace(0.0, duration, n_frames)
    t_rel = t_arr - t_arr[0]
    q_frames = np.column_stack([np.interp(times, t_rel, q_arr[:, j]) for j in range(nq)])
    # the last sample at or before each display time (the new support at an exchange instant)
    held = np.clip(np.searchsorted(t_rel, times, side="right") - 1, 0, len(supports) - 1)
    return Playback(
        times_s=times,
        q_world=q_frames,
        support=tuple(supports[i] for i in held),
        fps=float(fps),
    )


def support_changes(support: Sequence[str]) -> list[int]:
    """Indices where the support differs from the sample before (0 included)."""
    return [0] + [i for i in range(1, len(support)) if support[i] != support[i - 1]]
