"""Trajectory checks at the animation's boundary, and resampling on the display clock."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import ShapeError, UnknownNameError
from biped9.viz import TrajectoryError, check_trajectory, resample
from biped9.viz.playback import support_changes

NQ = 11


def _trajectory(n: int = 5) -> tuple[np.ndarray, np.ndarray, list[str]]:
    t = np.linspace(0.0, 1.0, n)
    q = np.outer(t, np.arange(1, NQ + 1))
    return t, q, ["left"] * n


def test_resample_is_uniform_and_lasts_the_motion() -> None:
    t, q, s = _trajectory()
    t = t + 3.0  # playback starts at the first sample
    pb = resample(t, q, s, NQ, fps=30)
    assert pb.times_s[0] == 0.0 and pb.duration_s == pytest.approx(1.0)
    assert pb.n_frames == 31
    np.testing.assert_allclose(np.diff(pb.times_s), 1 / 30)
    np.testing.assert_allclose(pb.frame_numbers, np.arange(31))
    np.testing.assert_allclose(pb.q_world, np.outer(pb.times_s, np.arange(1, NQ + 1)), atol=1e-12)


def test_duration_not_a_multiple_of_the_frame_time_ends_on_the_last_sample() -> None:
    t, q, s = _trajectory()
    pb = resample(t * 1.01, q, s, NQ, fps=30)
    assert pb.duration_s == pytest.approx(1.01)
    np.testing.assert_allclose(pb.q_world[-1], q[-1])


def test_support_is_held_and_switches_at_a_repeated_time() -> None:
    # an impact: two samples at t = 0.5, the support exchanged at the second one
    t = np.array([0.0, 0.25, 0.5, 0.5, 0.75, 1.0])
    q = np.zeros((6, NQ))
    s = ["left", "left", "left", "right", "right", "right"]
    pb = resample(t, q, s, NQ, fps=8)
    expected = ["left"] * 4 + ["right"] * 5  # 0, 1/8, .., 3/8 left; from 4/8 = 0.5 right
    assert list(pb.support) == expected
    assert support_changes(pb.support) == [0, 4]


@settings(max_examples=40, deadline=None)
@given(
    steps=st.lists(st.floats(0.0, 0.3), min_size=1, max_size=30).filter(lambda s: sum(s) > 1e-3),
    fps=st.floats(5.0, 120.0),
)
@pytest.mark.slow
def test_resample_property(steps: list[float], fps: float) -> None:
    t = np.concatenate([[0.0], np.cumsum(steps)])
    q = np.column_stack([np.sin(t + j) for j in range(NQ)])
    s = ["left" if i % 3 else "right" for i in range(len(t))]
    pb = resample(t, q, s, NQ, fps)
    assert pb.times_s[-1] == pytest.approx(t[-1])
    assert np.all(np.diff(pb.times_s) <= 1 / fps + 1e-9)
    for k, tk in enumerate(pb.times_s):
        last = int(np.searchsorted(t, tk, side="right")) - 1
        assert pb.support[k] == s[last]
        assert np.min(q[:, 0]) - 1e-12 <= pb.q_world[k, 0] <= np.max(q[:, 0]) + 1e-12


def test_accepts_numpy_string_arrays() -> None:
    t, q, _ = _trajectory()
    _, _, support = check_trajectory(t, q, np.array(["left", "right"] * 2 + ["left"]), NQ)
    assert support == ("left", "right", "left", "right", "left")


@pytest.mark.parametrize(
    ("t", "q", "support", "error", "match"),
    [
        (
            np.zeros((5, 1)),
            np.zeros((5, NQ)),
            ["left"] * 5,
            ShapeError,
            r"expected t of shape \(N,\) with N >= 2, got \(5, 1\)",
        ),
        (np.zeros(1), np.zeros((1, NQ)), ["left"], ShapeError, r"N >= 2, got \(1,\)"),
        (
            np.linspace(0, 1, 5),
            np.zeros((5, 10)),
            ["left"] * 5,
            ShapeError,
            r"expected q_world of shape \(5, 11\), got \(5, 10\)",
        ),
        (
            np.linspace(0, 1, 5),
            np.zeros((4, NQ)),
            ["left"] * 5,
            ShapeError,
            r"expected q_world of shape \(5, 11\), got \(4, 11\)",
        ),
        (
            np.linspace(0, 1, 5),
            np.zeros((5, NQ)),
            ["left"] * 4,
            ShapeError,
            r"expected support of shape \(5,\), got \(4,\)",
        ),
        (np.linspace(0, 1, 5), np.zeros((5, NQ)), "left", ShapeError, "got a string"),
        (
            np.linspace(0, 1, 5),
            np.zeros((5, NQ)),
            ["left"] * 4 + ["lft"],
            UnknownNameError,
            r"unknown support 'lft'; supports are: left, right",
        ),
        (
            np.linspace(0, 1, 5),
            np.zeros((5, NQ)),
            ["left"] * 4 + [1],
            UnknownNameError,
            r"unknown support '1'",
        ),
        (
            np.array([0.0, 0.5, 0.4, 0.6, 1.0]),
            np.zeros((5, NQ)),
            ["left"] * 5,
            TrajectoryError,
            r"t must not decrease: t\[1\] = 0.5 s > t\[2\] = 0.4 s",
        ),
        (np.zeros(5), np.zeros((5, NQ)), ["left"] * 5, TrajectoryError, "t spans no time"),
        (
            np.array([0.0, np.nan, 0.5, 0.7, 1.0]),
            np.zeros((5, NQ)),
            ["left"] * 5,
            TrajectoryError,
            r"t is not finite at index \(1,\)",
        ),
        (
            np.linspace(0, 1, 5),
            np.full((5, NQ), np.inf),
            ["left"] * 5,
            TrajectoryError,
            r"q_world is not finite at index \(0, 0\)",
        ),
    ],
)
def test_bad_trajectories(
    t: np.ndarray, q: np.ndarray, support: object, error: type[Exception], match: str
) -> None:
    with pytest.raises(error, match=match):
        check_trajectory(t, q, support, NQ)


@pytest.mark.parametrize("fps", [0.0, -5.0, float("nan")])
def test_bad_fps(fps: float) -> None:
    t, q, s = _trajectory()
    with pytest.raises(TrajectoryError, match="fps must be a positive number"):
        resample(t, q, s, NQ, fps)
