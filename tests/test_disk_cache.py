"""The disk cache (walking references, URDFs): a value comes back only if intact and current."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

import biped9
from biped9 import disk_cache
from biped9.disk_cache import cache_dir, cache_key, cached_on_disk


@dataclass(frozen=True)
class Value:
    """A stand-in for a built reference (building the real one takes seconds)."""

    x: np.ndarray


class Builder:
    """Counts its builds; each build is a new value."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self) -> Value:
        self.calls += 1
        return Value(np.arange(5.0) * self.calls)


def the_file(directory: Path) -> Path:
    (path,) = directory.glob("walking-reference-*.pickle")
    return path


def test_a_second_call_reads_the_stored_value(tmp_path: Path) -> None:
    build = Builder()
    first = cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    second = cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    assert build.calls == 1
    np.testing.assert_array_equal(second.x, first.x)
    assert second is not first  # it came from the disk


def test_other_arguments_are_another_entry(tmp_path: Path) -> None:
    build = Builder()
    cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    other = cached_on_disk("walking-reference", ("b",), build, Value, tmp_path)
    assert build.calls == 2
    np.testing.assert_array_equal(other.x, np.arange(5.0) * 2)


@pytest.mark.parametrize(
    "damage",
    [
        lambda blob: blob[: len(blob) // 2],  # truncated
        lambda blob: blob[:-3] + bytes(b ^ 0xFF for b in blob[-3:]),  # flipped bytes
        lambda blob: b"",  # empty
        lambda blob: b"not a cache file",
    ],
)
def test_a_damaged_file_is_rebuilt_and_rewritten(tmp_path: Path, damage) -> None:  # type: ignore[no-untyped-def]
    build = Builder()
    cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    path = the_file(tmp_path)
    path.write_bytes(damage(path.read_bytes()))
    rebuilt = cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    assert build.calls == 2
    np.testing.assert_array_equal(rebuilt.x, np.arange(5.0) * 2)
    again = cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    assert build.calls == 2  # the rewritten file is intact
    np.testing.assert_array_equal(again.x, rebuilt.x)


def test_an_intact_file_of_another_type_is_rebuilt(tmp_path: Path) -> None:
    cached_on_disk("walking-reference", ("a",), lambda: {"x": 1}, dict, tmp_path)
    build = Builder()
    value = cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    assert build.calls == 1 and isinstance(value, Value)


def test_another_version_or_source_is_a_stale_entry(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    build = Builder()
    cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    key = cache_key("walking-reference", "a")
    monkeypatch.setattr(biped9, "__version__", biped9.__version__ + ".post1")
    assert cache_key("walking-reference", "a") != key
    cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    assert build.calls == 2
    monkeypatch.undo()
    monkeypatch.setattr(disk_cache, "source_digest", lambda: "edited source")
    assert cache_key("walking-reference", "a") != key
    cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    assert build.calls == 3


def test_a_file_holding_another_key_is_not_trusted(tmp_path: Path) -> None:
    build = Builder()
    cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    a_file = the_file(tmp_path)
    blob = a_file.read_bytes()
    a_file.unlink()
    cached_on_disk("walking-reference", ("b",), build, Value, tmp_path)
    the_file(tmp_path).write_bytes(blob)  # "b"'s name, "a"'s content
    value = cached_on_disk("walking-reference", ("b",), build, Value, tmp_path)
    assert build.calls == 3
    np.testing.assert_array_equal(value.x, np.arange(5.0) * 3)


def test_an_unwritable_directory_only_costs_the_rebuild(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("a file where the directory would be")
    build = Builder()
    for _ in range(2):
        value = cached_on_disk("walking-reference", ("a",), build, Value, blocker / "cache")
    assert build.calls == 2
    np.testing.assert_array_equal(value.x, np.arange(5.0) * 2)


def test_the_directory_follows_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("BIPED9_CACHE_DIR", "/some/where")
    assert cache_dir() == Path("/some/where")
    monkeypatch.setenv("BIPED9_CACHE_DIR", "off")
    assert cache_dir() is None
    build = Builder()
    cached_on_disk("walking-reference", ("a",), build, Value)
    cached_on_disk("walking-reference", ("a",), build, Value)
    assert build.calls == 2
    monkeypatch.delenv("BIPED9_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", "/xdg")
    assert cache_dir() == Path("/xdg/biped9")


def test_only_the_most_recently_used_entries_are_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(disk_cache, "MAX_ENTRIES", 3)
    build = Builder()
    for part in "abc":
        cached_on_disk("walking-reference", (part,), build, Value, tmp_path)
    old = sorted(tmp_path.glob("*.pickle"), key=lambda p: p.stat().st_mtime)
    os.utime(old[0], (1.0, 1.0))  # "a" unused for long
    os.utime(old[1], (2.0, 2.0))
    cached_on_disk("walking-reference", ("b",), build, Value, tmp_path)  # a hit: "b" is fresh
    cached_on_disk("walking-reference", ("d",), build, Value, tmp_path)  # a 4th: "a" goes
    assert len(list(tmp_path.glob("*.pickle"))) == 3
    calls = build.calls
    cached_on_disk("walking-reference", ("b",), build, Value, tmp_path)
    assert build.calls == calls  # kept
    cached_on_disk("walking-reference", ("a",), build, Value, tmp_path)
    assert build.calls == calls + 1  # pruned, so rebuilt
