"""``biped9 sweep``: killed with SIGKILL and resumed, re-run, refusals, bad arguments."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from sweep_helpers import row_files

from biped9.cli import sweep_command
from biped9.cli.main import build_parser, main
from biped9.model import PAPER_ERRORS, ParameterErrors
from biped9.sweep import EVERY_GROUP, SweepSpec, load_rows

#: 60 one-step cases: enough that the first rows land well before the last.
GRID = ["--levels", "0.45", "--samples", "20", "--steps", "1"]
GRID += ["--controllers", "smc,computed-torque,pd"]
CASES = 20 * 3


def sweep_process(out: Path, *extra: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "biped9.cli.main", "sweep", "--out", str(out), *GRID, *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group: the test can find (and end) its workers
    )


def group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def kill_when_rows_appear(process: subprocess.Popen[str], out: Path, timeout_s: float) -> int:
    """SIGKILL ``process`` once it has stored a row; return how many rows it had stored."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and process.poll() is None:
        if row_files(out) if (out / "rows").is_dir() else {}:
            break
        time.sleep(0.01)
    os.kill(process.pid, signal.SIGKILL)
    process.wait(timeout=10)
    return len(row_files(out))


def test_killed_mid_way_then_resumed_gives_exactly_one_row_per_case(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "sweep"
    process = sweep_process(out, "--workers", "2", "--no-progress", "--no-plots")
    try:
        stored = kill_when_rows_appear(process, out, timeout_s=120)
        assert 0 < stored < CASES, f"killed with {stored} of {CASES} rows stored"
        # the orphaned workers notice their parent is gone and exit by themselves
        deadline = time.monotonic() + 10
        while group_alive(process.pid) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not group_alive(process.pid), "workers outlived the killed sweep"
    finally:
        if group_alive(process.pid):
            os.killpg(process.pid, signal.SIGKILL)
    before = row_files(out)

    resumed = sweep_process(out, "--workers", "2")
    stdout, stderr = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, stderr
    assert f"resuming, {len(before)} of {CASES} cases already stored, " in stderr
    assert f"{CASES}/{CASES} [" in stderr  # the progress bar got to the end
    after = row_files(out)
    assert len(after) == CASES
    assert all(after[name] == mtime for name, mtime in before.items())  # not run again
    rows = load_rows(out)
    assert len(rows) == CASES and rows["case_id"].is_unique
    assert not list((out / "rows").glob(".tmp-*"))
    assert stdout.startswith("| level | controller |")
    for name in ("summary.md", "summary.csv", "plots/success_rate.png"):
        assert (out / name).stat().st_size > 0
    assert len(pd.read_csv(out / "summary.csv")) == 3

    # a finished sweep run again does nothing: no executor, no file touched
    def no_executor(*args: object) -> None:
        raise AssertionError("a finished sweep started an executor")

    files = {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()}
    mp = pytest.MonkeyPatch()
    mp.setattr(sweep_command, "start_executor", no_executor)
    try:
        assert main(["sweep", "--out", str(out), *GRID, "--no-progress"]) == 0
    finally:
        mp.undo()
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()} == files
    captured = capsys.readouterr()
    assert f"all {CASES} cases already stored; nothing to run" in captured.err
    assert captured.out == stdout  # the summary table again

    # and the same DIR with other settings is refused, untouched
    assert main(["sweep", "--out", str(out), *GRID, "--steps", "2"]) == 2
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()} == files


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--samples", "-3"], "samples must be an integer >= 1, got -3"),
        (["--samples", "many"], "--samples: expected an integer, got 'many'"),
        (["--controllers", "smc,lqr"], "unknown controller 'lqr'; controllers are: smc"),
        (["--levels=-0.5,1"], "level must be >= 0 (a relative error), got -0.5"),
        (["--levels", "0.45,x"], "--levels: expected a number, got 'x'"),
        (["--box", "0.45,0.45,0.1"], "--box: expected 4 fractions mass,inertia,length,com"),
        (["--box", "0.45,x,0.1,0.2"], "--box: inertia error: expected a number, got 'x'"),
        (["--box=-1,0,0,0"], "--box: parameter errors, field 'mass': expected a finite"),
        (["--mismatch", "some"], "--mismatch: expected a number, got 'some'"),
        (["--mismatch=-0.1"], "mismatch: expected a finite fraction >= 0, got -0.1"),
        (["--mismatch", "0.1", "--independent-links"], "mismatch: needs a symmetric draw"),
        (["--assumed-errors", "0.45"], "--assumed-errors: expected 4 fractions"),
        (
            ["--draw", "uniform", "--levels", "2"],
            "level 2: parameter errors, field 'inertia': draw 'uniform' at e = 2 makes",
        ),
        (["--workers", "0"], "--workers must be at least 1 worker, got 0"),
        (["--workers", "2", "--dask-local", "2"], "give one of --workers, --scheduler"),
        (["--steps", "0"], "steps must be a positive integer, got 0"),
        (
            ["--scheduler", "tcp://127.0.0.1:{port}", "--connect-timeout", "1"],
            "cannot reach the Dask scheduler at 'tcp://127.0.0.1:{port}' within 1 s",
        ),
    ],
)
def test_bad_arguments_give_one_error_line_and_leave_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    port = str(free_port())
    args = [a.replace("{port}", port) for a in args]
    out = tmp_path / "never"
    assert main(["sweep", "--out", str(out), "--no-progress", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("biped9: error: ")
    assert message.replace("{port}", port) in err
    assert "Traceback" not in err
    assert not out.exists()


def test_the_command_is_registered() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "biped9.cli.main", "sweep", "--help"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert result.returncode == 0
    options = ("--samples", "--levels", "--box", "--independent-links", "--mismatch", "--seed")
    for option in (*options, "--assumed-errors", "--scheduler", "--dask-local"):
        assert option in result.stdout


def test_the_uncertainty_options_reach_the_spec() -> None:
    def spec(*args: str) -> SweepSpec:
        return sweep_command.spec_from_args(
            build_parser().parse_args(["sweep", "--out", "x", *args])
        )

    default = spec()
    assert (default.box, default.symmetric, default.mismatch) == (EVERY_GROUP, True, 0.0)
    assert default.settings.bounds == PAPER_ERRORS
    paper = spec("--box", "paper", "--levels", "0,1,2", "--mismatch", "0.02")
    assert (paper.box, paper.mismatch, paper.levels) == (PAPER_ERRORS, 0.02, (0.0, 1.0, 2.0))
    assert spec("--box", "0.45, 0.45, 0.1, 0.2").box == PAPER_ERRORS
    independent = spec("--independent-links", "--assumed-errors", "1,1,0.1,0.2")
    assert not independent.symmetric
    assert independent.settings.bounds == ParameterErrors(1.0, 1.0, 0.1, 0.2)
