"""Fixtures of the command tests: a stand-in walk, file systems that refuse writes."""

from __future__ import annotations

import os
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest
from walk_fakes import StandInWalk


@pytest.fixture
def stand_in_walk(monkeypatch: pytest.MonkeyPatch) -> StandInWalk:
    """``biped9 walk`` runs a `StandInWalk` (this process only)."""
    fake = StandInWalk()
    monkeypatch.setattr("biped9.sim.plants.walk", fake)
    return fake


def _mount_tmpfs(where: Path, options: str) -> None:
    result = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)],
        capture_output=True,
        text=True,
        check=False,
    )
    if result.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({result.stderr.strip()})")


@pytest.fixture
def small_disk(tmp_path: Path) -> Iterator[Path]:
    """A real file system of 256 KiB (a tmpfs; root only, skipped elsewhere)."""
    where = tmp_path / "small-disk"
    where.mkdir()
    _mount_tmpfs(where, "size=256k")
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], check=False)


@pytest.fixture
def read_only_dir(tmp_path: Path) -> Iterator[Path]:
    """A directory nobody may write into: a read-only tmpfs for root, else mode 0555."""
    where = tmp_path / "read-only"
    where.mkdir()
    if os.geteuid() != 0:
        where.chmod(0o555)
        yield where
        where.chmod(0o755)
        return
    _mount_tmpfs(where, "ro,size=64k")
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], check=False)
