"""``biped9 info``."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_helpers import run_cli

from biped9.cli.main import main
from biped9.model import (
    PAPER_ERRORS,
    UncertaintyModel,
    draw_parameters,
    nominal_parameters,
    save_parameters,
)


def test_info_prints_the_model(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "parameters: Table I (nominal)" in out
    for link in ("left_toe", "left_heel", "left_shin", "left_thigh", "trunk", "right_toe"):
        assert link in out
    assert "total mass: 75.76 kg" in out
    assert "foot_flat   7" in out and "kick        8" in out and "air        11" in out
    assert "c.o.g. height 1.0049 m" in out
    for text in (
        "K (ankle)       x = -0.0322  z = +0.0383",
        "A (heel)        x = -0.0986",
        "B (toe tip)     x = +0.1077",
        "sole length |AB| = 0.2063, ankle height = 0.0383",
        "heel triangle angles: A 30.0 deg, M 50.0 deg, K 100.1 deg",
    ):
        assert text in out


def test_info_with_a_parameter_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    true = draw_parameters(nominal_parameters(), UncertaintyModel(PAPER_ERRORS), seed=2)
    path = save_parameters(true, tmp_path / "true.toml")
    assert main(["info", "--params", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"parameters: {path}" in out
    assert f"total mass: {true.total_mass:.2f} kg" in out


@pytest.mark.slow
def test_info_in_a_subprocess() -> None:
    result = run_cli("info")
    assert result.returncode == 0, result.stderr
    assert "total mass: 75.76 kg" in result.stdout
    assert result.stderr == ""
