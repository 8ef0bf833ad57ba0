"""A synthetic motion to exercise the animation until (and besides) the simulated walk.

Not a gait and not physics: the left foot stays flat while the whole robot slides forward, the
right leg swings from behind to ahead (knee bending, foot kept parallel to the ground) and the
trunk sways a little. The support label switches from left to right halfway, so the support
marks change too. The browser test and ``scripts/make_animation_screenshots.py`` use it.
"""

from __future__ import annotations

import numpy as np

from biped9.model.robot import Robot


def demo_trajectory(
    robot: Robot, duration_s: float = 2.0, rate_hz: float = 100.0, speed_m_s: float = 0.25
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A synthetic trajectory in the simulator's format.

    Args:
        robot: the robot (its air model gives the configuration size).
        duration_s: duration [s].
        rate_hz: sampling rate [1/s].
        speed_m_s: forward speed of the whole robot [m/s].

    Returns:
        t (N,) [s], q_world (N, 11) configurations of ``robot.model("left", "air")``, support
        (N,) "left" for the first half, "right" after.
    """
    nq = robot.model("left", "air").nq
    t = np.linspace(0.0, duration_s, round(duration_s * rate_hz) + 1)
    s = t / duration_s
    q = np.zeros((len(t), nq))
    q[:, 0] = speed_m_s * t  # x of the left toe's frame
    q[:, 6] = 0.08 * np.sin(2 * np.pi * s)  # left hip: the trunk sways
    right_hip = 0.35 * np.cos(np.pi * s) - q[:, 6]  # swing thigh from behind to ahead
    right_knee = 0.7 * np.sin(np.pi * s)  # bent mid-swing, to clear the ground
    q[:, 7] = right_hip
    q[:, 8] = right_knee
    q[:, 9] = -(q[:, 6] + right_hip + right_knee)  # right ankle: swing foot parallel to ground
    support = np.where(s < 0.5, "left", "right")
    return t, q, support
