"""See it walk: meshcat animation of a trajectory, live (loopback server) or as standalone HTML.

Needs the ``viz`` extra (meshcat): ``pip install biped9[viz]``; the browser screenshots need
Playwright (``dev`` extra) and a Chromium.

Example:
    >>> from biped9.model import Robot
    >>> from biped9.viz import Viewer, animate, export_html
    >>> robot = Robot()
    >>> export_html(robot, t, q_world, support, "walk.html")  # doctest: +SKIP
    >>> with Viewer() as viewer:  # doctest: +SKIP
    ...     animate(robot, t, q_world, support, viewer=viewer)
    ...     print(viewer.url)
    ...     viewer.serve_forever()  # until Ctrl-C
"""

from biped9.viz.animation import animate, animation_html, draw_animation, export_html
from biped9.viz.demo import demo_trajectory
from biped9.viz.errors import BrowserNotFoundError, TrajectoryError, ViewerError
from biped9.viz.playback import Playback, check_trajectory, resample
from biped9.viz.scene import RobotScene
from biped9.viz.screenshot import RobotPixels, robot_pixels, save_screenshots, screenshot_animation
from biped9.viz.viewer import Viewer

__all__ = [
    "BrowserNotFoundError",
    "Playback",
    "RobotPixels",
    "RobotScene",
    "TrajectoryError",
    "Viewer",
    "ViewerError",
    "animate",
    "animation_html",
    "check_trajectory",
    "demo_trajectory",
    "draw_animation",
    "export_html",
    "resample",
    "robot_pixels",
    "save_screenshots",
    "screenshot_animation",
]
