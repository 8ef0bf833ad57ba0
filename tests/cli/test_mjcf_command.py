"""``biped9 mjcf``."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import mujoco
import pytest
from cli_helpers import run_cli

from biped9.cli.main import main
from biped9.model import (
    PAPER_ERRORS,
    UncertaintyModel,
    draw_parameters,
    load_parameters,
    nominal_parameters,
    save_parameters,
    scale_parameters,
)
from biped9.mujoco import mjcf_xml


def test_writes_the_mjcf_and_prints_its_path(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "deep" / "out"
    assert main(["mjcf", "--out", str(out_dir)]) == 0
    assert capsys.readouterr().out == f"{out_dir / 'biped9.xml'}\n"
    text = (out_dir / "biped9.xml").read_text()
    assert text == mjcf_xml(nominal_parameters())
    assert mujoco.MjModel.from_xml_path(str(out_dir / "biped9.xml")).nu == 8


def test_params_file(tmp_path: Path) -> None:
    heavy = scale_parameters(nominal_parameters(), {"trunk": {"mass": 2.0}})
    path = save_parameters(heavy, tmp_path / "heavy.toml")
    assert main(["mjcf", "--params", str(path), "--out", str(tmp_path)]) == 0
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "biped9.xml"))
    assert model.body("trunk").mass[0] == 98.0
    assert (tmp_path / "biped9.xml").read_text() == mjcf_xml(load_parameters(path))


def test_the_true_robot_of_walks_options(tmp_path: Path) -> None:
    argv = ["mjcf", "--errors", "0.45,0.45,0.1,0.2", "--draw", "uniform", "--seed", "3"]
    assert main([*argv, "--out", str(tmp_path)]) == 0
    drawn = draw_parameters(nominal_parameters(), UncertaintyModel(PAPER_ERRORS), seed=3)
    assert (tmp_path / "biped9.xml").read_text() == mjcf_xml(drawn)
    true_file = save_parameters(drawn, tmp_path / "true.toml")
    assert main(["mjcf", "--true-params", str(true_file), "--out", str(tmp_path / "b")]) == 0
    assert (tmp_path / "b" / "biped9.xml").read_text() == mjcf_xml(drawn)


@pytest.mark.slow
def test_default_out_dir_is_mjcf(tmp_path: Path) -> None:
    result = run_cli("mjcf", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout == "mjcf/biped9.xml\n"


@pytest.mark.slow
def test_writes_without_mujoco(tmp_path: Path) -> None:
    code = (
        "import sys; sys.modules['mujoco'] = None; from biped9.cli.main import main; "
        f"sys.exit(main(['mjcf', '--out', {str(tmp_path)!r}]))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "biped9.xml").read_text() == mjcf_xml(nominal_parameters())


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--params", "missing.toml"], "cannot read parameter file 'missing.toml'"),
        (["--true-params", "missing.toml"], "cannot read parameter file 'missing.toml'"),
        (["--errors=-0.1,0,0,0"], "mass"),
        (["--errors", "1.5,0,0,0"], "draw 'uniform' at e = 1.5 makes mass"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    assert main(["mjcf", *argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("biped9: error: ")
    assert message in err
    assert err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_out_is_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["mjcf", "--out", str(blocker)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"biped9: error: cannot write the MJCF into {str(blocker)!r}")
    assert err.count("\n") == 1
