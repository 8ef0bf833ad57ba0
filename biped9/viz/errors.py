"""The errors of the viewer, the animation and the browser screenshots."""

from __future__ import annotations

from biped9.errors import Biped9Error


class ViewerError(Biped9Error, RuntimeError):
    """The meshcat server could not start, bind its port, or answer; the message says why."""


class TrajectoryError(Biped9Error, ValueError):
    """A trajectory to animate is not usable (times not increasing, values not finite, ...)."""


class BrowserNotFoundError(Biped9Error, FileNotFoundError):
    """No Chromium executable where the screenshots expect one; the message says what to install."""
