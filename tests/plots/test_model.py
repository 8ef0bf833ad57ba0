"""Figures of the model."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from biped9.errors import UnknownNameError
from biped9.model import Robot
from biped9.plots import plot_foot, plot_pose


def test_plot_foot_draws_the_points(robot: Robot) -> None:
    ax = plot_foot(robot)
    labels = {t.get_text() for t in ax.texts}
    assert {"K", "A", "M", "B"} <= labels
    assert any(label.startswith("α = 30") for label in labels)
    assert any(label.startswith("δ = 50") for label in labels)
    plt.close(ax.figure)


def test_plot_foot_into_given_axes(robot: Robot) -> None:
    fig, ax = plt.subplots()
    assert plot_foot(robot, ax, side="right") is ax
    with pytest.raises(UnknownNameError, match="unknown side 'up'"):
        plot_foot(robot, ax, side="up")
    plt.close(fig)


def test_plot_pose(robot: Robot) -> None:
    ax = plot_pose(robot, np.zeros(8), support="right")
    top = max(np.max(line.get_ydata()) for line in ax.lines if len(line.get_ydata()))
    assert top == pytest.approx(1.79828, abs=1e-4)  # the trunk's top at standing
    plt.close(ax.figure)
