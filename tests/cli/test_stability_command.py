"""``biped9 stability``: bad input refused in one line, a falling robot reported, the text."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_helpers import one_error_line

from biped9.cli.main import main
from biped9.cli.stability_command import format_stability
from biped9.stability.biped_analysis import BipedStability
from biped9.stability.result import StabilityResult


def test_a_warm_up_of_no_steps_is_refused_in_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["stability", "--warmup", "0"]) == 2
    one_error_line(capsys.readouterr().err, "warmup_steps must be an integer >= 1, got 0")


@pytest.mark.slow
def test_a_walk_that_fails_has_no_fixed_point_and_exits_1(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """On a ground of friction 0.01 the first push-off already needs more (strict contact stops
    the warm-up there): no section, no fixed point, exit 1, the walk's reason in the report."""
    args = ["--friction", "0.01", "--contact", "strict", "--errors", "paper", "--draw", "upper"]
    code = main(["stability", *args, "--warmup", "2", "--json"])
    captured = capsys.readouterr()
    assert code == 1, captured.err
    report = json.loads(captured.out)
    assert report["fixed_point_found"] is False and report["stable"] is False
    assert report["multipliers"] == [] and report["max_abs_multiplier"] is None
    assert report["fixed_point_residual"] is None and report["steps_to_converge"] is None
    assert "warm-up" in report["reason"] and "infeasible-contact" in report["reason"]
    assert "friction ratio" in report["reason"]
    assert report["true_robot"]["draw"] == "upper"


def test_a_newton_step_of_zero_is_refused_in_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["stability", "--newton-step", "0"]) == 2
    one_error_line(capsys.readouterr().err, "newton_step must be finite and > 0, got 0.0")


def test_the_text_gives_the_multipliers_and_the_verdict() -> None:
    result = StabilityResult(
        fixed_point_found=True,
        fixed_point=np.zeros(2),
        fixed_point_residual=3e-11,
        newton_iterations=1,
        multipliers=np.array([0.5 + 0.25j, 0.5 - 0.25j]),
        multiplier_steps=(1e-5, 1e-4),
        multiplier_agreement=2e-7,
        max_abs_multiplier=float(np.hypot(0.5, 0.25)),
        stable=True,
        steps_to_converge=4,
        map_evaluations=13,
        reason="",
    )
    text = format_stability(BipedStability(result, "left", ("left_B",), np.zeros(21), 3))
    assert "resting on left_B, dimension 2" in text
    assert "residual 3e-11 after 1 Newton steps" in text
    assert "+0.5+0.25j, +0.5-0.25j" in text and "max |multiplier| 0.559" in text
    assert "stable: yes; steps to converge from the warm-up's landing: 4" in text
    assert "steps walked: 3 warm-up + 13" in text
