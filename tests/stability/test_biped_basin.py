"""The biped's basin: its directions change the joint rates only, on the section."""

from __future__ import annotations

import numpy as np
import pytest
from test_biped_section import on_the_ground

from biped9.hybrid.contacts import ContactSet
from biped9.hybrid.plant import Plant
from biped9.model import Robot, nominal_parameters
from biped9.stability import StabilityError
from biped9.stability.biped_basin import RATES, BasinSettings, rate_directions
from biped9.stability.biped_section import BipedSection


@pytest.fixture(scope="module")
def section() -> BipedSection:
    """A section whose support toe rests on M and B (the left sole flat)."""
    plant = Plant(Robot(nominal_parameters()))
    state = on_the_ground(plant, ContactSet.of("left_A", "left_M", "left_B"), seed=3)
    return BipedSection.through(plant, "left", state)


def test_a_rate_direction_changes_the_joint_rates_by_its_length(section: BipedSection) -> None:
    """A chart step r d along a rate direction reads back as the same pose with joint rates
    changed by a vector of norm r (to the chart's 1e-12); the root, held by the toe's M and B,
    keeps zero rates, and every resting point's rows stay at rest."""
    directions = rate_directions(section, 5, seed=1)
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1.0, atol=1e-12)
    z0 = section.point(np.zeros(section.dimension))
    for d in directions:
        z = section.point(0.3 * d)
        np.testing.assert_allclose(z[: RATES.start], z0[: RATES.start], rtol=0, atol=1e-12)
        change = z[RATES] - z0[RATES]
        assert np.linalg.norm(change) == pytest.approx(0.3, abs=1e-12)
        np.testing.assert_allclose(change[:3], 0.0, atol=1e-12)  # the root's x, z, pitch rates
        assert np.abs(section.constraints(z)).max() < 1e-12
    np.testing.assert_array_equal(directions, rate_directions(section, 5, seed=1))
    assert not np.allclose(directions, rate_directions(section, 5, seed=2))


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"directions": 0}, "directions must be an integer >= 1"),
        ({"seed": -1}, "seed must be an integer >= 0"),
        ({"max_radius": 0.0}, "max_radius"),
        ({"radius_tol": 2.0}, "radius_tol .* must be below max_radius"),
    ],
)
def test_bad_basin_settings_are_refused(fields: dict, message: str) -> None:
    with pytest.raises(StabilityError, match=message):
        BasinSettings(**fields)
