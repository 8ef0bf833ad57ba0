"""The experiments' walks on threads of this process, with the stand-in walk."""

from __future__ import annotations

import pytest
from walk_fakes import StandInWalk


@pytest.fixture
def stand_in_walk(monkeypatch: pytest.MonkeyPatch) -> StandInWalk:
    """`biped9.experiments.paper` walks a `StandInWalk`, on threads (its default pool)."""
    from concurrent.futures import ThreadPoolExecutor

    fake = StandInWalk(ticks=50)
    monkeypatch.setattr("biped9.experiments.paper.walk", fake)
    monkeypatch.setattr("biped9.experiments.paper.ProcessPoolExecutor", ThreadPoolExecutor)
    return fake
