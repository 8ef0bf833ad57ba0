"""The in-process static export gives meshcat's own static HTML, and the page is standalone."""

from __future__ import annotations

import re

import meshcat.animation
import meshcat.geometry as g
import numpy as np
import pytest
from viz_helpers import html_commands

from biped9.viz import Viewer
from biped9.viz.offline import offline_visualizer


@pytest.mark.slow
def test_offline_html_is_the_servers_static_html() -> None:
    # objects built once and sent to both, so that their uuids agree
    box = g.Mesh(g.Box([0.1, 0.2, 0.3]), g.MeshPhongMaterial(color=0xFF0000))
    line = g.Line(g.PointsGeometry(np.zeros((3, 4), dtype=np.float32)))
    T = np.eye(4)
    T[:3, 3] = [1.0, 2.0, 3.0]
    offline = offline_visualizer()
    with Viewer() as viewer:
        for vis in (viewer.visualizer, offline):
            vis["a/box"].set_object(box)
            vis["a"].set_transform(T)
            vis["a/line"].set_object(line)
            vis["gone"].set_object(box)
            vis["gone"].delete()
            vis["/Grid"].set_property("visible", False)
            anim = meshcat.animation.Animation()
            for frame_number, pose in ((0, np.eye(4)), (30, T)):
                with anim.at_frame(vis, frame_number) as frame:
                    frame["a"].set_transform(pose)
            vis.set_animation(anim, play=False)
        live_html = viewer.static_html()
    assert offline.static_html() == live_html
    kinds = [c["type"] for c in html_commands(live_html)]
    assert sorted(kinds) == sorted(
        ["set_animation", "set_object", "set_object", "set_transform", "set_property"]
    )


def test_the_page_loads_nothing_from_outside() -> None:
    vis = offline_visualizer()
    vis["box"].set_object(g.Box([1, 1, 1]))
    html = vis.static_html()
    assert "MeshCat.Viewer" in html and len(html) > 500_000  # the viewer's bundle is inlined
    assert not re.search(r"<script[^>]+src=", html)
    assert not re.search(r"<link[^>]+href=", html)
    assert [c["type"] for c in html_commands(html)] == ["set_object"]
