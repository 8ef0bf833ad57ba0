"""Draw the model's figures for docs/model.md from the model itself.

Usage: ``python scripts/make_model_figures.py [--out docs/figures]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

from biped9.model import Robot, joints_from_paper
from biped9.plots.model import plot_foot, plot_pose

DEFAULT_OUT = Path(__file__).resolve().parent.parent / "docs" / "figures"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output directory")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    robot = Robot()

    fig, ax = plt.subplots(figsize=(8.0, 4.2))
    plot_foot(robot, ax)
    fig.tight_layout()
    path = args.out / "foot_geometry.png"
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(path)

    fig, axes = plt.subplots(1, 2, figsize=(8.0, 6.0), sharey=True)
    plot_pose(robot, np.zeros(8), ax=axes[0])
    axes[0].set_title("standing: j = 0\nq = (1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92)", fontsize=9)
    q = np.array([1.92, 1.57, 0.0, 0.0, 0.471, 0.471, 1.57, 1.92])
    plot_pose(robot, joints_from_paper(q, robot.params.paper_coordinates), ax=axes[1])
    axes[1].set_title(
        "swing leg at 27°/27° (support: left)\nq = (1.92, 1.57, 0, 0, 0.471, 0.471, 1.57, 1.92)",
        fontsize=9,
    )
    fig.tight_layout()
    path = args.out / "joint_conventions.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
