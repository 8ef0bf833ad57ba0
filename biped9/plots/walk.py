"""Figures of a walk in the paper's units and joint names (Figs. 6-10).

The paper's joint coordinates q1..q8 are support-relative (q1 the support metatarsal ... q8 the
swing metatarsal), so its curves jump at each support exchange, as the paper's do.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from biped9.model.coordinates import paper_from_joints, paper_rates_from_joint_rates
from biped9.model.parameters import PaperCoordinates
from biped9.model.robot import Robot
from biped9.sim.trajectory import Trajectory

#: The paper's joint names, q1..q8.
PAPER_JOINT_NAMES = (
    "q1 support metatarsal",
    "q2 support ankle",
    "q3 support knee",
    "q4 support hip",
    "q5 swing hip",
    "q6 swing knee",
    "q7 swing ankle",
    "q8 swing metatarsal",
)


#: Fixed margins of the 4 x 2 joint grid: the widest `tight_layout` found for it on a walk whose
#: errors and torques were scaled by 1 to 5,000 (tick labels up to "-0.125" and "1e6"; measured
#: at left 0.112, wspace 0.295). `tight_layout` draws a figure once more to measure it: 0.3-0.6 s
#: per figure of a walk. The stick figure's margins, whose aspect is the robot's, are not fixed.
_JOINT_GRID_MARGINS = {
    "left": 0.115,
    "right": 0.985,
    "bottom": 0.065,
    "top": 0.945,
    "wspace": 0.3,
    "hspace": 0.13,
}


#: Fixed margins of the ground reaction's 3 panels, found the same way (forces scaled 1 to 5,000:
#: tight_layout's left 0.076-0.099, top 0.897-0.922, hspace 0.131-0.135).
_REACTION_MARGINS = {"left": 0.1, "right": 0.985, "bottom": 0.1, "top": 0.895, "hspace": 0.14}


def _joint_grid(title: str) -> tuple[Any, np.ndarray]:
    import matplotlib.pyplot as plt  # the backend is the caller's: inline, a window, or Agg

    fig, axes = plt.subplots(4, 2, figsize=(11, 9), sharex=True, gridspec_kw=_JOINT_GRID_MARGINS)
    fig.suptitle(title)
    return fig, axes.T.ravel()  # q1..q4 down the left column, q5..q8 down the right


def _step_lines(ax: Any, trajectory: Trajectory) -> None:
    starts = trajectory.t[np.flatnonzero(np.diff(trajectory.step)) + 1]
    for t in starts:
        ax.axvline(t, color="0.8", lw=0.8, zorder=0)


def _joint_figure(
    trajectory: Trajectory,
    title: str,
    curves: list[tuple[np.ndarray, dict[str, Any]]],
    unit: str,
    zero_line: bool = False,
) -> Any:
    """The 4 x 2 grid of the paper's joints, each of ``curves`` drawn against time.

    ``curves`` are (values (N, 8), plot keywords); each panel shows the step boundaries and is
    labelled with the joint's name and ``unit``.
    """
    fig, axes = _joint_grid(title)
    for i, ax in enumerate(axes):
        for values, style in curves:
            ax.plot(trajectory.t, values[:, i], **style)
        if zero_line:
            ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_ylabel(f"{PAPER_JOINT_NAMES[i]}\n{unit}", fontsize=8)
        _step_lines(ax, trajectory)
    if any("label" in style for _, style in curves):
        axes[0].legend(fontsize=8)
    for ax in (axes[3], axes[7]):
        ax.set_xlabel("t [s]")
    return fig


def plot_angles(
    trajectory: Trajectory,
    coordinates: PaperCoordinates,
    title: str = "Joint angles and references (cf. Fig. 6)",
) -> Any:
    """q_i (solid) and the references qr_i (dashed) [rad] vs time, the paper's Fig. 6."""
    q = paper_from_joints(trajectory.joints, coordinates)
    qr = paper_from_joints(trajectory.joints_ref, coordinates)
    curves = [(q, {"lw": 1.2, "label": "q"}), (qr, {"ls": "--", "lw": 1.0, "label": "qr"})]
    return _joint_figure(trajectory, title, curves, "[rad]")


def plot_errors(
    trajectory: Trajectory,
    coordinates: PaperCoordinates,
    title: str = "Tracking errors (cf. Fig. 7)",
) -> Any:
    """q_i - qr_i [rad] vs time (the paper's Figs. 7 and 10); untracked samples are blank."""
    error = paper_rates_from_joint_rates(trajectory.joints - trajectory.joints_ref, coordinates)
    error = np.where(trajectory.tracked, error, np.nan)
    return _joint_figure(trajectory, title, [(error, {"lw": 1.0})], "error [rad]", zero_line=True)


def plot_torques(
    trajectory: Trajectory,
    coordinates: PaperCoordinates,
    title: str = "Driving torques (cf. Fig. 8)",
) -> Any:
    """tau_i [N m] vs time, in the paper's joint sense (the sign of q_i), the paper's Fig. 8."""
    torque = paper_rates_from_joint_rates(trajectory.torque, coordinates)
    torque = np.where(trajectory.tracked, torque, np.nan)
    return _joint_figure(trajectory, title, [(torque, {"lw": 0.8})], "torque [N m]")


#: The points a stick figure joins, per leg, from the toe tip up to the hip.
_LEG_POINTS = ("B", "M", "A", "K")


def plot_stick(
    trajectory: Trajectory,
    robot: Robot,
    every_s: float = 0.1,
    title: str = "Stick diagram (cf. Fig. 9)",
) -> Any:
    """The robot drawn every ``every_s`` seconds in the sagittal plane, the paper's Fig. 9.

    The axes hold three line collections, one segment list each: the left legs, the right legs
    (toe tip, metatarsal, heel, ankle, knee, hip) and the trunks (hip, top), one per sample.
    A collection per kind, not a line per sample and leg: a 5-step walk's 98 robots took
    1.0-1.1 s as 295 lines and take 0.3 s so (making the figure, at load 3).
    """
    import matplotlib.pyplot as plt
    import pinocchio as pin
    from matplotlib.collections import LineCollection

    air = robot.model("left", "air")
    legs = {side: [air.frame_id(f"{side}_{p}") for p in _LEG_POINTS] for side in ("left", "right")}
    knees = {side: air.model.getJointId(f"{side}_knee") for side in ("left", "right")}
    hip, top = air.frame_id("trunk_hip"), air.frame_id("trunk_top")
    times = np.arange(trajectory.t[0], trajectory.t[-1], every_s)
    lines: dict[str, list[np.ndarray]] = {"left": [], "right": [], "trunk": []}
    for index in np.searchsorted(trajectory.t, times):
        pin.framesForwardKinematics(air.model, air.data, trajectory.q_world[index])
        for side in ("left", "right"):
            points = [air.data.oMf[frame].translation for frame in legs[side]]
            points += [air.data.oMi[knees[side]].translation, air.data.oMf[hip].translation]
            lines[side].append(np.array(points)[:, [0, 2]])
        trunk = [air.data.oMf[hip].translation, air.data.oMf[top].translation]
        lines["trunk"].append(np.array(trunk)[:, [0, 2]])
    fig, ax = plt.subplots(figsize=(12, 4))
    styles = {"left": ("tab:orange", 0.7), "right": ("tab:blue", 0.7), "trunk": ("0.3", 0.9)}
    for kind, (color, width) in styles.items():
        ax.add_collection(LineCollection(lines[kind], colors=color, linewidths=width))
    ax.autoscale_view()
    ax.axhline(0.0, color="k", lw=1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(title)
    fig.tight_layout()
    return fig


def plot_ground_reaction(
    trajectory: Trajectory, title: str = "Ground reaction at the support foot"
) -> Any:
    """Normal force, friction ratio and the CoP's margin inside the support vs time."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(10, 6), sharex=True, gridspec_kw=_REACTION_MARGINS)
    fig.suptitle(title)
    axes[0].plot(trajectory.t, trajectory.wrench[:, 1])
    axes[0].set_ylabel("F_z [N]")
    axes[1].plot(trajectory.t, trajectory.friction_ratio)
    axes[1].set_ylabel("|F_x| / F_z")
    axes[2].plot(trajectory.t, trajectory.cop_margin * 1000.0)
    axes[2].axhline(0.0, color="r", lw=0.8)
    axes[2].set_ylabel("CoP margin [mm]")
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        _step_lines(ax, trajectory)
    return fig
