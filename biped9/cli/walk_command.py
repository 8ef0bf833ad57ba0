"""``biped9 walk``: walk the robot under closed-loop control and print the per-step table."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from biped9.cli.options import add_params_option, robot_from_args
from biped9.cli.walk_options import (
    add_common_walk_options,
    add_controller_options,
    add_plant_options,
    controller_settings,
    true_parameters,
)
from biped9.model.parameters import RobotParameters, save_parameters
from biped9.sim.config import CONTACT_MODES, KICK_TRIGGERS, WalkConfig
from biped9.sim.simulator import WalkResult, walk
from biped9.sim.table import format_table


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``walk`` subcommand."""
    parser = subparsers.add_parser(
        "walk",
        help="walk the robot under closed-loop control and print the per-step table",
        description="Walk the robot (default: 5 steps of the nominal robot under the paper's "
        "sliding-mode controller) and print mean/max tracking error, torques, chattering and "
        "contact margins per step, and the run's status.",
    )
    parser.add_argument("--steps", type=int, default=5, help="steps to walk (default 5)")
    add_common_walk_options(parser)
    add_controller_options(parser)
    add_plant_options(parser)
    add_params_option(parser)
    parser.add_argument(
        "--impact",
        choices=("paper", "flat"),
        default="paper",
        help="impact map: paper (toe, then heel; eqs. 4, 6) or flat",
    )
    parser.add_argument(
        "--contact",
        choices=CONTACT_MODES,
        default="report",
        help="infeasible ground reaction: report it and go on, or stop (strict)",
    )
    parser.add_argument(
        "--friction", type=float, default=0.8, help="ground friction coefficient (default 0.8)"
    )
    parser.add_argument(
        "--kick-trigger",
        choices=KICK_TRIGGERS,
        default="reference",
        help="when the support heel rises (default: the reference's kick time)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="save the trajectory (trajectory.npz), metrics.json and the plots here",
    )
    parser.add_argument("--json", action="store_true", help="print the metrics as one JSON object")
    parser.add_argument(
        "--animate", action="store_true", help="show the walk in meshcat afterwards"
    )
    parser.set_defaults(run=run)
    return parser


def config_from_args(args: argparse.Namespace, record: bool) -> WalkConfig:
    """The `WalkConfig` of the parsed options."""
    nominal = robot_from_args(args).params
    return WalkConfig(
        steps=args.steps,
        controller=args.controller,
        settings=controller_settings(args),
        true_params=true_parameters(args, nominal),
        nominal_params=nominal,
        dt_control=args.dt_control,
        impact=args.impact,
        contact=args.contact,
        friction=args.friction,
        kick_trigger=args.kick_trigger,
        record=record,
    )


def save_outputs(result: WalkResult, out: Path, robot_params: RobotParameters) -> list[Path]:
    """trajectory.npz, metrics.json and the figures of a walk into ``out``."""
    from biped9.model.robot import Robot
    from biped9.plots.walk import (
        plot_angles,
        plot_errors,
        plot_ground_reaction,
        plot_stick,
        plot_torques,
    )

    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "metrics.json"]
    paths[0].write_text(json.dumps(result.metrics.to_dict(), indent=2))
    if result.trajectory is None:
        return paths
    paths.append(result.trajectory.save(out / "trajectory.npz"))
    paths.append(save_parameters(robot_params, out / "true_params.toml"))
    coords = robot_params.paper_coordinates
    figures = {
        "angles.png": plot_angles(result.trajectory, coords),
        "errors.png": plot_errors(result.trajectory, coords),
        "torques.png": plot_torques(result.trajectory, coords),
        "stick.png": plot_stick(result.trajectory, Robot(robot_params)),
        "ground_reaction.png": plot_ground_reaction(result.trajectory),
    }
    import matplotlib.pyplot as plt

    for name, fig in figures.items():
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        paths.append(out / name)
    return paths


def run(args: argparse.Namespace) -> int:
    """Walk, print the table (or JSON), save and animate as asked; 0 if the run is ok, else 1."""
    config = config_from_args(args, record=args.out is not None or args.animate)
    assert config.true_params is not None  # config_from_args always sets the plant
    result = walk(config)
    if args.json:
        print(json.dumps(result.metrics.to_dict()))
    else:
        print(format_table(result.metrics))
    if args.out is not None:
        paths = save_outputs(result, args.out, config.true_params)
        if not args.json:
            print(f"wrote {', '.join(str(p) for p in paths)}")
    if args.animate and result.trajectory is not None:
        from biped9.cli.animate_command import show

        show(result.trajectory, config.true_params)
    return 0 if result.metrics.status == "ok" else 1
