"""A sweep's directory: its manifest, one Parquet file per finished case, trajectories.

Layout of ``DIR``::

    manifest.json            what sweep this is (definition, number of cases, fingerprint)
    rows/<case_id>.parquet   one row per finished case, written atomically (temp file + rename)
    results.parquet          all rows in one file, sorted by case id (a copy, see `load_rows`)
    damaged/<case_id>.parquet  row files found damaged, moved aside (their cases run again)
    trajectories/<id>.npz    with save_trajectories only
    .lock                    held (flock) by the process writing the sweep

A case is stored exactly when its row file exists and is verified (`biped9.sweep.verify`): a
row is renamed into place only once it is complete, so a sweep killed at any moment leaves whole
rows and, at most, temp files (removed on the next open); a row damaged afterwards (a disk
error, a copy cut short) is reported and moved aside, and its case runs again. Resuming skips
the stored cases, so a case never has two rows. A directory whose manifest has another
fingerprint, or rows that are not cases of this sweep, is refused (`ForeignSweepError`), never
mixed.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import IO, Any

import pyarrow as pa
import pyarrow.parquet as pq

from biped9 import __version__
from biped9.outputs import TMP_PREFIX, write_atomic
from biped9.sim.trajectory import Trajectory
from biped9.sweep.case import SweepCase
from biped9.sweep.errors import ForeignSweepError, SweepBusyError, SweepError
from biped9.sweep.manifest import (
    MANIFEST,
    differences,
    fingerprints,
    manifest_of,
    read_manifest,
)
from biped9.sweep.row import row_schema, row_table
from biped9.sweep.verify import ROWS, DamagedRow, row_files, scan_rows

TRAJECTORIES = "trajectories"
DAMAGED = "damaged"


@dataclass(frozen=True)
class DirState:
    """What a sweep directory holds of a sweep (`check_dir`).

    Attributes:
        pending: the cases without a good stored row, in their order.
        damaged: the row files that cannot be used (their cases are pending).
    """

    pending: tuple[SweepCase, ...]
    damaged: tuple[DamagedRow, ...] = ()


class SweepStore:
    """The directory of one sweep, opened for writing (use `open_store`, a context manager).

    Attributes:
        out_dir: the directory.
        manifest: the manifest's content.
        state: what the directory held when it was opened (damaged rows moved aside).
    """

    def __init__(
        self, out_dir: Path, manifest: dict[str, Any], state: DirState, lock: IO[str]
    ) -> None:
        self.out_dir = out_dir
        self.manifest = manifest
        self.state = state
        self._lock = lock
        self.rows_dir = out_dir / ROWS
        self._schemas: dict[tuple[int, bool], pa.Schema] = {}

    # --- reading ---------------------------------------------------------------------------------
    def stored_ids(self) -> set[str]:
        """The ids of the cases whose rows are stored."""
        return stored_ids(self.out_dir)

    def pending(self, cases: Sequence[SweepCase]) -> list[SweepCase]:
        """The cases of ``cases`` that have no row yet, in their order."""
        done = self.stored_ids()
        return [case for case in cases if case.case_id not in done]

    # --- writing ---------------------------------------------------------------------------------
    def write_row(self, row: Mapping[str, Any], steps: int, stability: bool = False) -> Path:
        """Store one case's row atomically as ``rows/<case_id>.parquet`` (`row_schema`).

        Raises:
            OutputError: if it cannot be written (a full disk: the rows stored so far stay).
        """
        schema = self._schemas.setdefault((steps, stability), row_schema(steps, stability))
        table = row_table(dict(row), schema)
        return write_atomic(
            self.rows_dir / f"{row['case_id']}.parquet", lambda tmp: pq.write_table(table, tmp)
        )

    def write_trajectory(self, case_id: str, trajectory: Trajectory) -> Path:
        """Store a case's trajectory atomically as ``trajectories/<case_id>.npz``."""
        (self.out_dir / TRAJECTORIES).mkdir(exist_ok=True)
        return write_atomic(self.out_dir / TRAJECTORIES / f"{case_id}.npz", trajectory.save)

    def close(self) -> None:
        """Release the directory's lock."""
        self._lock.close()


def stored_ids(out_dir: str | Path) -> set[str]:
    """The ids of the cases whose row files are in ``out_dir`` (empty if none; not verified)."""
    return set(row_files(out_dir))


def _check_manifest(
    out_dir: Path, cases: Sequence[SweepCase], definition: Mapping[str, Any] | None
) -> dict[str, Any] | None:
    """Refuse a directory of another sweep, or rows of other cases; return its manifest."""
    new = manifest_of(cases, definition)
    old = read_manifest(out_dir)
    stored = stored_ids(out_dir)
    if old is None:
        if stored:
            raise ForeignSweepError(
                f"{out_dir / ROWS} holds rows but {out_dir} has no {MANIFEST}; refusing to "
                "mix them with this sweep"
            )
        return None
    if old.get("fingerprint") not in fingerprints(cases):
        what = differences(old.get("definition") or {}, new["definition"] or {})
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
    return old


def check_dir(
    out_dir: str | Path,
    cases: Sequence[SweepCase],
    definition: Mapping[str, Any] | None = None,
) -> DirState:
    """Check that ``out_dir`` is empty of sweeps or holds this one; verify its rows.

    Reads only: nothing is created or written, so a command can refuse a directory (or fail
    to reach its cluster) before it leaves anything behind.

    Args:
        out_dir: the sweep directory (need not exist).
        cases: every case of the sweep.
        definition: the sweep's definition (`SweepSpec.to_dict`), shown when refused.

    Returns:
        the pending cases (no row, or a damaged one) and the damaged row files.

    Raises:
        SweepError: for repeated case ids or an unreadable manifest.
        ForeignSweepError: if ``out_dir`` holds a different sweep, rows that are not cases of
            this one (by id, or by definition: level, controller, seed, ...), or rows without a
            manifest.
    """
    out_dir = Path(out_dir)
    manifest = _check_manifest(out_dir, cases, definition)
    if manifest is None:
        return DirState(tuple(cases))
    good, damaged = scan_rows(out_dir, cases, manifest["fingerprint"])
    return DirState(tuple(c for c in cases if c.case_id not in good), tuple(damaged))


def _set_aside(out_dir: Path, damaged: Sequence[DamagedRow]) -> None:
    """Move damaged row files to ``damaged/``, out of the rows (``pd.read_parquet(rows)``)."""
    if damaged:
        (out_dir / DAMAGED).mkdir(exist_ok=True)
    for row in damaged:
        os.replace(row.path, out_dir / DAMAGED / row.path.name)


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
        the store, locked against other writers until the context ends; its ``state`` says
        which rows were found damaged (and moved to ``damaged/``).

    Raises:
        SweepError: for repeated case ids, or a directory that cannot be created.
        ForeignSweepError: see `check_dir`.
        SweepBusyError: if another process is writing into ``out_dir``.
    """
    out_dir = Path(out_dir)
    _check_manifest(out_dir, cases, definition)  # before anything is made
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
        state = check_dir(out_dir, cases, definition)  # again, now that no one else writes
        _set_aside(out_dir, state.damaged)
        manifest = read_manifest(out_dir)
        if manifest is None:
            manifest = {
                **manifest_of(cases, definition),
                "biped9_version": __version__,
                "created": datetime.now(UTC).isoformat(timespec="seconds"),
            }
            text = json.dumps(manifest, indent=2, sort_keys=True) + "\n"
            write_atomic(out_dir / MANIFEST, lambda tmp: tmp.write_text(text))
        for folder in (ROWS, TRAJECTORIES):
            for stale in (out_dir / folder).glob(f"{TMP_PREFIX}*"):
                stale.unlink(missing_ok=True)  # cut short by a kill; its case runs again
        store = SweepStore(out_dir, manifest, state, lock)
    except BaseException:
        lock.close()
        raise
    try:
        yield store
    finally:
        store.close()
