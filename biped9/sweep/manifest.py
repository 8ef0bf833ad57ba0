"""A sweep's manifest: what sweep a directory holds (definition, number of cases, fingerprint).

The fingerprint is a hash of every case's definition: a directory whose manifest has another
fingerprint holds another sweep.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from biped9.sweep.case import LEGACY_DEFAULTS, LEGACY_VERSIONS, SweepCase
from biped9.sweep.errors import SweepError

#: Marks a biped9 sweep manifest.
FORMAT = "biped9-sweep-1"
MANIFEST = "manifest.json"


def fingerprint(cases: Iterable[SweepCase], without: tuple[str, ...] = ()) -> str:
    """A hash of the cases' definitions (sha256 of their canonical JSON, in case-id order).

    Args:
        cases: the cases.
        without: options left out of every definition (`fingerprints`).
    """
    data = sorted(
        ({k: v for k, v in c.to_dict().items() if k not in without} for c in cases),
        key=lambda c: c["case_id"],
    )
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def fingerprints(cases: Sequence[SweepCase]) -> set[str]:
    """Every fingerprint under which a version of biped9 may have stored these cases.

    Today's, and for each older version of a case's definition (`LEGACY_VERSIONS`) the
    fingerprint without the options it did not have yet, where every case has them at the
    value they stand for there (`LEGACY_DEFAULTS`): an old sweep resumes, and a sweep that uses
    a newer option never matches an old one.
    """
    found = {fingerprint(cases)}
    for missing in LEGACY_VERSIONS:
        if all(getattr(c, name) == LEGACY_DEFAULTS[name] for c in cases for name in missing):
            found.add(fingerprint(cases, missing))
    return found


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


def manifest_of(cases: Sequence[SweepCase], definition: Mapping[str, Any] | None) -> dict:
    """The manifest's content for ``cases`` (format, definition, number of cases, fingerprint).

    Raises:
        SweepError: for repeated case ids.
    """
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


def differences(old: Mapping[str, Any], new: Mapping[str, Any]) -> str:
    """What differs between two definitions: "steps 2 there, 1 here; ...".

    An option ``old`` lacks (stored before it existed) is its `LEGACY_DEFAULTS` value.
    """
    old = {**LEGACY_DEFAULTS, **old}
    keys = sorted(set(old) | set(new))
    diffs = [
        f"{k} {old.get(k)!r} there, {new.get(k)!r} here" for k in keys if old.get(k) != new.get(k)
    ]
    return "; ".join(diffs)
