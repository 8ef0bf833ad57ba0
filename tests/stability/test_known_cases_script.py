"""scripts/stability_known_cases.py (the figures of docs/stability.md) runs and finds them."""

from __future__ import annotations

import re
import runpy
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "stability_known_cases.py"


@pytest.mark.slow
def test_the_known_cases_script_prints_the_exact_answers(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert runpy.run_path(str(SCRIPT), run_name="not_main")["main"]([]) == 0
    out = capsys.readouterr().out
    assert "WRONG" not in out
    for case in ("real", "complex-pair", "one-outside"):
        assert re.search(rf"^{case} ", out, re.MULTILINE)
    basin = re.search(r"slower by (\S+) rad/s \(exact omega\* - stall = (\S+)\)", out)
    assert basin is not None and abs(float(basin[1]) - float(basin[2])) <= 2e-6
    error = re.search(r"multiplier error (\S+) \(steps", out)
    assert error is not None and abs(float(error[1])) <= 1e-8
