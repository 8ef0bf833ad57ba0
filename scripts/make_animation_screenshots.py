"""Write docs/figures/animation_t*.png: the exported animation at two times, in headless Chromium.

The same code as the browser test (tests/viz/test_browser.py): `export_html` (fixed camera) and
`biped9.viz.screenshot_animation`, here on a real walk (2 steps of the nominal robot under the
sliding-mode controller; the test uses `biped9.viz.demo_trajectory`, which needs no walk).
Run: ``python scripts/make_animation_screenshots.py``.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from biped9.model import Robot
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk
from biped9.viz import RobotScene, export_html, robot_pixels, save_screenshots

#: Mid-swing of the first step and early in the second [s].
TIMES_S = (1.0, 2.6)
FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=FIGURES, help="folder of the figures")
    parser.add_argument("--chromium", default="/usr/bin/chromium", help="Chromium executable")
    args = parser.parse_args()
    robot = Robot()
    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        trajectory = walk(WalkConfig(steps=2)).trajectory
        assert trajectory is not None
        html = export_html(
            robot,
            trajectory.t,
            trajectory.q_world,
            trajectory.support,
            Path(tmp) / "walk.html",
            camera="fixed",
        )
        outs = [args.out / f"animation_t{t:.1f}s.png" for t in TIMES_S]
        written = save_screenshots(html, TIMES_S, outs, chromium=args.chromium)
    materials = RobotScene(robot).materials
    for t, path in zip(TIMES_S, written, strict=True):
        pixels = robot_pixels(path.read_bytes(), materials)
        x, y = pixels.centroid_px
        print(f"t = {t:.1f} s: {path} robot pixels {pixels.counts}, centroid ({x:.0f}, {y:.0f}) px")


if __name__ == "__main__":
    main()
