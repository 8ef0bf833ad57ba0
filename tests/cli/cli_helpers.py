"""Helpers of the command tests."""

from __future__ import annotations


def one_error_line(err: str, *fragments: str, kind: str = "error") -> str:
    """The single line of ``err``, checked to be a ``biped9: <kind>:`` line with ``fragments``."""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"biped9: {kind}: "), lines[0]
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    assert "Traceback" not in err
    return lines[0]
