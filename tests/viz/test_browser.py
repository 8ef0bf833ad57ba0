"""The exported page in real headless Chromium: the robot is drawn, and it moves.

Needs Debian's chromium at /usr/bin/chromium (``.ci/run`` installs it). Without it this test
fails, on purpose: a browser test that skips itself would let a broken export through.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from viz_helpers import Trajectory

from biped9.model import Robot
from biped9.viz import RobotScene, export_html, robot_pixels, screenshot_animation

pytestmark = [pytest.mark.browser, pytest.mark.slow]

#: Animation times of the screenshots [s]: left support, swing leg behind; right support, ahead.
TIMES_S = (0.5, 1.5)


@pytest.fixture(scope="module")
def shots(robot: Robot, demo: Trajectory, tmp_path_factory: pytest.TempPathFactory) -> list[bytes]:
    html = export_html(robot, *demo, tmp_path_factory.mktemp("page") / "demo.html", camera="fixed")
    return screenshot_animation(html, TIMES_S)


def test_the_robot_is_drawn(robot: Robot, shots: list[bytes]) -> None:
    materials = RobotScene(robot).materials
    for png in shots:
        pixels = robot_pixels(png, materials)
        assert set(pixels.counts) == {"left", "right"}  # the grey trunk cannot be told apart
        assert pixels.counts["left"] > 500, pixels.counts
        assert pixels.counts["right"] > 1000, pixels.counts
        assert pixels.mask.mean() < 0.1  # the robot, not a background of its colour


def test_the_robot_moves_between_the_two_times(robot: Robot, shots: list[bytes]) -> None:
    materials = RobotScene(robot).materials
    first, second = (robot_pixels(png, materials) for png in shots)
    dx, dy = second.centroid_px - first.centroid_px
    assert dx > 30, (dx, dy)  # forward (x) is to the right in the side view
    changed = first.mask ^ second.mask
    assert changed.sum() > 0.5 * min(first.mask.sum(), second.mask.sum())


def test_the_support_marks_are_drawn(shots: list[bytes]) -> None:
    green = {"support": np.array([0.17, 0.63, 0.17, 1.0])}
    for png in shots:
        assert robot_pixels(png, green).counts["support"] > 30


def test_screenshots_are_pngs_of_the_page_size(shots: list[bytes]) -> None:
    import io

    from PIL import Image

    for png in shots:
        with Image.open(io.BytesIO(png)) as image:
            assert image.format == "PNG" and image.size == (800, 600)


def test_no_browser_is_one_clear_error(tmp_path: Path) -> None:
    from biped9.viz import BrowserNotFoundError

    page = tmp_path / "x.html"
    page.write_text("<html></html>")
    with pytest.raises(BrowserNotFoundError, match=r"no Chromium at /nonexistent/chromium"):
        screenshot_animation(page, [0.0], chromium="/nonexistent/chromium")
