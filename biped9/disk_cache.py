"""Values that take long to build, on disk: built once per machine, rebuilt when anything changes.

Synthesizing a walk's nominal references takes seconds (and generating a robot's URDF needs
yourdfpy, whose import takes seconds); `biped9 walk` and every sweep worker need the same ones.
`cached_on_disk` keeps a built value in a file named by a SHA-256 key of everything the value
depends on: the caller's arguments (the robot's parameters, the pattern, ...),
biped9's version and the SHA-256 of biped9's own source files (any change to the code that
builds the references makes a new key). The file holds a magic string, the key again, the
SHA-256 of the payload and the payload (a pickle). It is used only if all three match and the
payload is of the expected type; anything else (missing, truncated, damaged, written by other
code) is rebuilt and written again, atomically (a reader never sees half a file).

Each kind of value keeps at most `MAX_ENTRIES` files, the least recently used go first (a
sweep's thousand perturbed robots would otherwise leave a thousand URDFs behind).

The directory is ``$BIPED9_CACHE_DIR``, else ``$XDG_CACHE_HOME/biped9``, else
``~/.cache/biped9``; ``BIPED9_CACHE_DIR=off`` turns the disk cache off. A directory that
cannot be written only costs the rebuild. The checksum detects damage, not malice: the cache
directory is the user's own, like their Python packages.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import os
import pickle
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import biped9
from biped9.errors import OutputError
from biped9.outputs import write_atomic

T = TypeVar("T")

MAGIC = b"biped9-cache-1\n"
#: Files kept per kind of value ("walking-reference", "urdf").
MAX_ENTRIES = 64
_DIGEST = hashlib.sha256().digest_size


def cache_dir() -> Path | None:
    """The cache directory (module doc), or None when the disk cache is off."""
    configured = os.environ.get("BIPED9_CACHE_DIR")
    if configured == "off":
        return None
    if configured:
        return Path(configured)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "biped9"


@functools.cache
def source_digest() -> str:
    """SHA-256 of biped9's source files (their paths and contents), computed once per process."""
    root = Path(biped9.__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*")):
        if path.is_file() and path.suffix in (".py", ".toml"):
            digest.update(str(path.relative_to(root)).encode())
            digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


def cache_key(*parts: str) -> str:
    """The key of a value built from ``parts`` by this version and source of biped9."""
    digest = hashlib.sha256()
    for part in (biped9.__version__, source_digest(), *parts):
        digest.update(part.encode())
        digest.update(b"\0")
    return digest.hexdigest()


def _load(path: Path, key: str, kind: type[T]) -> T | None:
    """The value in ``path`` if it is intact and holds ``key``'s value of type ``kind``."""
    try:
        blob = path.read_bytes()
    except OSError:
        return None
    head = len(MAGIC) + len(key) + _DIGEST
    if blob[: len(MAGIC)] != MAGIC or blob[len(MAGIC) : len(MAGIC) + len(key)] != key.encode():
        return None
    payload = blob[head:]
    if hashlib.sha256(payload).digest() != blob[head - _DIGEST : head]:
        return None
    try:
        value = pickle.loads(payload)
    except Exception:  # an intact file of other code: rebuilt, whatever it raised
        return None
    return value if isinstance(value, kind) else None


def _store(path: Path, key: str, value: object) -> None:
    payload = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
    blob = MAGIC + key.encode() + hashlib.sha256(payload).digest() + payload
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, lambda temp: temp.write_bytes(blob))
    except (OSError, OutputError):
        pass  # a cache that cannot be written costs the next rebuild, nothing else


def cached_on_disk(
    name: str,
    parts: tuple[str, ...],
    build: Callable[[], T],
    kind: type[T],
    directory: Path | None = None,
) -> T:
    """``build()``, or the value a previous call with the same key stored (module doc).

    Args:
        name: the kind of value, the start of the file's name ("walking-reference").
        parts: everything the value depends on besides biped9's version and source, as strings
            (e.g. reprs of frozen dataclasses).
        build: makes the value (picklable).
        kind: its type: a stored value of another type is rebuilt.
        directory: the cache directory (default: `cache_dir`).
    """
    directory = directory if directory is not None else cache_dir()
    if directory is None:
        return build()
    key = cache_key(name, *parts)
    path = directory / f"{name}-{key[:32]}.pickle"
    value = _load(path, key, kind)
    if value is None:
        value = build()
        _store(path, key, value)
        _prune(directory, name)
    else:
        with contextlib.suppress(OSError):
            path.touch()  # recently used: pruned last
    return value


def _prune(directory: Path, name: str) -> None:
    """Remove the least recently used files of ``name`` beyond `MAX_ENTRIES`."""
    try:
        files = sorted(directory.glob(f"{name}-*.pickle"), key=lambda p: p.stat().st_mtime)
    except OSError:  # a file another process removed meanwhile: prune next time
        return
    for stale in files[: max(0, len(files) - MAX_ENTRIES)]:
        with contextlib.suppress(OSError):
            stale.unlink()
