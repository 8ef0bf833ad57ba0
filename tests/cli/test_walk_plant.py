"""``biped9 walk --plant mujoco``: the MuJoCo plant from the command line (its walk stood in)."""

from __future__ import annotations

import importlib

import pytest
from cli_helpers import one_error_line
from walk_fakes import StandInWalk, fake_result

from biped9.cli.main import main
from biped9.mujoco.mjcf import MujocoSettings
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import WalkResult


class StandInMujocoWalk:
    """Replaces `walk_mujoco`: keeps the settings it was called with."""

    def __init__(self) -> None:
        self.settings: list[MujocoSettings] = []

    def __call__(
        self,
        config: WalkConfig,
        settings: MujocoSettings,
        progress: object = None,
        *,
        reference: object = None,
    ) -> WalkResult:
        self.settings.append(settings)
        return fake_result(config)


@pytest.fixture
def mujoco_walk(monkeypatch: pytest.MonkeyPatch) -> StandInMujocoWalk:
    fake = StandInMujocoWalk()
    monkeypatch.setattr("biped9.mujoco.plant_loop.walk_mujoco", fake)
    return fake


@pytest.mark.parametrize("stance", ["held", "free"])
def test_plant_mujoco_runs_the_mujoco_walk(
    stand_in_walk: StandInWalk,
    mujoco_walk: StandInMujocoWalk,
    capsys: pytest.CaptureFixture[str],
    stance: str,
) -> None:
    args = ["walk", "--steps", "2", "--no-progress", "--plant", "mujoco", "--friction", "0.6"]
    assert main([*args, "--stance", stance]) == 0
    assert stand_in_walk.calls == 0 and len(mujoco_walk.settings) == 1
    settings = mujoco_walk.settings[0]
    assert settings.stance == stance and settings.friction == 0.6
    assert "status: ok" in capsys.readouterr().out


def test_the_ideal_plant_is_the_default(
    stand_in_walk: StandInWalk, mujoco_walk: StandInMujocoWalk
) -> None:
    assert main(["walk", "--steps", "2", "--no-progress"]) == 0
    assert stand_in_walk.calls == 1 and mujoco_walk.settings == []


def test_plant_mujoco_without_mujoco_is_one_line(
    stand_in_walk: StandInWalk,
    mujoco_walk: StandInMujocoWalk,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    real = importlib.import_module

    def no_mujoco(name: str, *args: object) -> object:
        if name == "mujoco":
            raise ImportError("No module named 'mujoco'")
        return real(name, *args)

    monkeypatch.setattr(importlib, "import_module", no_mujoco)
    assert main(["walk", "--steps", "2", "--no-progress", "--plant", "mujoco"]) == 2
    one_error_line(capsys.readouterr().err, "pip install biped9[mujoco]")
    assert mujoco_walk.settings == [] and stand_in_walk.calls == 0


def test_a_stance_on_the_ideal_plant_is_refused(
    stand_in_walk: StandInWalk, capsys: pytest.CaptureFixture[str]
) -> None:
    """Before the walk, so before its progress bar: one line on stderr."""
    assert main(["walk", "--steps", "2", "--stance", "free"]) == 2
    one_error_line(capsys.readouterr().err, "the stance 'free' is the MuJoCo floor's")
    assert stand_in_walk.calls == 0
