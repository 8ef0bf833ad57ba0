"""Fixtures of the command tests: a stand-in walk, file systems that refuse writes."""

from __future__ import annotations

import dataclasses
import os
import subprocess
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from walk_fakes import fake_result, fake_trajectory

from biped9.sim.config import WalkConfig
from biped9.sim.simulator import WalkResult


@dataclasses.dataclass
class StandInWalk:
    """Replaces `walk` in ``biped9 walk``: counts its calls, reports progress, fails on request.

    Attributes:
        status: the status of the run it returns.
        ticks: trajectory samples (random, so that the file does not compress away).
        error: raised instead of returning, if set.
    """

    status: str = "ok"
    ticks: int = 3
    error: BaseException | None = None
    calls: int = 0

    def __call__(
        self, config: WalkConfig, progress: Callable[[float], None] | None = None
    ) -> WalkResult:
        self.calls += 1
        if self.error is not None:
            raise self.error
        result = fake_result(config)
        if progress is not None:
            for k in range(11):
                progress(0.2 * k)
        metrics = dataclasses.replace(
            result.metrics, status=self.status, reason="" if self.status == "ok" else "it fell"
        )
        trajectory = None
        if config.record:
            rng = np.random.default_rng(0)
            base = fake_trajectory(self.ticks)
            trajectory = dataclasses.replace(
                base,
                joints=rng.normal(size=base.joints.shape),
                q_world=np.tile(np.r_[0.0, 0.0, 0.0, np.zeros(8)], (self.ticks, 1)),
            )
        return WalkResult(metrics, trajectory)


@pytest.fixture
def stand_in_walk(monkeypatch: pytest.MonkeyPatch) -> StandInWalk:
    """``biped9 walk`` runs a `StandInWalk` (this process only)."""
    fake = StandInWalk()
    monkeypatch.setattr("biped9.cli.walk_command.walk", fake)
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
