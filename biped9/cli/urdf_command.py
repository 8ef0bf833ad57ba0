"""``biped9 urdf [--params FILE] [--out DIR]``: write the two URDFs (rooted at each foot)."""

from __future__ import annotations

import argparse

from biped9.cli.options import add_out_dir_option, add_params_option, robot_from_args
from biped9.errors import Biped9Error
from biped9.model.urdf import write_urdfs


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``urdf`` subcommand."""
    parser = subparsers.add_parser(
        "urdf",
        help="write the URDFs rooted at the left and at the right foot",
        description="Generate the robot's two URDFs (one rooted at each support foot's toe) "
        "from a parameter file and write them into a directory.",
    )
    add_params_option(parser)
    add_out_dir_option(parser, "urdf")
    parser.set_defaults(run=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Write the URDFs and print their paths, one a line."""
    robot = robot_from_args(args)
    try:
        paths = write_urdfs(robot.params, args.out)
    except OSError as error:
        raise Biped9Error(f"cannot write the URDFs into {str(args.out)!r}: {error}") from None
    for path in paths:
        print(path)
    return 0
