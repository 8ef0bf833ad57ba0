"""Screenshots of an exported animation at chosen times, in real headless Chromium.

Shared by the browser test and ``scripts/make_animation_screenshots.py`` (the figures in
``docs/figures``). Chromium is Debian's ``chromium`` package, driven by Playwright for Python
(never ``playwright install``): the page is opened by ``file://``, every scene command of the
file is awaited, then meshcat's animator is paused and seeked from JavaScript
(``viewer.animator.pause(); viewer.animator.seek(t); viewer.render()``) for each time.

`robot_pixels` finds the robot in a screenshot by its materials' colours (hue and saturation,
which the lighting changes little), so a test can check it is drawn and that it moves.
"""

from __future__ import annotations

import colorsys
import io
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from biped9.errors import ParameterError
from biped9.viz._deps import require
from biped9.viz.errors import BrowserNotFoundError, ViewerError

#: Debian's chromium.
CHROMIUM = Path("/usr/bin/chromium")
#: Flags that work in containers without a GPU (WebGL through SwiftShader).
CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-unsafe-swiftshader",
)
#: A command of meshcat's static HTML (one per scene object, property, transform, animation).
_COMMAND_MARK = 'fetch("data:application/octet-binary;base64,'

# Count the scene commands the viewer has handled: the page declares `var viewer = new
# MeshCat.Viewer(...)`; an accessor on window catches that assignment and wraps the handler.
_COUNT_COMMANDS_JS = """
Object.defineProperty(window, "viewer", {
  configurable: true,
  get() { return window.__biped9_viewer; },
  set(v) {
    const handle = v.handle_command_bytearray.bind(v);
    v.__biped9_handled = 0;
    v.handle_command_bytearray = (bytes) => { handle(bytes); v.__biped9_handled += 1; };
    window.__biped9_viewer = v;
  },
});
"""

_SEEK_JS = """
(t) => {
  viewer.animator.pause();
  viewer.animator.seek(t);
  viewer.render();
  return viewer.animator.duration;
}
"""


def screenshot_animation(
    html_path: str | Path,
    times_s: Sequence[float],
    *,
    size: tuple[int, int] = (800, 600),
    chromium: str | Path = CHROMIUM,
    timeout_s: float = 60.0,
) -> list[bytes]:
    """PNG screenshots of an exported animation (`export_html`) at animation times ``times_s``.

    Args:
        html_path: the HTML file (opened by ``file://``).
        times_s: animation times [s] (0 is the trajectory's first sample).
        size: the page's (width, height) [px].
        chromium: the Chromium executable.
        timeout_s: how long to wait for the page to draw its scene [s].

    Returns:
        one PNG (bytes) per time.

    Raises:
        BrowserNotFoundError: when ``chromium`` does not exist.
        MissingDependencyError: when Playwright is not installed.
        ViewerError: when the page fails (a JavaScript error, or the scene does not load).
    """
    exe = Path(chromium)
    if not exe.exists():
        raise BrowserNotFoundError(
            f"no Chromium at {exe}: install it (Debian: apt-get install chromium) "
            "or pass chromium=PATH"
        )
    html = Path(html_path).resolve()
    n_commands = html.read_text(encoding="utf-8").count(_COMMAND_MARK)
    sync_api = require("playwright.sync_api", "dev")
    errors: list[str] = []
    shots: list[bytes] = []
    with (
        tempfile.TemporaryDirectory(prefix="biped9-chromium-") as profile,
        sync_api.sync_playwright() as pw,
    ):
        context = pw.chromium.launch_persistent_context(
            profile,  # a fresh --user-data-dir
            executable_path=str(exe),
            headless=True,
            args=list(CHROMIUM_FLAGS),
            viewport={"width": size[0], "height": size[1]},
            device_scale_factor=1,
        )
        try:
            page = context.new_page()
            page.on("pageerror", lambda err: errors.append(str(err)))
            page.add_init_script(_COUNT_COMMANDS_JS)
            page.goto(html.as_uri())
            try:
                page.wait_for_function(
                    "(n) => window.viewer && window.viewer.__biped9_handled >= n",
                    arg=n_commands,
                    timeout=timeout_s * 1000,
                )
            except sync_api.TimeoutError as err:
                raise ViewerError(
                    f"the page did not draw its {n_commands} scene commands in {timeout_s:g} s"
                    f"{'; errors: ' + '; '.join(errors) if errors else ''}"
                ) from err
            if errors:
                raise ViewerError(f"the page failed: {'; '.join(errors)}")
            for t in times_s:
                page.evaluate(_SEEK_JS, float(t))
                shots.append(page.screenshot(type="png"))
        finally:
            context.close()
    return shots


def save_screenshots(
    html_path: str | Path,
    times_s: Sequence[float],
    out_paths: Sequence[str | Path],
    *,
    size: tuple[int, int] = (800, 600),
    chromium: str | Path = CHROMIUM,
    timeout_s: float = 60.0,
) -> list[Path]:
    """`screenshot_animation` written to ``out_paths`` (one PNG per time).

    Raises:
        ParameterError: when there are not as many paths as times.
    """
    if len(out_paths) != len(times_s):
        raise ParameterError(f"{len(times_s)} times but {len(out_paths)} output paths")
    shots = screenshot_animation(
        html_path, times_s, size=size, chromium=chromium, timeout_s=timeout_s
    )
    written = []
    for png, out in zip(shots, out_paths, strict=True):
        path = Path(out)
        path.write_bytes(png)
        written.append(path)
    return written


@dataclass(frozen=True)
class RobotPixels:
    """Where the robot's coloured materials are in an image.

    Attributes:
        masks: material name -> (H, W) boolean mask of the pixels of that colour.
        counts: material name -> number of such pixels.
        centroid_px: (x, y) mean pixel position of all of them (NaN when there are none).
    """

    masks: dict[str, np.ndarray]
    counts: dict[str, int]
    centroid_px: np.ndarray

    @property
    def mask(self) -> np.ndarray:
        """(H, W) the union of the materials' masks."""
        return np.logical_or.reduce(list(self.masks.values()))


def robot_pixels(
    png: bytes | np.ndarray,
    materials: Mapping[str, np.ndarray],
    *,
    hue_tolerance_deg: float = 12.0,
    min_saturation: float = 0.3,
) -> RobotPixels:
    """Find the pixels of the robot's coloured materials in an image.

    A pixel belongs to a material when its hue is within ``hue_tolerance_deg`` of the
    material's, its saturation at least half the material's and it is not dark: shading scales a
    colour's brightness but keeps its hue. Materials with a saturation below ``min_saturation``
    (the grey trunk) cannot be told from the background and are left out.

    Args:
        png: a PNG (bytes) or an (H, W, 3|4) uint8 image.
        materials: material name -> rgba in [0, 1] (`RobotScene.materials`).
        hue_tolerance_deg: hue window [deg].
        min_saturation: materials less saturated than this are skipped.
    """
    rgb = _rgb(png)
    hsv = _rgb_to_hsv(rgb)
    masks: dict[str, np.ndarray] = {}
    for name, rgba in materials.items():
        h, s, _ = colorsys.rgb_to_hsv(*(float(c) for c in rgba[:3]))
        if s < min_saturation:
            continue
        dh = np.abs(hsv[..., 0] - h)
        dh = np.minimum(dh, 1.0 - dh) * 360.0
        masks[name] = (dh <= hue_tolerance_deg) & (hsv[..., 1] >= s / 2) & (hsv[..., 2] >= 0.15)
    union = np.logical_or.reduce(list(masks.values())) if masks else np.zeros(rgb.shape[:2], bool)
    ys, xs = np.nonzero(union)
    centroid = np.array([xs.mean(), ys.mean()]) if len(xs) else np.array([np.nan, np.nan])
    return RobotPixels(
        masks=masks, counts={k: int(m.sum()) for k, m in masks.items()}, centroid_px=centroid
    )


def _rgb(png: bytes | np.ndarray) -> np.ndarray:
    if isinstance(png, bytes | bytearray):
        from PIL import Image

        with Image.open(io.BytesIO(png)) as image:
            return np.asarray(image.convert("RGB"), dtype=float) / 255.0
    arr = np.asarray(png)
    return arr[..., :3].astype(float) / 255.0


def _rgb_to_hsv(rgb: np.ndarray) -> np.ndarray:
    """Vectorized ``colorsys.rgb_to_hsv``: (..., 3) in [0, 1] -> (..., 3) hue, saturation, value."""
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    v = rgb.max(axis=-1)
    c = v - rgb.min(axis=-1)
    s = np.where(v > 0, c / np.where(v > 0, v, 1), 0.0)
    safe = np.where(c > 0, c, 1.0)
    h = np.where(
        v == r, ((g - b) / safe) % 6.0, np.where(v == g, (b - r) / safe + 2.0, (r - g) / safe + 4.0)
    )
    h = np.where(c > 0, h / 6.0, 0.0)
    return np.stack([h, s, v], axis=-1)
