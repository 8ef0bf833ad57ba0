"""``biped9 walk``: refusals before the walk, outputs whole or not at all, exit codes, progress.

Most tests run the command in this process with a stand-in walk (`StandInWalk`), since what
they check is built around the walk; one runs the real walk for the progress callback.
"""

from __future__ import annotations

import errno
import json
import os
import webbrowser
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import one_error_line
from walk_fakes import StandInWalk

from biped9.cli import walk_command
from biped9.cli.main import main
from biped9.model import load_parameters
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk
from biped9.sim.trajectory import Trajectory, load_trajectory

#: What ``walk --out`` writes.
OUTPUTS = {
    "metrics.json",
    "trajectory.npz",
    "true_params.toml",
    "angles.png",
    "errors.png",
    "torques.png",
    "stick.png",
    "ground_reaction.png",
}


def run_walk(*args: str, progress: bool = False) -> int:
    return main(["walk", "--steps", "2", *([] if progress else ["--no-progress"]), *args])


@pytest.mark.slow
def test_out_writes_every_file_whole(
    tmp_path: Path, stand_in_walk: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "new" / "run"
    assert run_walk("--out", str(out), "--errors", "0.2,0,0,0", "--seed", "3") == 0
    assert {p.name for p in out.iterdir()} == OUTPUTS  # and no temp file left
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "ok" and metrics["steps_completed"] == 2
    assert load_trajectory(out / "trajectory.npz").joints.shape == (3, 8)
    assert load_parameters(out / "true_params.toml").total_mass != pytest.approx(75.76, abs=0.01)
    for name in OUTPUTS - {"metrics.json", "trajectory.npz", "true_params.toml"}:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    captured = capsys.readouterr()
    assert captured.out.startswith("step support")  # stdout: the results only
    assert "wrote " in captured.err


@pytest.mark.parametrize("where", ["file", "under a file"])
def test_an_out_that_is_a_file_is_refused_before_the_walk(
    tmp_path: Path, stand_in_walk: StandInWalk, capsys: pytest.CaptureFixture[str], where: str
) -> None:
    existing = tmp_path / "results"
    existing.write_text("mine")
    out = existing if where == "file" else existing / "run"
    assert run_walk("--out", str(out)) == 2
    one_error_line(capsys.readouterr().err, str(existing), "is a file, not a directory")
    assert stand_in_walk.calls == 0
    assert existing.read_text() == "mine"


def test_an_unwritable_out_is_refused_before_the_walk(
    read_only_dir: Path, stand_in_walk: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    assert run_walk("--out", str(read_only_dir / "run")) == 2
    one_error_line(capsys.readouterr().err, f"cannot write into {read_only_dir}")
    assert stand_in_walk.calls == 0


def test_a_write_that_fails_leaves_nothing_behind(
    tmp_path: Path,
    stand_in_walk: StandInWalk,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The disk fills up half-way through the trajectory (a writer made to fail in-process):
    one line, exit 2, and the directory as it was (none of the files, not even metrics.json)."""

    def full_disk(self: Trajectory, path: Path) -> Path:
        Path(path).write_bytes(b"PK\x03\x04 half a zip")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(Trajectory, "save", full_disk)
    out = tmp_path / "run"
    assert run_walk("--out", str(out)) == 2
    one_error_line(
        capsys.readouterr().err, f"cannot write {out / 'trajectory.npz'}", "No space left on device"
    )
    assert not out.exists()
    existing = tmp_path / "old-run"
    existing.mkdir()
    (existing / "metrics.json").write_text("{}")
    assert run_walk("--out", str(existing)) == 2
    assert [p.name for p in existing.iterdir()] == ["metrics.json"]
    assert (existing / "metrics.json").read_text() == "{}"  # the old one, untouched


def test_a_full_disk_leaves_nothing_half_written(
    small_disk: Path, stand_in_walk: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    """A real 256 KiB file system: metrics.json fits, the ~1.3 MB trajectory does not."""
    stand_in_walk.ticks = 20_000
    out = small_disk / "run"
    assert run_walk("--out", str(out)) == 2
    one_error_line(capsys.readouterr().err, "trajectory.npz", "No space left on device")
    assert list(small_disk.iterdir()) == []


def test_a_negative_seed_is_one_line(
    tmp_path: Path, stand_in_walk: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    assert run_walk("--seed", "-1", "--errors", "0.1,0,0,0", "--out", str(out)) == 2
    one_error_line(capsys.readouterr().err, "--seed must be an integer >= 0, got -1")
    assert stand_in_walk.calls == 0 and not out.exists()


@pytest.mark.parametrize(
    "option",
    [["--errors", "0.3,0,0,0"], ["--seed", "0"], ["--draw", "upper"], ["--independent-links"]],
)
def test_true_params_and_a_draw_are_refused_together(
    tmp_path: Path,
    stand_in_walk: StandInWalk,
    capsys: pytest.CaptureFixture[str],
    option: list[str],
) -> None:
    from biped9.model import nominal_parameters, save_parameters

    params = save_parameters(nominal_parameters(), tmp_path / "true.toml")
    assert run_walk("--true-params", str(params), *option) == 2
    one_error_line(capsys.readouterr().err, "--true-params", option[0], "would be ignored")
    assert stand_in_walk.calls == 0


@pytest.mark.parametrize(("status", "code"), [("ok", 0), ("fell", 1), ("infeasible-contact", 1)])
def test_the_exit_code_says_whether_the_robot_walked(
    stand_in_walk: StandInWalk, capsys: pytest.CaptureFixture[str], status: str, code: int
) -> None:
    stand_in_walk.status = status
    assert run_walk() == code
    assert f"status: {status}" in capsys.readouterr().out


def test_an_internal_error_is_exit_3_with_the_way_to_its_traceback(
    stand_in_walk: StandInWalk,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    stand_in_walk.error = ZeroDivisionError("float division by zero")
    assert run_walk() == 3
    one_error_line(
        capsys.readouterr().err,
        "ZeroDivisionError: float division by zero",
        "BIPED9_DEBUG=1",
        kind="internal error",
    )
    monkeypatch.setenv("BIPED9_DEBUG", "1")
    assert run_walk() == 3
    err = capsys.readouterr().err
    assert err.startswith("Traceback (most recent call last):")
    assert "ZeroDivisionError" in err and "biped9: internal error:" in err


def test_a_progress_bar_on_stderr_and_none_with_json(
    stand_in_walk: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    assert run_walk(progress=True) == 0
    captured = capsys.readouterr()
    assert "walk:  50%" in captured.err and "2.0/4.0 s simulated" in captured.err
    assert "walk:" not in captured.out
    assert run_walk("--json", progress=True) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert json.loads(captured.out)["status"] == "ok"
    assert run_walk() == 0
    assert capsys.readouterr().err == ""


def test_animate_without_a_browser_is_refused_before_the_walk(
    stand_in_walk: StandInWalk,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    def no_browser(using: str | None = None) -> webbrowser.BaseBrowser:
        raise webbrowser.Error("could not locate runnable browser")

    monkeypatch.setattr(webbrowser, "get", no_browser)
    assert run_walk("--animate") == 2
    one_error_line(capsys.readouterr().err, "no web browser found")
    assert stand_in_walk.calls == 0


def test_the_bar_expects_about_the_walk_s_simulated_time() -> None:
    assert walk_command.expected_sim_time(WalkConfig(steps=5)) == pytest.approx(10.0)


@pytest.mark.slow
def test_the_walk_reports_its_simulated_time_every_tick() -> None:
    times: list[float] = []
    result = walk(WalkConfig(steps=1, record=False), times.append)
    metrics = result.metrics
    assert len(times) == metrics.control_ticks
    # Ticks fall on the 2 ms grid and again at every impact, so the gaps are at most one period.
    gaps = np.diff(times)
    assert np.all(gaps > 0) and np.all(gaps <= 0.002 + 1e-9)
    off_grid = np.abs(np.asarray(times) / 0.002 - np.round(np.asarray(times) / 0.002)) > 1e-6
    assert np.sum(off_grid) < 20
    assert 0 < metrics.sim_time_s - times[-1] <= 0.002 + 1e-9


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--lambda", "-1"], "lambda must be finite and > 0, got -1.0"),
        (["--phi", "wide"], "phi must be a number > 0 or 'balanced', got 'wide'"),
        (["--eta", "-0.5"], "eta must be finite and >= 0, got -0.5"),
        (["--dt-control", "0"], "the control period must be in (0, 0.05] s, got 0.0"),
    ],
)
def test_bad_options_are_told_in_the_user_s_words(
    stand_in_walk: StandInWalk, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    assert run_walk(*args) == 2
    line = one_error_line(capsys.readouterr().err, message)
    assert "lambda_" not in line and "dt_control" not in line
    assert stand_in_walk.calls == 0
