"""The errors a sweep raises: bad cases, a directory that holds another sweep, a busy directory."""

from __future__ import annotations

from biped9.errors import Biped9Error


class SweepError(Biped9Error, ValueError):
    """A sweep cannot run as asked (bad case, bad grid, broken executor); the message says why."""


class ForeignSweepError(SweepError):
    """The output directory holds a different sweep's rows; its rows are never mixed with ours."""


class SweepBusyError(SweepError):
    """Another process is writing a sweep into the same directory."""
