"""Helpers of the command tests."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """``python -m biped9.cli.main ARGS`` in a fresh process (text output, not checked)."""
    return subprocess.run(
        [sys.executable, "-m", "biped9.cli.main", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=120,
        check=False,
    )


def one_error_line(err: str, *fragments: str, kind: str = "error") -> str:
    """The single line of ``err``, checked to be a ``biped9: <kind>:`` line with ``fragments``."""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"biped9: {kind}: "), lines[0]
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    assert "Traceback" not in err
    return lines[0]
