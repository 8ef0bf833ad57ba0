"""Shared fixtures: the nominal robot (built once per session) and its parameters."""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Iterator

import matplotlib
import pytest
from walk_fakes import StandInWalk

from biped9.model import Robot, RobotParameters, nominal_parameters

matplotlib.use("Agg")  # tests never open a window

#: Fixtures that synthesize the nominal walking references (~17 s of CPU, once a run): a test
#: that needs one is slow.
REFERENCE_FIXTURES = {"walking", "touchdowns"}


@pytest.fixture(scope="session", autouse=True)
def _own_disk_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """The run's own disk cache (`biped9.disk_cache`): tests neither read nor fill the user's."""
    before = os.environ.get("BIPED9_CACHE_DIR")
    os.environ["BIPED9_CACHE_DIR"] = str(tmp_path_factory.mktemp("biped9-cache"))
    yield
    if before is None:
        del os.environ["BIPED9_CACHE_DIR"]
    else:
        os.environ["BIPED9_CACHE_DIR"] = before


@pytest.fixture(scope="session")
def robot() -> Robot:
    """The paper's Table I robot; its models are built on first use and shared."""
    return Robot()


@pytest.fixture(scope="session")
def nominal() -> RobotParameters:
    """The paper's Table I parameters."""
    return nominal_parameters()


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark slow every test that needs the synthesized walking references."""
    for item in items:
        if REFERENCE_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)


@pytest.fixture
def stand_in_experiments(monkeypatch: pytest.MonkeyPatch) -> StandInWalk:
    """The paper's experiments walk a `StandInWalk`, on threads (their default process pool)."""
    from concurrent.futures import ThreadPoolExecutor

    fake = StandInWalk(ticks=50)
    monkeypatch.setattr("biped9.sim.plants.walk", fake)

    def on_mujoco(config, settings, progress=None, *, reference=None):  # type: ignore[no-untyped-def]
        fake.plants.append("mujoco")
        result = fake(config, progress)
        if fake.mujoco_status is None:
            return result
        status = fake.mujoco_status(config)
        return dataclasses.replace(
            result, metrics=dataclasses.replace(result.metrics, status=status)
        )

    monkeypatch.setattr("biped9.mujoco.plant_loop.walk_mujoco", on_mujoco)
    monkeypatch.setattr("biped9.experiments.paper.ProcessPoolExecutor", ThreadPoolExecutor)
    return fake
