"""Figures of a walk: the paper's joints and units, the stick figure, the ground reaction."""

from __future__ import annotations

import sys
from dataclasses import replace

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin
import pytest
from walk_fakes import fake_trajectory

from biped9.model import Robot, paper_from_joints
from biped9.model.coordinates import paper_rates_from_joint_rates
from biped9.plots.walk import (
    PAPER_JOINT_NAMES,
    plot_angles,
    plot_errors,
    plot_ground_reaction,
    plot_stick,
    plot_torques,
)
from biped9.sim.trajectory import Trajectory

N = 60


@pytest.fixture
def trajectory() -> Trajectory:
    """Two steps of 30 ticks with distinct values in every joint; the knee untracked once."""
    rng = np.random.default_rng(1)
    base = fake_trajectory(N)
    tracked = np.ones((N, 8), dtype=bool)
    tracked[:30, 0] = False  # foot flat: the support metatarsal is locked
    return replace(
        base,
        t=np.arange(N) * 0.01,
        step=np.repeat([0, 1], N // 2),
        joints=rng.normal(0, 0.3, (N, 8)),
        joints_ref=rng.normal(0, 0.3, (N, 8)),
        torque=rng.normal(0, 50, (N, 8)),
        tracked=tracked,
        wrench=np.column_stack([rng.normal(0, 5, N), 700 + rng.normal(0, 10, N), np.zeros(N)]),
        friction_ratio=rng.uniform(0, 0.3, N),
        cop_margin=rng.uniform(0, 0.05, N),
    )


def _curves(ax: object) -> list[np.ndarray]:
    """The y data of a panel's curves (not its step or zero lines, which have two points)."""
    lines = ax.lines  # type: ignore[attr-defined]
    return [
        np.asarray(line.get_ydata(), dtype=float) for line in lines if len(line.get_ydata()) > 2
    ]


def _joint_panels(fig: object) -> list[object]:
    """The 8 panels in joint order q1..q8, found by their labels."""
    axes = fig.axes  # type: ignore[attr-defined]
    by_name = {ax.get_ylabel().split("\n")[0]: ax for ax in axes}
    return [by_name[name] for name in PAPER_JOINT_NAMES]


def test_angles_are_the_paper_s_q_and_qr(trajectory: Trajectory, robot: Robot) -> None:
    coords = robot.params.paper_coordinates
    fig = plot_angles(trajectory, coords)
    q = paper_from_joints(trajectory.joints, coords)
    qr = paper_from_joints(trajectory.joints_ref, coords)
    panels = _joint_panels(fig)
    assert len(fig.axes) == 8
    for i, panel in enumerate(panels):
        measured, reference = _curves(panel)
        np.testing.assert_allclose(measured, q[:, i])
        np.testing.assert_allclose(reference, qr[:, i])
    # q1..q4 down the left column, q5..q8 down the right
    assert [ax.get_position().x0 < 0.5 for ax in panels] == [True] * 4 + [False] * 4
    # the step boundary is marked where step 2 starts
    assert any(np.allclose(line.get_xdata(), trajectory.t[30]) for line in panels[0].lines)
    plt.close(fig)


def test_errors_and_torques_in_the_paper_s_sense(trajectory: Trajectory, robot: Robot) -> None:
    coords = robot.params.paper_coordinates
    error = paper_rates_from_joint_rates(trajectory.joints - trajectory.joints_ref, coords)
    torque = paper_rates_from_joint_rates(trajectory.torque, coords)
    for plot, expected in ((plot_errors, error), (plot_torques, torque)):
        fig = plot(trajectory, coords)
        curves = [_curves(panel)[0] for panel in _joint_panels(fig)]
        for i, curve in enumerate(curves):
            shown = np.where(trajectory.tracked[:, i], expected[:, i], np.nan)
            np.testing.assert_allclose(curve, shown)  # untracked ticks are blank (nan)
        assert np.isnan(curves[0][:30]).all() and np.isfinite(curves[0][30:]).all()
        plt.close(fig)


def test_the_stick_figure_draws_the_robot_every_every_s(robot: Robot) -> None:
    trajectory = replace(fake_trajectory(N), t=np.arange(N) * 0.01)  # standing, all joints 0
    fig = plot_stick(trajectory, robot, every_s=0.1)
    ax = fig.axes[0]
    samples = len(np.arange(trajectory.t[0], trajectory.t[-1], 0.1))
    left, right, trunks = ax.collections
    # per sample two legs of six points (toe tip to hip) and a trunk of two
    assert [len(c.get_segments()) for c in ax.collections] == [samples] * 3
    assert {len(leg) for leg in (*left.get_segments(), *right.get_segments())} == {6}
    assert len(ax.lines) == 1  # the ground
    air = robot.model("left", "air")
    pin.framesForwardKinematics(air.model, air.data, trajectory.q_world[0])
    top = air.data.oMf[air.frame_id("trunk_top")].translation
    heel = air.data.oMf[air.frame_id("right_A")].translation
    np.testing.assert_allclose(trunks.get_segments()[0][1], top[[0, 2]])  # the top, standing
    np.testing.assert_allclose(right.get_segments()[0][2], heel[[0, 2]])  # B, M, then the heel
    x_min, x_max = ax.get_xlim()
    assert x_min <= heel[0] <= x_max and ax.get_ylim()[1] >= top[2]  # the robot is in view
    assert ax.get_aspect() == 1.0
    plt.close(fig)


def test_the_ground_reaction_panels(trajectory: Trajectory) -> None:
    fig = plot_ground_reaction(trajectory)
    normal, friction, margin = (_curves(ax)[0] for ax in fig.axes)
    np.testing.assert_allclose(normal, trajectory.wrench[:, 1])
    np.testing.assert_allclose(friction, trajectory.friction_ratio)
    np.testing.assert_allclose(margin, trajectory.cop_margin * 1000.0)  # mm
    plt.close(fig)


def test_the_plots_leave_the_backend_alone(
    trajectory: Trajectory, robot: Robot, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A script with its own backend and no IPython keeps it (it was switched to Agg)."""
    before = matplotlib.get_backend()
    monkeypatch.setitem(sys.modules, "IPython", None)  # import IPython fails
    matplotlib.use("pdf")
    try:
        plt.close(plot_angles(trajectory, robot.params.paper_coordinates))
        plt.close(plot_ground_reaction(trajectory))
        assert matplotlib.get_backend() == "pdf"
    finally:
        matplotlib.use(before)
