"""``biped9 urdf``."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_helpers import run_cli

from biped9.cli.main import main
from biped9.model import (
    Robot,
    load_parameters,
    nominal_parameters,
    save_parameters,
    scale_parameters,
)


def test_writes_both_urdfs_and_prints_the_paths(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "deep" / "out"
    assert main(["urdf", "--out", str(out_dir)]) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [
        str(out_dir / "biped9_left_support.urdf"),
        str(out_dir / "biped9_right_support.urdf"),
    ]
    robot = Robot()
    assert Path(printed[0]).read_text() == robot.urdf("left")
    assert Path(printed[1]).read_text() == robot.urdf("right")


@pytest.mark.slow
def test_default_out_dir_is_urdf(tmp_path: Path) -> None:
    result = run_cli("urdf", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == [
        "urdf/biped9_left_support.urdf",
        "urdf/biped9_right_support.urdf",
    ]
    assert (tmp_path / "urdf" / "biped9_right_support.urdf").is_file()


def test_params_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    heavy = scale_parameters(nominal_parameters(), {"trunk": {"mass": 2.0}})
    path = save_parameters(heavy, tmp_path / "heavy.toml")
    assert main(["urdf", "--params", str(path), "--out", str(tmp_path / "u")]) == 0
    text = (tmp_path / "u" / "biped9_left_support.urdf").read_text()
    assert text == Robot(load_parameters(path)).urdf("left")
    assert '<mass value="98.0"/>' in text


def test_out_is_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["urdf", "--out", str(blocker)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("biped9: error: cannot write the URDFs into")
    assert err.count("\n") == 1
