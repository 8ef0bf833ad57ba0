"""The per-model cache of what a controller derives from a nominal model."""

from __future__ import annotations

from biped9.control import PerModel
from biped9.model import RigidBodyDynamics


def test_per_model_cache_is_keyed_by_the_model(
    kick: RigidBodyDynamics, foot_flat: RigidBodyDynamics
) -> None:
    built: list[int] = []
    cache: PerModel[int] = PerModel()

    def build(model: RigidBodyDynamics) -> int:
        built.append(model.nv)
        return model.nv

    assert cache.get(kick, build) == 8
    assert cache.get(foot_flat, build) == 7
    assert cache.get(kick, build) == 8
    assert cache.get(RigidBodyDynamics(kick.model), build) == 8  # same pin.Model: same entry
    assert built == [8, 7]
    cache.clear()
    cache.get(kick, build)
    assert built == [8, 7, 8]
