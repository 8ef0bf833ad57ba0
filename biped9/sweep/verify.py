"""A sweep's stored rows read back verified: each row file whole, and the row of its own case.

A row file is verified when it is read: it must parse as Parquet, hold one row with the case's
columns and a status, be named after its ``case_id``, and describe the very case of this sweep
with that id (level, controller, sample, seed, box, draw, symmetric, mismatch, factors, steps,
dt_control, settings, plant; a row stored before the ``plant`` column was on the ideal plant). A
file that fails the first checks is damaged (`DamagedRow`: a sweep re-runs its case); a whole
row of another case, e.g. of another sweep whose manifest was swapped in, is refused
(`ForeignSweepError`), never mixed.

``results.parquet`` is a copy of the verified rows, never trusted over them: it records the
SHA-256 of every row file it was built from and the fingerprint of the cases they were verified
against. A row file whose bytes still hash to its recorded digest was verified before and is
taken from the copy without being parsed again; every other row is parsed and verified.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from biped9.errors import OutputError
from biped9.outputs import TMP_PREFIX, write_atomic
from biped9.sweep.case import SweepCase
from biped9.sweep.errors import ForeignSweepError, SweepError
from biped9.sweep.manifest import read_manifest
from biped9.sweep.row import CASE_COLUMNS, LEGACY_CASE_VALUES, case_columns
from biped9.sweep.spec import SweepSpec

ROWS = "rows"
#: All the rows in one file, a copy of ``rows/`` that `load_rows` keeps up to date.
RESULTS = "results.parquet"
#: Where results.parquet records what it was built from.
_DIGESTS = b"biped9.row_digests"
_FINGERPRINT = b"biped9.fingerprint"
#: What every row holds whatever the version that wrote it: its case and its status.
_REQUIRED = (*(c for c in CASE_COLUMNS if c not in LEGACY_CASE_VALUES), "status")


@dataclass(frozen=True)
class DamagedRow:
    """A row file that cannot be used: unreadable, cut short, or not one row of the sweep's.

    Attributes:
        case_id: the case it is the row of (its file name).
        path: the file.
        why: what is wrong with it, for the user.
    """

    case_id: str
    path: Path
    why: str


class DamagedRowError(SweepError):
    """A row file that `read_row` cannot use; ``damaged`` says which and why."""

    def __init__(self, damaged: DamagedRow) -> None:
        super().__init__(
            f"{damaged.path} is damaged ({damaged.why}); run the sweep again to re-run its case"
        )
        self.damaged = damaged


def row_files(out_dir: str | Path) -> dict[str, Path]:
    """The stored row files of the sweep in ``out_dir`` by case id (not the temp files)."""
    rows = Path(out_dir) / ROWS
    if not rows.is_dir():
        return {}
    return {p.stem: p for p in sorted(rows.glob("*.parquet")) if not p.name.startswith(TMP_PREFIX)}


def digest(path: Path) -> str:
    """The SHA-256 of a file's bytes, hex."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _same(stored: Any, expected: Any) -> bool:
    if isinstance(expected, float) and math.isnan(expected):
        return isinstance(stored, float) and math.isnan(stored)
    return bool(stored == expected)


def read_row(path: Path, case: SweepCase | None = None) -> pa.Table:
    """The one-row table of a row file, verified (see the module docstring).

    Args:
        path: ``rows/<case_id>.parquet``.
        case: the case it must be the row of (None: only its own consistency is checked).

    Raises:
        DamagedRowError: for a file that cannot be read, is cut short, or is not one row named
            after its case id with the row columns.
        ForeignSweepError: for the whole row of another case than ``case``.
    """

    def damaged(why: str) -> DamagedRowError:
        return DamagedRowError(DamagedRow(path.stem, path, why))

    try:
        table = pq.read_table(path)
    except (OSError, pa.ArrowException) as error:
        raise damaged(f"unreadable: {type(error).__name__}: {error}") from None
    if table.num_rows != 1 or "case_id" not in table.column_names:
        raise damaged(f"{table.num_rows} rows, expected one row of a case")
    row = table.to_pylist()[0]
    if row["case_id"] != path.stem:
        raise damaged(f"it holds the row of case {row['case_id']!r}")
    # the columns that say which case it is and what came of it; the others may differ between
    # versions of biped9 (a new figure) and are stacked as nulls
    missing = [name for name in _REQUIRED if name not in row]
    if missing:
        raise damaged(f"not a sweep row: no {', '.join(missing)}")
    if case is not None:
        expected = case_columns(case)
        row = {**LEGACY_CASE_VALUES, **row}
        differ = [k for k, value in expected.items() if not _same(row[k], value)]
        if differ:
            what = ", ".join(f"{k} {row[k]!r} there, {expected[k]!r} here" for k in differ[:3])
            raise ForeignSweepError(
                f"{path} is the row of another sweep's case {case.case_id} ({what}); "
                "refusing to mix them: use another output directory, or delete this one"
            )
    return table


def _recorded(results: Path) -> tuple[dict[str, str], str | None]:
    """The row digests and the fingerprint results.parquet records ({}, None if it cannot)."""
    with contextlib.suppress(OSError, pa.ArrowException, ValueError, TypeError):
        metadata = pq.read_schema(results).metadata or {}
        digests = json.loads(metadata[_DIGESTS])
        fingerprint = metadata[_FINGERPRINT].decode()
        if isinstance(digests, dict):
            return digests, fingerprint
    return {}, None


def scan_rows(
    out_dir: str | Path, cases: Sequence[SweepCase], fingerprint: str
) -> tuple[dict[str, str], list[DamagedRow]]:
    """Verify the stored rows of ``cases``: the good ones by digest, and the damaged ones.

    Args:
        out_dir: the sweep directory.
        cases: the sweep's cases; a stored row must be of one of them (checked by the caller).
        fingerprint: the fingerprint of ``cases`` (a copy built for other cases is not used).

    Returns:
        (case id -> digest of its good row file, the damaged row files).

    Raises:
        ForeignSweepError: for a row of another sweep's case.
    """
    by_id = {case.case_id: case for case in cases}
    recorded, built_for = _recorded(Path(out_dir) / RESULTS)
    trusted = recorded if built_for == fingerprint else {}
    good: dict[str, str] = {}
    damaged: list[DamagedRow] = []
    for case_id, path in row_files(out_dir).items():
        try:
            hashed = digest(path)
            if trusted.get(case_id) != hashed:
                read_row(path, by_id.get(case_id))
        except DamagedRowError as error:
            damaged.append(error.damaged)
            continue
        except OSError as error:
            damaged.append(DamagedRow(case_id, path, f"unreadable: {error.strerror or error}"))
            continue
        good[case_id] = hashed
    return good, damaged


def load_rows(
    out_dir: str | Path,
    cases: Sequence[SweepCase] | None = None,
    fingerprint: str | None = None,
) -> pd.DataFrame:
    """Every stored row of the sweep in ``out_dir``, verified, as a DataFrame sorted by case id.

    Rows whose files are unchanged since ``results.parquet`` was built come from it; the others
    are read and verified, and the copy is rewritten (when the directory can be written).

    Args:
        out_dir: the sweep directory.
        cases: the sweep's cases to verify the rows against (default: those of the manifest's
            definition, when it has one; else each row is only checked on its own).
        fingerprint: the fingerprint of ``cases`` (default: the manifest's).

    Raises:
        SweepError: if ``out_dir`` holds no sweep rows, or a damaged row (run the sweep again:
            it re-runs that case).
        ForeignSweepError: for a row of another sweep's case.
    """
    out_dir = Path(out_dir)
    files = row_files(out_dir)
    if not files:
        raise SweepError(f"no sweep rows in {out_dir / ROWS}")
    manifest = read_manifest(out_dir) or {}
    if cases is None and manifest.get("definition") is not None:
        cases = SweepSpec.from_dict(manifest["definition"]).cases()
    fingerprint = fingerprint or manifest.get("fingerprint") or ""
    by_id: Mapping[str, SweepCase] = {c.case_id: c for c in cases} if cases is not None else {}
    results = out_dir / RESULTS
    recorded, built_for = _recorded(results)
    trusted = recorded if built_for == fingerprint else {}
    digests = {case_id: digest(path) for case_id, path in files.items()}
    reuse = {case_id for case_id, d in digests.items() if trusted.get(case_id) == d}
    old = None
    if reuse:
        with contextlib.suppress(OSError, pa.ArrowException):
            old = pq.read_table(results)
    if old is not None and reuse == set(digests) and old.num_rows == len(digests):
        return old.to_pandas()
    parts = []
    if old is not None:
        keep = [case_id in reuse for case_id in old.column("case_id").to_pylist()]
        if sum(keep) == len(reuse):  # else the copy does not hold what it records: read all
            parts.append(old.filter(pa.array(keep)))
        else:
            reuse = set()
    else:
        reuse = set()
    parts += [read_row(files[i], by_id.get(i)) for i in sorted(set(files) - reuse)]
    table = pa.concat_tables(parts, promote_options="default").sort_by("case_id")
    metadata = {_DIGESTS: json.dumps(digests, sort_keys=True), _FINGERPRINT: fingerprint}
    table = table.replace_schema_metadata(metadata)
    with contextlib.suppress(OutputError):  # a read-only directory still reads
        write_atomic(results, lambda tmp: pq.write_table(table, tmp))
    return table.to_pandas()
