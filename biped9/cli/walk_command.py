"""``biped9 walk``: walk the robot under closed-loop control and print the per-step table.

Everything that can be refused is refused before the walk: the options, the true robot, the
output directory (``--out``), a browser and meshcat for ``--animate``. The outputs are then
written whole or not at all (`biped9.outputs.write_files`). A progress bar of the simulated
time goes to stderr (not with ``--json`` or ``--no-progress``); stdout has the results only.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from tqdm import tqdm

from biped9.cli import exit_codes
from biped9.cli.options import add_params_option, robot_from_args
from biped9.cli.walk_options import (
    add_common_walk_options,
    add_contact_options,
    add_controller_options,
    add_floor_options,
    add_plant_options,
    controller_settings,
    true_robot,
)
from biped9.model.parameters import RobotParameters, parameters_toml
from biped9.outputs import Writer, check_output_dir, png_writer, write_files
from biped9.sim.config import WalkConfig
from biped9.sim.plants import require_plant, walk_on
from biped9.sim.simulator import WalkResult
from biped9.sim.table import format_table


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``walk`` subcommand."""
    parser = subparsers.add_parser(
        "walk",
        help="walk the robot under closed-loop control and print the per-step table",
        description="Walk the robot (default: 5 steps of the nominal robot under the paper's "
        "sliding-mode controller) and print mean/max tracking error, torques, chattering and "
        "contact margins per step, and the run's status.",
        epilog=exit_codes.epilog(
            "the robot walked every step (status ok)",
            "it ran, but the robot did not walk: fell, scuffed, diverged or needed a ground "
            "reaction the ground cannot give (the status line says why and when)",
        ),
    )
    parser.add_argument("--steps", type=int, default=5, help="steps to walk (default 5)")
    add_common_walk_options(parser)
    add_floor_options(parser)
    add_controller_options(parser)
    add_plant_options(parser)
    add_params_option(parser)
    add_contact_options(parser)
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
    parser.add_argument(
        "--no-progress", action="store_true", help="no progress bar (stderr; none with --json)"
    )
    parser.set_defaults(run=run)
    return parser


def config_from_args(args: argparse.Namespace, record: bool) -> tuple[WalkConfig, dict[str, Any]]:
    """The `WalkConfig` of the parsed options, and the record of how its plant was drawn.

    Raises:
        ParameterError, UnknownNameError: for a bad option, naming it.
    """
    nominal = robot_from_args(args).params
    true_params, drawn = true_robot(args, nominal)
    config = WalkConfig(
        steps=args.steps,
        controller=args.controller,
        settings=controller_settings(args),
        true_params=true_params,
        nominal_params=nominal,
        dt_control=args.dt_control,
        impact=args.impact,
        contact=args.contact,
        friction=args.friction,
        kick_trigger=args.kick_trigger,
        record=record,
    )
    return config, drawn


def output_writers(result: WalkResult, robot_params: RobotParameters) -> dict[str, Writer]:
    """What ``--out`` writes: metrics.json, and with a trajectory the figures and true_params."""
    from biped9.model.robot import Robot
    from biped9.plots.walk import (
        plot_angles,
        plot_errors,
        plot_ground_reaction,
        plot_stick,
        plot_torques,
    )

    text = json.dumps(result.metrics.to_dict(), indent=2)
    writers: dict[str, Writer] = {"metrics.json": lambda path: path.write_text(text)}
    trajectory = result.trajectory
    if trajectory is None:
        return writers
    coords = robot_params.paper_coordinates
    toml = parameters_toml(robot_params)
    plots: dict[str, Callable[[], Any]] = {
        "angles.png": lambda: plot_angles(trajectory, coords),
        "errors.png": lambda: plot_errors(trajectory, coords),
        "torques.png": lambda: plot_torques(trajectory, coords),
        "stick.png": lambda: plot_stick(trajectory, Robot(robot_params)),
        "ground_reaction.png": lambda: plot_ground_reaction(trajectory),
    }
    return {
        **writers,
        "trajectory.npz": trajectory.save,
        "true_params.toml": lambda path: path.write_text(toml),
        **{name: png_writer(plot) for name, plot in plots.items()},
    }


def save_outputs(result: WalkResult, out: Path, robot_params: RobotParameters) -> list[Path]:
    """trajectory.npz, metrics.json, true_params.toml and the figures of a walk into ``out``.

    Raises:
        OutputError: if a file cannot be written; ``out`` is then as it was.
    """
    return write_files(out, output_writers(result, robot_params))


def expected_sim_time(config: WalkConfig) -> float:
    """About the simulated time of a walk that completes its steps [s], for the progress bar.

    Every step counted at the pattern's step duration: the synthesized first step, from
    upright, lands later than the pattern's first-step time (measured 2.06 s against 1.3 s)
    and the later ones a little earlier (1.9 s against 2.0 s), so this is within a few % of a
    walk's own.
    """
    return config.steps * config.pattern.step_duration


@contextlib.contextmanager
def progress_bar(total_s: float, show: bool) -> Iterator[Callable[[float], None] | None]:
    """A bar of the simulated time on stderr; yields `walk`'s progress callback (None: no bar)."""
    if not show:
        yield None
        return
    bar = tqdm(
        total=total_s,
        desc="walk",
        file=sys.stderr,
        dynamic_ncols=True,
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} s simulated "
        "[{elapsed}<{remaining}]",
    )

    def advance(t: float) -> None:
        if t > bar.total:  # the steps took longer than the pattern's durations
            bar.total = t
        bar.update(t - bar.n)

    try:
        yield advance
    finally:
        bar.close()


def check_before_walking(args: argparse.Namespace) -> None:
    """Refuse what would fail in or after the walk: its --out, --animate, --plant and --stance.

    An unwritable output directory, no browser for --animate, a plant that cannot run here, or
    a stance that does not apply to the plant.

    Raises:
        OutputError: for an output directory that cannot be written.
        ParameterError: for --stance on the ideal plant.
        BrowserNotFoundError, MissingDependencyError: for --animate without a browser or
            meshcat, or --plant mujoco without mujoco.
    """
    if args.out is not None:
        check_output_dir(args.out)
    require_plant(args.plant, args.stance)
    if args.animate:
        from biped9.cli.animate_command import check_can_show

        check_can_show(open_browser=True)


def run(args: argparse.Namespace) -> int:
    """Walk, print the table (or JSON), save and animate as asked; 0 if the run is ok, else 1.

    The metrics printed by --json and saved in metrics.json carry, in ``extra["true_robot"]``,
    how the plant was drawn (`biped9.cli.walk_options.true_robot`).
    """
    config, drawn = config_from_args(args, record=args.out is not None or args.animate)
    assert config.true_params is not None  # config_from_args always sets the plant
    check_before_walking(args)
    show = not (args.json or args.no_progress)
    with progress_bar(expected_sim_time(config), show) as progress:
        result = walk_on(args.plant, config, progress, stance=args.stance)
    metrics = dataclasses.replace(
        result.metrics, extra={**result.metrics.extra, "true_robot": drawn}
    )
    result = dataclasses.replace(result, metrics=metrics)
    if args.json:
        print(json.dumps(result.metrics.to_dict()))
    else:
        print(format_table(result.metrics))
    if args.out is not None:
        paths = save_outputs(result, args.out, config.true_params)
        if not args.json:
            print(f"wrote {', '.join(str(p) for p in paths)}", file=sys.stderr)
    if args.animate and result.trajectory is not None:
        from biped9.cli.animate_command import show as show_walk

        show_walk(result.trajectory, config.true_params)
    return exit_codes.OK if result.metrics.status == "ok" else exit_codes.NOT_OK
