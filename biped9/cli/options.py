"""Options shared by several subcommands (``--params FILE``, ``--out DIR``)."""

from __future__ import annotations

import argparse
from pathlib import Path

from biped9.model.robot import Robot


def add_params_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--params FILE``: a TOML parameter file (default: the paper's Table I)."""
    parser.add_argument(
        "--params",
        metavar="FILE",
        type=Path,
        default=None,
        help="TOML parameter file laid out like biped9/data/table1.toml "
        "(default: the paper's Table I)",
    )


def add_out_dir_option(parser: argparse.ArgumentParser, default: str) -> None:
    """Add ``--out DIR``: the directory a command writes its files into (default: ``default``)."""
    parser.add_argument(
        "--out",
        metavar="DIR",
        type=Path,
        default=Path(default),
        help=f"directory to write into, created if missing (default: ./{default})",
    )


def robot_from_args(args: argparse.Namespace) -> Robot:
    """The robot of ``--params`` (the nominal one without it).

    Raises:
        ParameterError: for an unreadable or invalid file.
    """
    return Robot() if args.params is None else Robot.from_file(args.params)


def params_source(args: argparse.Namespace) -> str:
    """Where the parameters came from, for the output."""
    return "Table I (nominal)" if args.params is None else str(args.params)
