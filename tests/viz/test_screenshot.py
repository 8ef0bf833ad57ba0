"""Finding the robot's colours in an image (no browser needed)."""

from __future__ import annotations

import colorsys
import io

import numpy as np
import pytest
from PIL import Image

from biped9.viz import robot_pixels
from biped9.viz.screenshot import _rgb_to_hsv

MATERIALS = {
    "left": np.array([0.85, 0.33, 0.10, 1.0]),
    "right": np.array([0.00, 0.45, 0.74, 1.0]),
    "trunk": np.array([0.5, 0.5, 0.5, 1.0]),
}


def test_hsv_matches_colorsys() -> None:
    rgb = np.random.default_rng(1).uniform(size=(50, 3))
    rgb[0] = [0.2, 0.2, 0.2]  # grey
    rgb[1] = [0.0, 0.0, 0.0]
    expected = np.array([colorsys.rgb_to_hsv(*c) for c in rgb])
    np.testing.assert_allclose(_rgb_to_hsv(rgb), expected, atol=1e-12)


def _image() -> np.ndarray:
    img = np.full((40, 60, 3), 230, dtype=np.uint8)  # light grey background
    img[5:15, 10:20] = (np.array([0.85, 0.33, 0.10]) * 255 * 0.6).astype(np.uint8)  # shaded
    img[20:30, 40:50] = (np.array([0.0, 0.45, 0.74]) * 255).astype(np.uint8)
    img[30:35, 0:5] = 128  # the grey trunk: not counted
    return img


def test_counts_and_centroid() -> None:
    pixels = robot_pixels(_image(), MATERIALS)
    assert pixels.counts == {"left": 100, "right": 100}
    np.testing.assert_allclose(pixels.centroid_px, [(14.5 + 44.5) / 2, (9.5 + 24.5) / 2])
    assert pixels.mask.sum() == 200


def test_png_bytes() -> None:
    buffer = io.BytesIO()
    Image.fromarray(_image()).save(buffer, format="PNG")
    assert robot_pixels(buffer.getvalue(), MATERIALS).counts == {"left": 100, "right": 100}


def test_nothing_found() -> None:
    pixels = robot_pixels(np.full((10, 10, 4), 255, dtype=np.uint8), MATERIALS)
    assert pixels.counts == {"left": 0, "right": 0}
    assert np.isnan(pixels.centroid_px).all()


def test_save_screenshots_checks_lengths(tmp_path: object) -> None:
    from biped9.errors import ParameterError
    from biped9.viz import save_screenshots

    with pytest.raises(ParameterError, match="2 times but 1 output paths"):
        save_screenshots("x.html", [0.0, 1.0], ["a.png"])
