"""The exit codes of ``biped9``, for scripts: one place for the numbers, --help and the README.

=====  =======================================================================================
code   meaning
=====  =======================================================================================
0      the command ran and did what it says (``walk``: the robot walked, status "ok")
1      it ran, but the robot did not walk; what that means per command is in its --help
2      bad input (an option, a file, an output path, a full disk): one line on stderr
3      internal error, a bug: one line on stderr; ``BIPED9_DEBUG=1`` shows the traceback
130    interrupted (Ctrl-C)
141    the reader of the output went away (``biped9 info | head``)
=====  =======================================================================================
"""

from __future__ import annotations

OK = 0
#: It ran, but the outcome is not ok: the robot did not walk, or (sweep) a case raised.
NOT_OK = 1
BAD_INPUT = 2
INTERNAL_ERROR = 3
INTERRUPTED = 130
BROKEN_PIPE = 141

#: The environment variable that makes an error print its traceback.
DEBUG_VARIABLE = "BIPED9_DEBUG"


def epilog(ok: str = "done", not_ok: str | None = None) -> str:
    """The exit-code table of a command's --help.

    Args:
        ok: what exit code 0 means for the command.
        not_ok: what exit code 1 means for it (None: the command never exits with 1).
    """
    lines = ["exit codes:", f"  {OK}    {ok}"]
    if not_ok is not None:
        lines.append(f"  {NOT_OK}    {not_ok}")
    lines += [
        f"  {BAD_INPUT}    bad input (an option, a file, the output path, a full disk): one line "
        "on stderr",
        f"  {INTERNAL_ERROR}    internal error (a bug): one line on stderr; "
        f"{DEBUG_VARIABLE}=1 shows the traceback",
        f"  {INTERRUPTED}  interrupted (Ctrl-C)",
        f"  {BROKEN_PIPE}  the reader of stdout went away (biped9 info | head), quietly",
    ]
    return "\n".join(lines)
