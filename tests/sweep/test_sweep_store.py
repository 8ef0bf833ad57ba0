from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from biped9.sweep import ForeignSweepError, SweepBusyError, SweepError, SweepSpec, read_manifest
from biped9.sweep.manifest import fingerprint
from biped9.sweep.row import run_case
from biped9.sweep.store import check_dir, open_store, stored_ids
from biped9.sweep.verify import load_rows


def test_a_new_directory_gets_a_manifest(tmp_path: Path, small_spec: SweepSpec) -> None:
    cases = small_spec.cases()
    with open_store(tmp_path / "s", cases, small_spec.to_dict()) as store:
        assert store.pending(cases) == list(cases)
    manifest = read_manifest(tmp_path / "s")
    assert manifest is not None
    assert manifest["format"] == "biped9-sweep-1"
    assert manifest["cases"] == len(cases)
    assert manifest["fingerprint"] == fingerprint(cases)
    assert manifest["definition"]["levels"] == [0.45, 2.0]


def test_rows_are_written_whole_and_keyed_by_case_id(
    tmp_path: Path, small_spec: SweepSpec, fake_walk
) -> None:
    cases = small_spec.cases()
    with open_store(tmp_path, cases) as store:
        store.write_row(run_case(cases[0]), steps=2)
        assert store.pending(cases) == list(cases[1:])
    assert stored_ids(tmp_path) == {cases[0].case_id}
    assert sorted(p.name for p in (tmp_path / "rows").iterdir()) == [f"{cases[0].case_id}.parquet"]
    assert list(load_rows(tmp_path)["case_id"]) == [cases[0].case_id]


def test_check_dir_writes_nothing(tmp_path: Path, small_spec: SweepSpec) -> None:
    assert len(check_dir(tmp_path / "new", small_spec.cases()).pending) == 8
    assert not (tmp_path / "new").exists()


def test_a_different_sweep_is_refused(tmp_path: Path, small_spec: SweepSpec) -> None:
    with open_store(tmp_path, small_spec.cases(), small_spec.to_dict()):
        pass
    other = dataclasses.replace(small_spec, steps=1)
    with pytest.raises(ForeignSweepError, match=r"holds a different sweep \(steps 2 there, 1 here"):
        check_dir(tmp_path, other.cases(), other.to_dict())
    with (
        pytest.raises(ForeignSweepError, match="different sweep"),
        open_store(tmp_path, other.cases(), other.to_dict()),
    ):
        pass
    assert read_manifest(tmp_path)["definition"]["steps"] == 2  # untouched


def test_rows_without_a_manifest_or_not_of_this_sweep_are_refused(
    tmp_path: Path, small_spec: SweepSpec, fake_walk
) -> None:
    cases = small_spec.cases()
    with open_store(tmp_path, cases) as store:
        store.write_row(run_case(cases[0]), steps=2)
    (tmp_path / "rows" / "stray-case.parquet").write_bytes(b"")
    with pytest.raises(ForeignSweepError, match=r"rows that are not cases of this sweep \(stray"):
        check_dir(tmp_path, cases)
    (tmp_path / "manifest.json").unlink()
    with pytest.raises(ForeignSweepError, match=r"holds rows but .* has no manifest\.json"):
        check_dir(tmp_path, cases)


def test_a_directory_being_written_is_refused(tmp_path: Path, small_spec: SweepSpec) -> None:
    with (
        open_store(tmp_path, small_spec.cases()),
        pytest.raises(SweepBusyError, match="another process is writing a sweep"),
        open_store(tmp_path, small_spec.cases()),
    ):
        pass
    with open_store(tmp_path, small_spec.cases()):  # the lock went with the first store
        pass


def test_temp_files_of_a_killed_write_are_dropped(tmp_path: Path, small_spec: SweepSpec) -> None:
    with open_store(tmp_path, small_spec.cases()):
        pass
    (tmp_path / "rows" / ".tmp-123-e0.45-smc-0000.parquet").write_bytes(b"half a row")
    assert stored_ids(tmp_path) == set()
    with open_store(tmp_path, small_spec.cases()) as store:
        assert len(store.pending(small_spec.cases())) == 8
    assert list((tmp_path / "rows").iterdir()) == []


def test_bad_manifests_and_repeated_ids(tmp_path: Path, small_spec: SweepSpec) -> None:
    (tmp_path / "manifest.json").write_text(json.dumps({"format": "other"}))
    with pytest.raises(SweepError, match="not a biped9 sweep manifest"):
        check_dir(tmp_path, small_spec.cases())
    case = small_spec.cases()[0]
    with pytest.raises(SweepError, match=r"case ids must be unique; repeated: e0\.45-smc-0000"):
        check_dir(tmp_path / "x", [case, case])
    with pytest.raises(SweepError, match="no sweep rows"):
        load_rows(tmp_path)


def test_results_parquet_follows_the_rows(tmp_path: Path, small_spec: SweepSpec, fake_walk) -> None:
    cases = small_spec.cases()
    with open_store(tmp_path, cases) as store:
        store.write_row(run_case(cases[0]), steps=2)
        assert len(load_rows(tmp_path)) == 1
        assert (tmp_path / "results.parquet").exists()
        store.write_row(run_case(cases[1]), steps=2)
        assert list(load_rows(tmp_path)["case_id"]) == sorted(c.case_id for c in cases[:2])
    (tmp_path / "results.parquet").write_bytes(b"not parquet")
    assert len(load_rows(tmp_path)) == 2  # a broken copy is rebuilt from the rows
