"""``sweep --plant mujoco``: the plant is part of a case's definition, its rows carry the
floor's figures, and the rows of one plant are never taken for the other's."""

from __future__ import annotations

import dataclasses
import math
import shutil
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from biped9.cli.main import main
from biped9.control.settings import ControllerSettings
from biped9.errors import UnknownNameError
from biped9.mujoco.plant_loop import walk_mujoco
from biped9.sweep import ForeignSweepError, SweepError, SweepSpec, load_rows, run_sweep
from biped9.sweep.report import write_summary
from biped9.sweep.row import execute_case, floor_columns
from biped9.sweep.store import check_dir


def test_the_plant_reaches_every_case_and_the_manifest(small_spec: SweepSpec) -> None:
    spec = dataclasses.replace(small_spec, plant="mujoco")
    assert {case.plant for case in spec.cases()} == {"mujoco"}
    assert {case.plant for case in small_spec.cases()} == {"ideal"}
    assert SweepSpec.from_dict(spec.to_dict()) == spec
    old = small_spec.to_dict()
    del old["plant"]  # a manifest stored before the MuJoCo plant
    assert SweepSpec.from_dict(old).plant == "ideal"


def test_a_bad_plant_and_what_does_not_apply_on_mujoco_are_refused() -> None:
    with pytest.raises(UnknownNameError, match="unknown plant 'rubber'; plants are: ideal"):
        SweepSpec(plant="rubber")
    with pytest.raises(SweepError, match="runs on the ideal plant only, not on mujoco"):
        SweepSpec(plant="mujoco", stability=True)
    unfiltered = ControllerSettings(contact_filter=False)
    with pytest.raises(SweepError, match="--no-contact-filter changes nothing there"):
        SweepSpec(plant="mujoco", settings=unfiltered)
    assert SweepSpec(settings=unfiltered).plant == "ideal"  # the ideal plant's filter is off


def test_the_sweep_walks_each_case_on_its_plant(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    spec = dataclasses.replace(small_spec, plant="mujoco")
    run_sweep(spec, threads, tmp_path, progress=False)
    assert fake_walk.plants == {"mujoco": len(spec.cases())}
    rows = load_rows(tmp_path)
    assert set(rows["plant"]) == {"mujoco"}
    write_summary(tmp_path, rows, plots=False)
    assert f"8 cases in `{tmp_path}`, on the mujoco plant." in (tmp_path / "summary.md").read_text()


def test_the_rows_of_one_plant_are_not_the_other_s(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    """The same grid on MuJoCo: the same ids, other walks; never mixed with the ideal's."""
    run_sweep(small_spec, threads, tmp_path, progress=False)
    mujoco = dataclasses.replace(small_spec, plant="mujoco")
    with pytest.raises(ForeignSweepError, match="plant 'ideal' there, 'mujoco' here"):
        check_dir(tmp_path, mujoco.cases(), mujoco.to_dict())


def test_a_row_is_checked_against_its_case_s_plant(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    """The MuJoCo sweep's manifest swapped into an ideal sweep: its rows are refused."""
    ideal, mujoco = tmp_path / "ideal", tmp_path / "mujoco"
    on_mujoco = dataclasses.replace(small_spec, plant="mujoco")
    run_sweep(small_spec, threads, ideal, progress=False)
    run_sweep(on_mujoco, threads, mujoco, progress=False)
    shutil.copy(mujoco / "manifest.json", ideal / "manifest.json")
    (ideal / "results.parquet").unlink()
    with pytest.raises(ForeignSweepError, match=r"is the row of another sweep's case .*plant"):
        check_dir(ideal, on_mujoco.cases(), on_mujoco.to_dict())


def test_a_row_stored_before_the_plant_column_is_the_ideal_plant_s(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    run_sweep(small_spec, threads, tmp_path, progress=False)
    (tmp_path / "results.parquet").unlink()
    for path in (tmp_path / "rows").glob("*.parquet"):
        pq.write_table(pq.read_table(path).drop_columns(["plant"]), path)
    state = check_dir(tmp_path, small_spec.cases(), small_spec.to_dict())
    assert not state.damaged and not state.pending
    mujoco = dataclasses.replace(small_spec, plant="mujoco")
    with pytest.raises(ForeignSweepError, match="plant 'ideal' there, 'mujoco' here"):
        check_dir(tmp_path, mujoco.cases(), mujoco.to_dict())


def test_the_floor_columns_are_nan_without_a_floor() -> None:
    assert all(math.isnan(v) for v in floor_columns({}).values())
    floor = {"floor": {"foot_rotation_rad": [1e-4, 3e-4], "slip_m": [2e-4, 1e-4]}}
    floor["floor"]["toe_pull_ticks"] = 7  # type: ignore[assignment]
    assert floor_columns(floor) == {
        "max_foot_rotation_rad": 3e-4,
        "max_slip_m": 2e-4,
        "toe_pull_ticks": 7.0,
    }


@pytest.mark.slow
def test_a_mujoco_case_is_the_mujoco_walk_of_its_robot() -> None:
    """One step of a drawn robot: the row is `walk_mujoco`'s, with the floor's figures."""
    spec = SweepSpec(levels=(0.2,), controllers=("smc",), samples=1, steps=1, plant="mujoco")
    case = spec.cases()[0]
    row = execute_case(case).row
    direct = walk_mujoco(case.walk_config()).metrics
    assert row["status"] == direct.status == "ok", row["reason"]
    assert row["plant"] == "mujoco"
    assert row["step0_mean_abs_error_rad"] == direct.steps[0].mean_abs_error_rad
    assert row["max_foot_rotation_rad"] == max(direct.extra["floor"]["foot_rotation_rad"])
    assert 0.0 < row["max_foot_rotation_rad"] < 0.05  # measured, and the toe did not roll
    assert 0.0 <= row["max_slip_m"] < 0.01


def test_the_command_refuses_mujoco_without_its_extra(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from biped9.errors import MissingDependencyError

    def missing() -> None:
        raise MissingDependencyError("the MuJoCo plant needs mujoco: pip install biped9[mujoco]")

    monkeypatch.setattr("biped9.mujoco._deps.import_mujoco", missing)
    out = tmp_path / "never"
    assert main(["sweep", "--out", str(out), "--plant", "mujoco", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "mujoco" in err
    assert not out.exists()
