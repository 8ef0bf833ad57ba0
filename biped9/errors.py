"""The exceptions biped9 raises: one root, with subclasses that say what went wrong."""

from __future__ import annotations


class Biped9Error(Exception):
    """Root of every error biped9 raises on purpose."""


class ParameterError(Biped9Error, ValueError):
    """A parameter file or value is invalid; the message names the link and field."""


class ShapeError(Biped9Error, ValueError):
    """An array has the wrong shape; the message gives the expected and actual shapes."""


class UnknownNameError(Biped9Error, KeyError):
    """An unknown name (frame, side, phase, controller, ...); the message lists the valid ones."""

    def __init__(self, kind: str, name: str, valid: list[str] | tuple[str, ...]) -> None:
        self.kind = kind
        self.name = name
        self.valid = tuple(valid)
        super().__init__(f"unknown {kind} {name!r}; {kind}s are: {', '.join(self.valid)}")

    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0])


class OutputError(Biped9Error):
    """An output file or directory cannot be written; the message names the path and why."""


class MissingDependencyError(Biped9Error, ImportError):
    """An optional dependency is not installed; the message says what to install."""


def check_shape(name: str, array: object, shape: tuple[int, ...]) -> None:
    """Raise `ShapeError` unless ``array`` has exactly ``shape``.

    Args:
        name: what the array is, for the message ("q", "v").
        array: the array to check (anything with a ``shape``).
        shape: the expected shape.

    Raises:
        ShapeError: "expected q of shape (8,), got (7,)".
    """
    actual = getattr(array, "shape", None)
    if actual != shape:
        raise ShapeError(f"expected {name} of shape {shape}, got {actual}")
