"""The biped's return map: a self-map of the section, a fixed point from any nearby start.

The closed-loop tests walk (about 5 s a step) and are marked slow.
"""

from __future__ import annotations

import numpy as np
import pytest

from biped9.model import nominal_parameters
from biped9.model.perturb import draw_parameters
from biped9.model.uncertainty import PAPER_ERRORS, UncertaintyModel
from biped9.sim.config import WalkConfig
from biped9.stability import ReturnMapFailedError, StabilityError, find_fixed_point
from biped9.stability.biped_map import BipedReturnMap, biped_return_map, is_symmetric


def test_a_robot_is_symmetric_when_its_legs_share_their_draw() -> None:
    assert is_symmetric(nominal_parameters())
    built_symmetric = UncertaintyModel(errors=PAPER_ERRORS, symmetric=True)
    assert is_symmetric(draw_parameters(nominal_parameters(), built_symmetric, seed=1))
    every_link = UncertaintyModel(errors=PAPER_ERRORS, symmetric=False)
    assert not is_symmetric(draw_parameters(nominal_parameters(), every_link, seed=1))


def test_the_warm_up_walks_at_least_a_step() -> None:
    with pytest.raises(StabilityError, match="warmup_steps must be an integer >= 1, got 0"):
        biped_return_map(WalkConfig(), warmup_steps=0)


@pytest.fixture(scope="module")
def nominal_map() -> tuple[BipedReturnMap, np.ndarray]:
    return biped_return_map(WalkConfig(), warmup_steps=5)


@pytest.mark.slow
@pytest.mark.timeout(1800)  # about 40 steps walked: 4 min on an idle core
def test_the_nominal_fixed_point_does_not_depend_on_the_start(
    nominal_map: tuple[BipedReturnMap, np.ndarray],
) -> None:
    """Newton from a start 1e-4 off the warm-up's landing (a seeded direction of the section's
    14, rad and rad/s mixed, that keeps the soles out of the ground: the landing grazes, its
    heel and metatarsal ~1 um up) finds the gait the walk itself settles on: P iterated from the
    landing (it contracts by about 0.05 a step), to the map's noise."""
    return_map, y0 = nominal_map
    assert return_map.section.dimension == 14 and return_map.config.steps == 1
    assert return_map.section.contacts.points == ("left_M", "left_B", "right_A")
    walked, increment = y0, np.inf
    for _ in range(8):
        y_next = return_map(walked)
        increment, walked = float(np.linalg.norm(y_next - walked)), y_next
        if increment < 1e-10:
            break
    assert increment < 1e-10
    rng = np.random.default_rng(0)
    for _ in range(100):
        direction = rng.normal(size=y0.size)
        offset = 1e-4 * direction / np.linalg.norm(direction)
        try:
            return_map.section.state(y0 + offset)
            break
        except ReturnMapFailedError:
            continue
    newton = find_fixed_point(return_map, y0 + offset, tol=1e-9, max_iterations=3)
    assert newton.converged and newton.residual <= 1e-9, newton.reason
    np.testing.assert_allclose(newton.x, walked, rtol=0, atol=1e-8)
    assert np.linalg.norm(newton.x - (y0 + offset)) > 5e-5  # it went somewhere
