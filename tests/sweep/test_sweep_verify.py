"""Stored rows are verified when read: damaged ones are re-run, another sweep's are refused,
and results.parquet is never trusted over the rows (threads and the stand-in walk)."""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from sweep_helpers import row_files

from biped9.cli.main import main
from biped9.sweep import ForeignSweepError, SweepError, SweepSpec, load_rows, run_sweep, verify
from biped9.sweep.store import check_dir

#: ``biped9 sweep`` options of `small_spec`.
SMALL = ["--levels", "0.45,2", "--controllers", "smc,pd", "--samples", "2", "--steps", "2"]


def damage(path: Path) -> None:
    """Cut a row file short, as a copy or a disk that failed half-way would."""
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


@pytest.mark.parametrize("with_results", [True, False], ids=["results.parquet", "rows only"])
def test_a_damaged_row_is_reported_and_its_case_runs_again(
    tmp_path: Path,
    small_spec: SweepSpec,
    fake_walk,
    threads,
    capsys: pytest.CaptureFixture[str],
    with_results: bool,
) -> None:
    first = run_sweep(small_spec, threads, tmp_path, progress=False)
    victim = small_spec.cases()[3].case_id
    damage(tmp_path / "rows" / f"{victim}.parquet")
    if not with_results:
        (tmp_path / "results.parquet").unlink()
    calls = fake_walk.calls
    state = check_dir(tmp_path, small_spec.cases())
    assert [c.case_id for c in state.pending] == [victim]
    assert [d.case_id for d in state.damaged] == [victim]
    assert "unreadable: ArrowInvalid" in state.damaged[0].why
    again = run_sweep(small_spec, threads, tmp_path, progress=True)
    assert fake_walk.calls == calls + 1  # that case, and that case only
    err = capsys.readouterr().err
    assert f"{victim}.parquet is damaged (unreadable: ArrowInvalid" in err
    assert "moved to damaged/, its case runs again" in err
    assert (tmp_path / "damaged" / f"{victim}.parquet").exists()
    pd.testing.assert_frame_equal(
        again.drop(columns="wall_time_s"), first.drop(columns="wall_time_s")
    )
    assert len(pd.read_parquet(tmp_path / "rows")) == 8  # the documented read works again


@pytest.mark.slow
def test_the_command_re_runs_a_damaged_row(
    tmp_path: Path, cli_on_threads, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "sweep"
    assert main(["sweep", "--out", str(out), *SMALL, "--no-progress", "--no-plots"]) == 0
    victim = sorted((out / "rows").iterdir())[0]
    victim.write_bytes(b"")
    capsys.readouterr()
    assert main(["sweep", "--out", str(out), *SMALL, "--no-progress", "--no-plots"]) == 0
    err = capsys.readouterr().err
    assert f"biped9: warning: {victim} is damaged" in err
    assert "all 8 cases already stored" not in err
    assert len(load_rows(out)) == 8


def test_a_swapped_manifest_does_not_mix_two_sweeps(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    """Another sweep (seed 1: the same ids, other robots) whose manifest is copied in."""
    ours, theirs = tmp_path / "ours", tmp_path / "theirs"
    other = dataclasses.replace(small_spec, seed=1)
    run_sweep(small_spec, threads, ours, progress=False)
    run_sweep(other, threads, theirs, progress=False)
    shutil.copy(theirs / "manifest.json", ours / "manifest.json")
    with pytest.raises(
        ForeignSweepError, match=r"is the row of another sweep's case .*seed \d+ there"
    ):
        check_dir(ours, other.cases(), other.to_dict())
    with pytest.raises(ForeignSweepError, match="refusing to mix them"):
        run_sweep(other, threads, ours, progress=False)
    with pytest.raises(ForeignSweepError, match="another sweep's case"):
        load_rows(ours)  # the cases of the manifest found in the directory


def test_results_parquet_is_never_trusted_over_the_rows(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    run_sweep(small_spec, threads, tmp_path, progress=False)
    case = small_spec.cases()[0]
    path = tmp_path / "rows" / f"{case.case_id}.parquet"
    table = pq.read_table(path)
    changed = table.set_column(table.schema.get_field_index("status"), "status", pa.array(["fell"]))
    pq.write_table(changed, path)  # a whole, valid row of the same case, changed
    rows = load_rows(tmp_path).set_index("case_id")
    assert rows.loc[case.case_id, "status"] == "fell"
    assert pq.read_table(tmp_path / "results.parquet").num_rows == 8


def test_a_damaged_row_is_one_error_for_a_reader(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    run_sweep(small_spec, threads, tmp_path, progress=False)
    victim = sorted((tmp_path / "rows").iterdir())[2]
    (tmp_path / "results.parquet").unlink()
    damage(victim)
    with pytest.raises(SweepError, match=rf"{victim.name} is damaged .*run the sweep again"):
        load_rows(tmp_path)


def test_a_verified_row_is_not_parsed_again(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads, monkeypatch: pytest.MonkeyPatch
) -> None:
    run_sweep(small_spec, threads, tmp_path, progress=False)  # builds results.parquet
    parsed: list[Path] = []
    real = verify.read_row

    def counting(path: Path, case=None):  # type: ignore[no-untyped-def]
        parsed.append(path)
        return real(path, case)

    monkeypatch.setattr(verify, "read_row", counting)
    assert check_dir(tmp_path, small_spec.cases()).pending == ()
    assert len(load_rows(tmp_path, small_spec.cases())) == 8
    assert parsed == []
    damage(tmp_path / "rows" / sorted(row_files(tmp_path))[0])
    assert len(check_dir(tmp_path, small_spec.cases()).damaged) == 1
    assert len(parsed) == 1


def test_a_row_of_another_version_is_kept_and_one_without_a_status_is_damaged(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    """A version of biped9 with one figure fewer wrote this row: it is that case's row."""
    run_sweep(small_spec, threads, tmp_path, progress=False)
    (tmp_path / "results.parquet").unlink()
    older, broken = (tmp_path / "rows" / f"{c.case_id}.parquet" for c in small_spec.cases()[:2])
    pq.write_table(pq.read_table(older).drop_columns(["chattering_nm_per_s"]), older)
    pq.write_table(pq.read_table(broken).drop_columns(["status"]), broken)
    state = check_dir(tmp_path, small_spec.cases())
    assert [d.path for d in state.damaged] == [broken]
    assert "not a sweep row: no status" in state.damaged[0].why
    (tmp_path / "rows" / broken.name).unlink()
    rows = load_rows(tmp_path).set_index("case_id")
    assert pd.isna(rows.loc[older.stem, "chattering_nm_per_s"])  # stacked as a null
