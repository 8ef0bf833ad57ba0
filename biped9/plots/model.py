"""Figures of the model itself: the foot's reconstruction and a pose as a stick figure."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from biped9.model.parameters import SIDES
from biped9.model.robot import Robot
from biped9.model.urdf import check_side

if TYPE_CHECKING:
    from matplotlib.axes import Axes

_COLORS = {"left": "#d9541a", "right": "#0072bd", "trunk": "#7f7f7f"}


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=(7.0, 3.6))
    return ax


def _arc(ax: Axes, center: np.ndarray, start: float, end: float, radius: float, label: str) -> None:
    """An angle mark from direction ``start`` to ``end`` [rad, from +x] with a label."""
    t = np.linspace(start, end, 30)
    ax.plot(center[0] + radius * np.cos(t), center[1] + radius * np.sin(t), "k-", lw=0.8)
    mid = 0.5 * (start + end)
    ax.annotate(
        label,
        xy=(center[0] + 1.9 * radius * math.cos(mid), center[1] + 1.9 * radius * math.sin(mid)),
        ha="center",
        va="center",
        fontsize=9,
    )


def _direction(a: np.ndarray, b: np.ndarray) -> float:
    d = b - a
    return math.atan2(d[1], d[0])


def plot_foot(robot: Robot, ax: Axes | None = None, side: str = "left") -> Axes:
    """Draw the foot of ``side`` as the model builds it: heel triangle K-A-M and toe M-B.

    The points, the interior angles (alpha at A, delta at M, pi - gamma at K), the sides and the
    c.o.g.s of the heel and toe segments, in the foot's frame at M (x forward, z up) [m].

    Args:
        robot: the robot (its parameters define the foot).
        ax: the axes to draw in; a new figure when omitted.
        side: "left" or "right".

    Returns:
        the axes.
    """
    check_side(side)
    ax = _axes(ax)
    foot = robot.foot(side)
    heel = robot.params.heel
    K, A, M, B = foot.K, foot.A, foot.M, foot.B
    color = _COLORS[side]
    ax.axhline(0.0, color="0.6", lw=0.8, ls="--", zorder=0)
    ax.fill(*np.array([K, A, M]).T, color=color, alpha=0.25, lw=0)
    ax.plot(*np.array([K, A, M, K]).T, "-", color=color, lw=2, label="heel segment (K-A-M)")
    ax.plot(*np.array([M, B]).T, "-", color=color, lw=4, alpha=0.6, label="toe segment (M-B)")
    ax.plot([K[0], K[0]], [K[1], K[1] + 0.05], ":", color="k", lw=1, label="shin (to the knee)")
    for name, point, offset in (
        ("K", K, (-0.004, 0.006)),
        ("A", A, (-0.008, -0.008)),
        ("M", M, (0.0, -0.010)),
        ("B", B, (0.004, -0.008)),
    ):
        ax.plot(*point, "ko", ms=4)
        ax.annotate(name, xy=point + np.array(offset), ha="center", va="center", fontsize=11)
    ax.plot(*foot.heel_com, "x", color="k", ms=7, label="c.o.g. of heel and toe")
    ax.plot(*foot.toe_com, "x", color="k", ms=7)
    r = 0.012
    _arc(ax, A, 0.0, _direction(A, K), r, f"α = {math.degrees(heel.alpha):.0f}°")
    _arc(ax, M, _direction(M, K), math.pi, r, f"δ = {math.degrees(heel.delta):.0f}°")
    k_angle = math.pi - heel.alpha - heel.delta
    _arc(
        ax,
        K,
        _direction(K, A) + 2 * math.pi if _direction(K, A) < 0 else _direction(K, A),
        _direction(K, M) + 2 * math.pi,
        0.008,
        f"{math.degrees(k_angle):.0f}° ≈ π − γ",
    )
    text = (
        f"|KM| = L = {np.linalg.norm(K - M):.4f} m\n"
        f"|KA| = {np.linalg.norm(K - A):.4f} m, |AM| = {np.linalg.norm(M - A):.4f} m\n"
        f"ankle height {foot.ankle_height:.4f} m, K {-K[0]:.4f} m behind M\n"
        f"sole |AB| = {foot.length:.4f} m"
    )
    ax.text(0.55, 0.6, text, transform=ax.transAxes, va="top", fontsize=8.5, family="monospace")
    ax.set_aspect("equal")
    ax.set_xlim(A[0] - 0.02, B[0] + 0.02)
    ax.set_ylim(-0.025, K[1] + 0.06)
    ax.set_xlabel("x [m] (forward)")
    ax.set_ylabel("z [m]")
    ax.set_title(f"{side} foot: the heel triangle and the toe segment (frame at M)")
    ax.legend(loc="upper right", fontsize=8)
    return ax


def plot_pose(robot: Robot, j: np.ndarray, support: str = "left", ax: Axes | None = None) -> Axes:
    """Draw the robot at joint angles ``j`` on the ``support`` foot, as a stick figure.

    Args:
        robot: the robot.
        j: (8,) URDF joint angles [rad] in chain order from the support toe.
        support: "left" or "right", the foot whose toe segment is fixed flat at the origin.
        ax: the axes to draw in; a new figure when omitted.

    Returns:
        the axes.
    """
    check_side(support)
    ax = _axes(ax)
    kick = robot.model(support, "kick")
    j = np.asarray(j, dtype=float)

    def p(frame: str) -> np.ndarray:
        return kick.frame_position(j, frame)

    for side in SIDES:
        color = _COLORS[side]
        foot = [p(f"{side}_{n}") for n in ("K", "A", "M", "K")]
        ax.plot(*np.array(foot).T, "-", color=color, lw=1.5)
        ax.plot(*np.array([p(f"{side}_M"), p(f"{side}_B")]).T, "-", color=color, lw=2.5)
        # the leg: K -> knee -> hip; the knee is the thigh's frame on the support side (each
        # link's frame sits at the joint to its parent) and the shin's frame on the swing side
        knee = p(f"{side}_thigh") if side == support else p(f"{side}_shin")
        leg = [p(f"{side}_K"), knee, p("trunk_hip")]
        ax.plot(*np.array(leg).T, "-o", color=color, lw=2.5, ms=3, label=f"{side} leg")
    ax.plot(*np.array([p("trunk_hip"), p("trunk_top")]).T, "-", color=_COLORS["trunk"], lw=4)
    com = kick.center_of_mass(j)
    ax.plot(*com, "kx", ms=8, label="c.o.g.")
    ax.axhline(0.0, color="0.6", lw=0.8, ls="--", zorder=0)
    ax.set_aspect("equal")
    ax.set_xlim(com[0] - 0.55, com[0] + 0.55)
    ax.set_xlabel("x [m] (forward)")
    ax.set_ylabel("z [m]")
    ax.legend(loc="upper right", fontsize=8)
    return ax
