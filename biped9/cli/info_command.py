"""``biped9 info [--params FILE]``: print the model (links, masses, dofs, c.o.g., foot)."""

from __future__ import annotations

import argparse
import math

import numpy as np

from biped9.cli.options import add_params_option, params_source, robot_from_args
from biped9.model.parameters import LINK_NAMES, SIDES
from biped9.model.phase_model import PHASES
from biped9.model.robot import Robot


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``info`` subcommand."""
    parser = subparsers.add_parser(
        "info",
        help="print the model: links, total mass, dofs per phase, c.o.g., foot geometry",
        description="Print the robot's links (mass, inertia, length, c.o.g. distance), its "
        "total mass, the dofs of each phase model, the standing c.o.g. and the foot geometry.",
    )
    add_params_option(parser)
    parser.set_defaults(run=run)
    return parser


def _angle_deg(a: np.ndarray, vertex: np.ndarray, b: np.ndarray) -> float:
    u, w = a - vertex, b - vertex
    return math.degrees(math.acos(float(u @ w) / float(np.linalg.norm(u) * np.linalg.norm(w))))


def describe(robot: Robot, source: str) -> str:
    """The text ``biped9 info`` prints for ``robot``."""
    params = robot.params
    lines = [
        "biped9: the nine-link planar biped of Tzafestas et al. (1997)",
        f"parameters: {source}",
        "",
        f"{'link':<12} {'mass [kg]':>10} {'inertia [kg m^2]':>17} {'length [m]':>11} "
        f"{'c.o.g. d [m]':>13}",
    ]
    for name in LINK_NAMES:
        link = params.link(name)
        lines.append(
            f"{name:<12} {link.mass:>10.4g} {link.inertia:>17.4g} {link.length:>11.4g} "
            f"{link.com:>13.4g}"
        )
    lines += ["", f"total mass: {robot.total_mass:.2f} kg", ""]
    lines.append("dofs per phase (either support):")
    for phase in PHASES:
        model = robot.model("left", phase)
        lines.append(f"  {phase:<10} {model.nv:>2}  (nq = {model.nq})")
    kick = robot.model("left", "kick")
    com = kick.center_of_mass(np.zeros(8))
    lines += [
        "",
        "standing (all joints 0, both feet flat), on the left foot, origin at its M:",
        f"  c.o.g. height {com[1]:.4f} m, x = {com[0]:+.4f} m "
        f"(the sole spans x = {robot.foot('left').A[0]:+.4f} to {robot.foot('left').B[0]:+.4f})",
        "",
        "foot geometry [m], frame at M, x forward along the sole, z up:",
    ]
    for side in SIDES:
        foot = robot.foot(side)
        lines.append(f"  {side} foot:")
        for label, point in (
            ("K (ankle)", foot.K),
            ("A (heel)", foot.A),
            ("M (metatarsal)", foot.M),
            ("B (toe tip)", foot.B),
            ("heel c.o.g.", foot.heel_com),
            ("toe c.o.g.", foot.toe_com),
        ):
            lines.append(f"    {label:<15} x = {point[0]:+.4f}  z = {point[1]:+.4f}")
        lines.append(
            f"    sole length |AB| = {foot.length:.4f}, ankle height = {foot.ankle_height:.4f}, "
            f"|KA| = {np.linalg.norm(foot.K - foot.A):.4f}, |AM| = {-foot.A[0]:.4f}, "
            f"|KM| = {np.linalg.norm(foot.K):.4f}"
        )
        lines.append(
            f"    heel triangle angles: A {_angle_deg(foot.K, foot.A, foot.M):.1f} deg, "
            f"M {_angle_deg(foot.K, foot.M, foot.A):.1f} deg, "
            f"K {_angle_deg(foot.A, foot.K, foot.M):.1f} deg"
        )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Print `describe` of the robot of ``--params``."""
    print(describe(robot_from_args(args), params_source(args)))
    return 0
