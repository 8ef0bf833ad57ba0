"""``biped9 mjcf [--params FILE] [true-robot options] [--out DIR]``: write DIR/biped9.xml."""

from __future__ import annotations

import argparse

from biped9.cli.options import add_out_dir_option, add_params_option, robot_from_args
from biped9.cli.walk_options import add_plant_options, true_robot
from biped9.errors import Biped9Error
from biped9.mujoco.mjcf import MJCF_FILENAME, write_mjcf


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``mjcf`` subcommand."""
    parser = subparsers.add_parser(
        "mjcf",
        help=f"write the robot as MuJoCo's MJCF ({MJCF_FILENAME})",
        description="Generate the robot's MJCF for MuJoCo (planar floating root at the left "
        "toe, contact spheres on the soles, a ground plane, a motor per joint) from a "
        "parameter file, or from the true robot of walk's options, and write it into a "
        "directory.",
    )
    add_params_option(parser)
    add_plant_options(parser)
    add_out_dir_option(parser, "mjcf")
    parser.set_defaults(run=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Write the MJCF of the robot the options give and print its path."""
    params, _ = true_robot(args, robot_from_args(args).params)
    try:
        path = write_mjcf(params, args.out)
    except OSError as error:
        raise Biped9Error(f"cannot write the MJCF into {str(args.out)!r}: {error}") from None
    print(path)
    return 0
