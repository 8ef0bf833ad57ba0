"""The ``biped9`` command line: ``biped9 <command> [options]``.

Each subcommand lives in its own module with ``add_parser(subparsers)`` and ``run(args) -> int``;
to add one (walk, reproduce, sweep, animate, ...), write the module and add it to `COMMANDS`.
A library error (`Biped9Error`) becomes one line on stderr, ``biped9: error: ...``, and exit
code 2; any other exception is a bug: one line, ``biped9: internal error: ...``, exit code 3,
and its traceback with ``BIPED9_DEBUG=1`` (the codes: `biped9.cli.exit_codes`).
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys
import textwrap
import traceback
from collections.abc import Sequence
from types import ModuleType

from biped9 import __version__
from biped9.cli import exit_codes
from biped9.errors import Biped9Error

#: The subcommands and their modules, in the order ``biped9 --help`` lists them. A module is
#: imported only when its command runs or the help lists it: ``biped9 walk`` does not pay for
#: the imports of animate (yourdfpy, trimesh) or sweep (pandas), about 1.4 s.
COMMANDS: dict[str, str] = {
    "info": "biped9.cli.info_command",
    "urdf": "biped9.cli.urdf_command",
    "mjcf": "biped9.cli.mjcf_command",
    "walk": "biped9.cli.walk_command",
    "reproduce": "biped9.cli.reproduce_command",
    "sweep": "biped9.cli.sweep_command",
    "stability": "biped9.cli.stability_command",
    "animate": "biped9.cli.animate_command",
}


def command_module(name: str) -> ModuleType:
    """The module of the subcommand ``name`` (a key of `COMMANDS`)."""
    return importlib.import_module(COMMANDS[name])


class HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter, wrapping each line of a description or epilog on its own.

    A description is a paragraph (one line in the source); an indented line is a row of a table
    (the exit codes: "  2    bad input ..."), wrapped under its text, not under its key.
    """

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        lines = []
        for line in text.splitlines():
            row = re.match(r"(\s+\S+\s+)(.*)", line)
            if row is not None:
                key, rest = row.groups()
                lines.append(
                    textwrap.fill(
                        rest,
                        width,
                        initial_indent=indent + key,
                        subsequent_indent=indent + " " * len(key),
                    )
                )
            elif line:
                lines.append(
                    textwrap.fill(line, width, initial_indent=indent, subsequent_indent=indent)
                )
            else:
                lines.append("")
        return "\n".join(lines)


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser with the subcommand ``command`` registered (None: all of `COMMANDS`)."""
    parser = argparse.ArgumentParser(
        prog="biped9",
        description="The nine-link planar biped of Tzafestas et al. (1997).",
        epilog=exit_codes.epilog(
            "the command ran and did what it says (walk: the robot walked, status ok)",
            "it ran, but the robot did not walk (each command's --help says what that means)",
        ),
        formatter_class=HelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"biped9 {__version__}")
    subparsers = parser.add_subparsers(title="commands", dest="command", metavar="COMMAND")
    subparsers.required = True
    for name in [command] if command is not None else COMMANDS:
        command_module(name).add_parser(subparsers).formatter_class = HelpFormatter
    return parser


def _one_line(error: BaseException) -> str:
    text = " ".join(str(error).split())
    return f"{type(error).__name__}: {text}" if text else type(error).__name__


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``biped9`` with ``argv`` (default: the process's arguments) and return the exit code.

    Args:
        argv: the arguments after the program name, e.g. ``["urdf", "--out", "urdf"]``.

    Returns:
        the exit code of `biped9.cli.exit_codes`: 0 done, 1 the robot did not walk, 2 bad input
        (reported on stderr), 3 internal error, 130 Ctrl-C, 141 stdout closed.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    # the command named first is the only one parsed; anything else (--help, --version, a
    # misspelt command) gets the whole parser, which lists every command
    args = build_parser(argv[0] if argv and argv[0] in COMMANDS else None).parse_args(argv)
    debug = bool(os.environ.get(exit_codes.DEBUG_VARIABLE))
    # the command line saves figures and shows none: no GUI backend (a user's own choice stays)
    os.environ.setdefault("MPLBACKEND", "Agg")
    try:
        code = int(args.run(args))
        sys.stdout.flush()  # a closed pipe shows here, not in the interpreter's last flush
        return code
    except Biped9Error as error:
        if debug:
            traceback.print_exc()
        print(f"biped9: error: {error}", file=sys.stderr)
        return exit_codes.BAD_INPUT
    except KeyboardInterrupt:
        print("biped9: interrupted", file=sys.stderr)
        return exit_codes.INTERRUPTED
    except BrokenPipeError:
        # the reader of stdout is gone (biped9 info | head): stop quietly, as Unix tools do;
        # stdout goes to /dev/null so that the interpreter's last flush does not fail again
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return exit_codes.BROKEN_PIPE
    except Exception as error:  # a bug: one line, the traceback on request
        if debug:
            traceback.print_exc()
        print(
            f"biped9: internal error: {_one_line(error)} (a bug in biped9; run again with "
            f"{exit_codes.DEBUG_VARIABLE}=1 for the traceback)",
            file=sys.stderr,
        )
        return exit_codes.INTERNAL_ERROR


if __name__ == "__main__":
    sys.exit(main())
