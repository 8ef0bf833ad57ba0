"""scripts/mjcf_agreement.py: the docs' figure for the MJCF against Pinocchio."""

from __future__ import annotations

import runpy
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "mjcf_agreement.py"


def test_prints_and_returns_the_largest_differences(capsys: pytest.CaptureFixture[str]) -> None:
    found = runpy.run_path(str(SCRIPT), run_name="not_main")["main"](
        ["--robots", "2", "--states", "3"]
    )
    assert set(found) == {"nominal", "perturbed"}
    for d_M, d_bias, M, bias in found.values():
        assert d_M < 1e-8 and d_bias < 1e-8
        assert M >= 75.76 * 0.55 and bias > 10.0  # M[0, 0] is the total mass
    out = capsys.readouterr().out
    assert out.startswith("nominal (1 robot x 3 states): max |dM| = ")
    assert "perturbed (2 robots x 3 states)" in out
