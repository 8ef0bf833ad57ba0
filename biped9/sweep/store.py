"""A sweep's directory: its manifest, one Parquet file per finished case, trajectories.

Layout of ``DIR``::

    manifest.json            what sweep this is (definition, number of cases, fingerprint)
    rows/<case_id>.parquet   one row per finished case, written atomically (temp file + rename)
    results.parquet          all rows in one file, sorted by case id (a copy, see `load_rows`)
    trajectories/<id>.npz    with save_trajectories only
    .lock                    held (flock) by the process writing the sweep

A case is stored exactly when its row file exists: a row is renamed into place only once it is
complete, so a sweep killed at any moment leaves whole rows and, at most, temp files (removed on
the next open). Resuming skips the stored cases, so a case never has two rows. The fingerprint
is a hash of every case's definition: a directory whose manifest has another fingerprint, or
rows that are not cases of this sweep, is refused (`ForeignSweepError`), never mixed.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import os
from collections.abc import Iterable, Iterator, Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import IO, Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from biped9 import __version__
from biped9.sim.trajectory import Trajectory
from biped9.sweep.case import SweepCase
from biped9.sweep.errors import ForeignSweepError, SweepBusyError, SweepError
from biped9.sweep.row import row_schema, row_table

#: Marks a biped9 sweep manifest.
FORMAT = "biped9-sweep-1"
MANIFEST = "manifest.json"
ROWS = "rows"
#: All the rows in one file, a copy of ``rows/`` that `load_rows` keeps up to date.
RESULTS = "results.parquet"
TRAJECTORIES = "trajectories"
_TMP = ".tmp-"


def fingerprint(cases: Iterable[SweepCase]) -> str:
    """A hash of the cases' definitions (sha256 of their canonical JSON, in case-id order)."""
    data = sorted((case.to_dict() for case in cases), key=lambda c: c["case_id"])
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _write_atomic(path: Path, write: Any) -> None:
    """``write(tmp_path)``, then rename the temp file onto ``path`` (same directory)."""
    tmp = path.with_name(f"{_TMP}{os.getpid()}-{path.name}")
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _differences(old: Mapping[str, Any], new: Mapping[str, Any]) -> str:
    keys = sorted(set(old) | set(new))
    diffs = [
        f"{k} {old.get(k)!r} there, {new.get(k)!r} here" for k in keys if old.get(k) != new.get(k)
    ]
    return "; ".join(diffs)


class SweepStore:
    """The directory of one sweep, opened for writing (use `open_store`, a context manager).

    Attributes:
        out_dir: the directory.
        manifest: the manifest's content.
    """

    def __init__(self, out_dir: Path, manifest: dict[str, Any], lock: IO[str]) -> None:
        self.out_dir = out_dir
        self.manifest = manifest
        self._lock = lock
        self.rows_dir = out_dir / ROWS
        self._schemas: dict[int, pa.Schema] = {}

    # --- reading ---------------------------------------------------------------------------------
    def stored_ids(self) -> set[str]:
        """The ids of the cases whose rows are stored."""
        return stored_ids(self.out_dir)

    def pending(self, cases: Sequence[SweepCase]) -> list[SweepCase]:
        """The cases of ``cases`` that have no row yet, in their order."""
        done = self.stored_ids()
        return [case for case in cases if case.case_id not in done]

    # --- writing ---------------------------------------------------------------------------------
    def write_row(self, row: Mapping[str, Any], steps: int) -> Path:
        """Store one case's row atomically as ``rows/<case_id>.parquet``."""
        schema = self._schemas.setdefault(steps, row_schema(steps))
        table = row_table(dict(row), schema)
        path = self.rows_dir / f"{row['case_id']}.parquet"
        _write_atomic(path, lambda tmp: pq.write_table(table, tmp))
        return path

    def write_trajectory(self, case_id: str, trajectory: Trajectory) -> Path:
        """Store a case's trajectory atomically as ``trajectories/<case_id>.npz``."""
        folder = self.out_dir / TRAJECTORIES
        folder.mkdir(exist_ok=True)
        path = folder / f"{case_id}.npz"
        _write_atomic(path, lambda tmp: trajectory.save(tmp))
        return path

    def close(self) -> None:
        """Release the directory's lock."""
        self._lock.close()


def stored_ids(out_dir: str | Path) -> set[str]:
    """The ids of the cases stored in the sweep directory ``out_dir`` (empty if none)."""
    rows = Path(out_dir) / ROWS
    if not rows.is_dir():
        return set()
    return {p.stem for p in rows.glob("*.parquet") if not p.name.startswith(_TMP)}


def read_manifest(out_dir: str | Path) -> dict[str, Any] | None:
    """The manifest of the sweep in ``out_dir``, None if there is none.

    Raises:
        SweepError: for a manifest that cannot be read or is not a biped9 sweep's.
    """
    path = Path(out_dir) / MANIFEST
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as error:
        raise SweepError(f"cannot read the sweep manifest {path}: {error}") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise SweepError(f"{path} is not a biped9 sweep manifest (no format {FORMAT!r})")
    return data


def _manifest_of(cases: Sequence[SweepCase], definition: Mapping[str, Any] | None) -> dict:
    ids = [case.case_id for case in cases]
    if len(set(ids)) != len(ids):
        repeated = sorted({i for i in ids if ids.count(i) > 1})
        raise SweepError(f"case ids must be unique; repeated: {', '.join(repeated[:5])}")
    return {
        "format": FORMAT,
        "definition": dict(definition) if definition is not None else None,
        "cases": len(cases),
        "fingerprint": fingerprint(cases),
    }


def check_dir(
    out_dir: str | Path,
    cases: Sequence[SweepCase],
    definition: Mapping[str, Any] | None = None,
) -> list[SweepCase]:
    """Check that ``out_dir`` is empty of sweeps or holds this one; return the pending cases.

    Reads only: nothing is created or written, so a command can refuse a directory (or fail
    to reach its cluster) before it leaves anything behind.

    Args:
        out_dir: the sweep directory (need not exist).
        cases: every case of the sweep.
        definition: the sweep's definition (`SweepSpec.to_dict`), shown when refused.

    Returns:
        the cases without a stored row, in their order.

    Raises:
        SweepError: for repeated case ids or an unreadable manifest.
        ForeignSweepError: if ``out_dir`` holds a different sweep, rows that are not cases of
            this one, or rows without a manifest.
    """
    out_dir = Path(out_dir)
    new = _manifest_of(cases, definition)
    old = read_manifest(out_dir)
    stored = stored_ids(out_dir)
    if old is None:
        if stored:
            raise ForeignSweepError(
                f"{out_dir / ROWS} holds rows but {out_dir} has no {MANIFEST}; refusing to "
                "mix them with this sweep"
            )
        return list(cases)
    if old.get("fingerprint") != new["fingerprint"]:
        what = _differences(old.get("definition") or {}, new["definition"] or {})
        if not what:
            what = f"{old.get('cases')} cases there, {new['cases']} here, with other definitions"
        raise ForeignSweepError(
            f"{out_dir} holds a different sweep ({what}); use another output directory, "
            "or delete this one to start over"
        )
    foreign = sorted(stored - {case.case_id for case in cases})
    if foreign:
        more = ", ..." if len(foreign) > 3 else ""
        raise ForeignSweepError(
            f"{out_dir / ROWS} holds rows that are not cases of this sweep "
            f"({', '.join(foreign[:3])}{more}); refusing to mix them"
        )
    return [case for case in cases if case.case_id not in stored]


@contextlib.contextmanager
def open_store(
    out_dir: str | Path,
    cases: Sequence[SweepCase],
    definition: Mapping[str, Any] | None = None,
) -> Iterator[SweepStore]:
    """Open (create or resume) the sweep directory ``out_dir`` for ``cases``.

    Args:
        out_dir: the directory (created if missing).
        cases: every case of the sweep (also those already stored).
        definition: what the manifest records about the sweep (e.g. `SweepSpec.to_dict`);
            shown when a directory is refused.

    Yields:
        the store, locked against other writers until the context ends.

    Raises:
        SweepError: for repeated case ids, or a directory that cannot be created.
        ForeignSweepError: see `check_dir`.
        SweepBusyError: if another process is writing into ``out_dir``.
    """
    out_dir = Path(out_dir)
    check_dir(out_dir, cases, definition)
    try:
        (out_dir / ROWS).mkdir(parents=True, exist_ok=True)
        lock = open(out_dir / ".lock", "w")  # noqa: SIM115 -- held until the store closes
    except OSError as error:
        raise SweepError(f"cannot create the sweep directory {out_dir}: {error}") from None
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        lock.close()
        raise SweepBusyError(f"another process is writing a sweep into {out_dir}") from None
    try:
        check_dir(out_dir, cases, definition)  # again, now that no one else writes
        manifest = read_manifest(out_dir)
        if manifest is None:
            manifest = {
                **_manifest_of(cases, definition),
                "biped9_version": __version__,
                "created": datetime.now(UTC).isoformat(timespec="seconds"),
            }
            text = json.dumps(manifest, indent=2, sort_keys=True) + "\n"
            _write_atomic(out_dir / MANIFEST, lambda tmp: tmp.write_text(text))
        for folder in (ROWS, TRAJECTORIES):
            for stale in (out_dir / folder).glob(f"{_TMP}*"):
                stale.unlink(missing_ok=True)  # cut short by a kill; its case runs again
        store = SweepStore(out_dir, manifest, lock)
    except BaseException:
        lock.close()
        raise
    try:
        yield store
    finally:
        store.close()


def load_rows(out_dir: str | Path) -> pd.DataFrame:
    """Every stored row of the sweep in ``out_dir`` as a DataFrame, sorted by case id.

    Reads ``results.parquet`` (one file) when it holds exactly the stored cases; otherwise reads
    the row files and rewrites it, so the next read is fast (a row file costs a few ms to read).

    Raises:
        SweepError: if ``out_dir`` holds no sweep rows.
    """
    out_dir = Path(out_dir)
    files = sorted(p for p in (out_dir / ROWS).glob("*.parquet") if not p.name.startswith(_TMP))
    if not files:
        raise SweepError(f"no sweep rows in {out_dir / ROWS}")
    results = out_dir / RESULTS
    ids = [p.stem for p in files]
    if results.exists():
        with contextlib.suppress(OSError, pa.ArrowException):
            table = pq.read_table(results)
            if table.column("case_id").to_pylist() == ids:
                return table.to_pandas()
    table = pa.concat_tables([pq.read_table(p) for p in files], promote_options="default")
    with contextlib.suppress(OSError):  # a read-only directory still reads
        _write_atomic(results, lambda tmp: pq.write_table(table, tmp))
    return table.to_pandas()
