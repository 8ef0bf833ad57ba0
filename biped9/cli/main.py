"""The ``biped9`` command line: ``biped9 <command> [options]``.

Each subcommand lives in its own module with ``add_parser(subparsers)`` and ``run(args) -> int``;
to add one (walk, reproduce, sweep, animate, ...), write the module and add it to `COMMANDS`.
A library error (`Biped9Error`) becomes one line on stderr, ``biped9: error: ...``, and exit
code 2, without a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from types import ModuleType

from biped9 import __version__
from biped9.cli import (
    animate_command,
    info_command,
    mjcf_command,
    reproduce_command,
    sweep_command,
    urdf_command,
    walk_command,
)
from biped9.errors import Biped9Error

#: The subcommand modules, in the order ``biped9 --help`` lists them.
COMMANDS: list[ModuleType] = [
    info_command,
    urdf_command,
    mjcf_command,
    walk_command,
    reproduce_command,
    sweep_command,
    animate_command,
]

#: Exit code of a run that failed on a library error (argparse's usage errors use 2 as well).
EXIT_ERROR = 2


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand of `COMMANDS` registered."""
    parser = argparse.ArgumentParser(
        prog="biped9",
        description="The nine-link planar biped of Tzafestas et al. (1997).",
    )
    parser.add_argument("--version", action="version", version=f"biped9 {__version__}")
    subparsers = parser.add_subparsers(title="commands", dest="command", metavar="COMMAND")
    subparsers.required = True
    for command in COMMANDS:
        command.add_parser(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``biped9`` with ``argv`` (default: the process's arguments) and return the exit code.

    Args:
        argv: the arguments after the program name, e.g. ``["urdf", "--out", "urdf"]``.

    Returns:
        0 on success, 2 on a library error (reported on stderr), 130 on Ctrl-C.
    """
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except Biped9Error as error:
        print(f"biped9: error: {error}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("biped9: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
