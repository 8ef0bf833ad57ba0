"""Sweep fixtures: small grids, threads, and the stand-in walk of `sweep_helpers`."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor

import pytest
from sweep_helpers import FakeWalk

from biped9.sweep import SweepSpec


@pytest.fixture
def fake_walk(monkeypatch: pytest.MonkeyPatch) -> FakeWalk:
    """Replace the walk that `biped9.sweep.row` runs by a `FakeWalk` (this process only)."""
    fake = FakeWalk()
    monkeypatch.setattr("biped9.sweep.row.walk_on", fake)
    return fake


@pytest.fixture
def threads() -> Iterator[ThreadPoolExecutor]:
    with ThreadPoolExecutor(max_workers=3) as pool:
        yield pool


@pytest.fixture
def small_spec() -> SweepSpec:
    """2 levels x 2 samples x 2 controllers, 2 steps: 8 cases."""
    return SweepSpec(levels=(0.45, 2.0), controllers=("smc", "pd"), samples=2, steps=2)


@pytest.fixture
def cli_on_threads(monkeypatch: pytest.MonkeyPatch, fake_walk: FakeWalk) -> FakeWalk:
    """``biped9 sweep`` runs its cases on threads of this process, with the stand-in walk."""

    @contextlib.contextmanager
    def start_executor(kind: str, value: object) -> Iterator[tuple[ThreadPoolExecutor, str]]:
        with ThreadPoolExecutor(max_workers=2) as pool:
            yield pool, "test threads"

    monkeypatch.setattr("biped9.cli.sweep_command.start_executor", start_executor)
    return fake_walk
