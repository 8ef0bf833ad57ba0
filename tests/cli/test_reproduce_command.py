"""``biped9 reproduce``: bad input refused before the walks, the exit code, stdout and stderr."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_helpers import one_error_line
from walk_fakes import StandInWalk

from biped9.cli.main import main
from biped9.model import nominal_parameters


def reproduce(out: Path, *args: str) -> int:
    return main(["reproduce", "--out", str(out), "--steps", "2", "--long-steps", "1", *args])


def test_a_negative_seed_is_one_line_and_leaves_nothing(
    tmp_path: Path, stand_in_experiments: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    assert reproduce(tmp_path / "out", "--seed", "-1") == 2
    one_error_line(capsys.readouterr().err, "seed must be an integer >= 0, got -1")
    assert stand_in_experiments.calls == 0
    assert not (tmp_path / "out").exists()


def test_an_out_in_the_way_is_refused_before_the_walks(
    tmp_path: Path, stand_in_experiments: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "out").write_text("")
    assert reproduce(tmp_path / "out") == 2
    one_error_line(capsys.readouterr().err, "is a file, not a directory")
    assert stand_in_experiments.calls == 0


@pytest.mark.slow
def test_the_table_on_stdout_the_progress_on_stderr(
    tmp_path: Path, stand_in_experiments: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    assert reproduce(tmp_path / "out", "--no-animation") == 0
    captured = capsys.readouterr()
    assert captured.out.startswith("| experiment | plant | true robot |")
    assert captured.out.count("\n") == 2 + 4
    assert "reproduce: 100%" in captured.err and "4/4" in captured.err
    assert f"wrote {tmp_path / 'out'}" in captured.err
    assert not (tmp_path / "out" / "animation.html").exists()
    assert reproduce(tmp_path / "quiet", "--no-progress", "--no-animation") == 0
    assert "reproduce:" not in capsys.readouterr().err


@pytest.mark.slow
def test_exit_1_when_the_nominal_robot_does_not_walk(
    tmp_path: Path, stand_in_experiments: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    nominal = nominal_parameters()
    fake = stand_in_experiments
    fake.status = lambda config: "fell" if config.true_params == nominal else "ok"
    assert reproduce(tmp_path / "out", "--no-animation", "--no-progress") == 1
    assert (tmp_path / "out" / "table.md").exists()  # written all the same
    # the perturbed robots' falls are findings: exit 0
    stand_in_experiments.status = lambda config: (
        "ok" if config.true_params == nominal else "scuffed"
    )
    assert reproduce(tmp_path / "out", "--no-animation", "--no-progress") == 0
    assert "| scuffed |" in capsys.readouterr().out


@pytest.mark.slow
def test_plant_both_runs_eight_walks_and_needs_every_nominal_walk(
    tmp_path: Path, stand_in_experiments: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ("--no-animation", "--no-progress", "--plant", "both")
    assert reproduce(tmp_path / "out", *args) == 0
    out = capsys.readouterr().out
    assert out.count("| mujoco |") == 4 and out.count("| ideal |") == 4
    assert stand_in_experiments.calls == 8
    # the nominal robot falls on MuJoCo only: the reference point is missing there, exit 1
    nominal = nominal_parameters()
    stand_in_experiments.mujoco_status = lambda config: (
        "fell" if config.true_params == nominal else "ok"
    )
    assert reproduce(tmp_path / "again", *args) == 1
    assert "| nominal | mujoco | true robot = Table I | fell |" in capsys.readouterr().out


def test_a_bad_plant_is_one_line(
    tmp_path: Path, stand_in_experiments: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_:
        reproduce(tmp_path / "out", "--plant", "rubber")
    assert exit_.value.code == 2
    assert "invalid choice: 'rubber'" in capsys.readouterr().err
    assert stand_in_experiments.calls == 0 and not (tmp_path / "out").exists()


def test_plant_mujoco_without_mujoco_is_one_line_before_the_walks(
    tmp_path: Path,
    stand_in_experiments: StandInWalk,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    from biped9.errors import MissingDependencyError

    def missing() -> None:
        raise MissingDependencyError("the MuJoCo plant needs mujoco: pip install biped9[mujoco]")

    monkeypatch.setattr("biped9.mujoco._deps.import_mujoco", missing)
    assert reproduce(tmp_path / "out", "--plant", "both") == 2
    err = capsys.readouterr().err
    one_error_line(err, "pip install biped9[mujoco]")
    assert "reproduce:" not in err  # refused before the progress bar
    assert stand_in_experiments.calls == 0 and not (tmp_path / "out").exists()
