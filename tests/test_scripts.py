"""The scripts run (quickly): the model figures and the model benchmark."""

from __future__ import annotations

import runpy
from pathlib import Path

import pytest

SCRIPTS = Path(__file__).resolve().parents[1] / "scripts"


def load(name: str) -> dict:
    return runpy.run_path(str(SCRIPTS / name), run_name="not_main")


@pytest.mark.slow
def test_make_model_figures(tmp_path: Path) -> None:
    assert load("make_model_figures.py")["main"](["--out", str(tmp_path)]) == 0
    assert (tmp_path / "foot_geometry.png").stat().st_size > 10_000


def test_bench_model_runs(capsys: pytest.CaptureFixture[str]) -> None:
    assert load("bench_model.py")["main"](["--number", "5", "--repeat", "1"]) == 0
    out = capsys.readouterr().out
    for term in ("D  crba", "C  coriolis", "G  gravity", "ABA", "J  right_A", "J  right_B"):
        assert term in out
