"""What a controller derives from each nominal model, built on the model's first use."""

from __future__ import annotations

from collections.abc import Callable
from typing import Generic, TypeVar

from biped9.model import RigidBodyDynamics

T = TypeVar("T")


class PerModel(Generic[T]):
    """A cache of values derived from nominal models, one per model.

    Keyed by the identity of the model's ``pin.Model`` (the cache holds a reference to it, so the
    identity is never reused); a model must not be modified after it is first used.
    """

    def __init__(self) -> None:
        self._entries: dict[int, tuple[object, T]] = {}

    def get(self, model: RigidBodyDynamics, build: Callable[[RigidBodyDynamics], T]) -> T:
        """The value for ``model``; ``build(model)`` makes it on the first call for the model."""
        entry = self._entries.get(id(model.model))
        if entry is not None and entry[0] is model.model:
            return entry[1]
        value = build(model)
        self._entries[id(model.model)] = (model.model, value)
        return value

    def clear(self) -> None:
        """Forget every model."""
        self._entries.clear()
