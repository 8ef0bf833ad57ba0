"""The scripts run (quickly): the model figures, the model benchmark, the step convergence ..."""

from __future__ import annotations

import runpy
from pathlib import Path

import numpy as np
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


def test_leg_length_difference(capsys: pytest.CaptureFixture[str]) -> None:
    assert load("leg_length_difference.py")["main"](["--seeds", "20", "--mismatches", "0.1"]) == 0
    out = capsys.readouterr().out
    lines = {line.split(" | ")[0].strip("| "): line for line in out.splitlines()}
    assert "| 0.0 | 0.0 | 0.0 | 0.0 | 0 % |" in lines["symmetric"]  # equal legs, every seed
    independent = [float(v) for v in lines["independent links"].split(" | ")[1:5]]
    assert 13.0 < independent[0] < 15.0  # seed 0: the 14 cm of docs/sweeps.md
    mismatch = [float(v) for v in lines["symmetric, mismatch 0.1"].split(" | ")[1:5]]
    assert 0.0 < mismatch[3] <= 10.0  # at most 10 % of a ~0.97 m leg


def test_plot_stability_draws_the_reports(tmp_path: Path) -> None:
    report = tmp_path / "smc.json"
    report.write_text('{"multipliers": [[0.05, 0.0], [-0.01, 0.02], [-0.01, -0.02]]}')
    out = tmp_path / "multipliers.png"
    assert load("plot_stability.py")["main"]([f"nominal, smc={report}", "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_make_impact_states_reproduces_the_stored_states(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "states.npz"
    assert load("make_impact_states.py")["main"](["--out", str(out)]) == 0
    assert capsys.readouterr().out.startswith("energy_loss_flat_j: ")
    stored = Path(__file__).resolve().parent / "data" / "impact_states.npz"
    with np.load(out) as made, np.load(stored) as kept:
        assert made.files == kept.files
        assert made["support"].tolist() == kept["support"].tolist()
        for name in kept.files[1:]:  # to the bit here; another machine's BLAS may round apart
            np.testing.assert_allclose(made[name], kept[name], rtol=0, atol=1e-9)


@pytest.mark.slow
def test_step_convergence_shrinks_with_the_step(capsys: pytest.CaptureFixture[str]) -> None:
    """RK4 is 4th order: each halving of the plant's step brings a walk nearer the finest one."""
    argv = ["--seeds", "0", "--steps", "1", "--finest", "4", "--no-corners"]
    assert load("step_convergence.py")["main"](argv) == 0
    rows = [line.split(" | ") for line in capsys.readouterr().out.splitlines()[2:]]
    assert [row[1] for row in rows] == ["1", "2", "4"] and {row[2] for row in rows} == {"ok"}
    (_, _, _, same_1, pose_1, _, _), (_, _, _, same_2, pose_2, _, _) = rows[:2]
    assert same_1 == same_2 == "yes"
    # measured: 2.0e-9 and 1.2e-10 rad (16x: h^4), far below any tracking error
    assert 1e-9 < float(pose_1) < 4e-9
    assert 6e-11 < float(pose_2) < 3e-10
    assert float(pose_1) > 10.0 * float(pose_2)


@pytest.mark.slow
def test_the_pinocchio_floor_replays_a_walks_calls() -> None:
    """bench_walk's floor records the loop's Pinocchio calls and replays them: ABA (RK4's
    stages), RNEA (the contact forces, the SMC), kinematics (the guards) every tick; with the
    compiled substep, its calls (two substeps and the guards under the new torque, a tick)."""
    floor = load("bench_walk.py")["pinocchio_floor"](1)
    if floor["native"]:  # 1 step of the nominal walk, 2026-12-22: 23.9 and 3.03 a tick
        assert 21 < floor["calls"] < 27 and 2.9 < floor["compiled"] < 3.2
    else:  # 52.5 a tick, all from Python
        assert 47 < floor["calls"] < 58 and floor["compiled"] == 0.0
    assert 0 < floor["ms"] < 1000


@pytest.mark.slow
def test_rounding_sensitivity_moves_a_walking_robot_a_little(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """One ulp on one torque at one tick moves a walking box robot, and only a little."""
    assert (
        load("rounding_sensitivity.py")["main"](["--seeds", "0", "--steps", "1", "--workers", "1"])
        == 0
    )
    row = capsys.readouterr().out.splitlines()[-1].split(" | ")
    assert row[1:3] == ["ok", "ok"] and row[3] == row[4]  # the same status and events
    assert 0.0 < float(row[5]) < 1e-6
