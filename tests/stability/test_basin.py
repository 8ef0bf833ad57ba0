from __future__ import annotations

import json

import numpy as np
import pytest

from biped9.errors import ShapeError
from biped9.stability import (
    ReturnMapFailedError,
    StabilityError,
    estimate_basin,
    sample_directions,
)


def quadratic(x: np.ndarray) -> np.ndarray:
    """P(x) = x / 2 + x^2: fixed points 0 (stable, DP = 1/2) and 1/2 (unstable, DP = 3/2).

    The basin of 0 is (-1, 1/2): -1 is the other preimage of 1/2. Beyond, the iterates grow,
    and the map "falls" once |x| > 10.
    """
    if abs(x[0]) > 10.0:
        raise ReturnMapFailedError(f"diverged to {x[0]}")
    return 0.5 * x + x**2


def radial(x: np.ndarray) -> np.ndarray:
    """P(x) = x (1 + |x|^2) / 2: the unit circle is a ring of unstable fixed points.

    The basin of 0 is the open unit disc: radius 1 in every direction.
    """
    if np.linalg.norm(x) > 10.0:
        raise ReturnMapFailedError("diverged")
    return 0.5 * x * (1.0 + x @ x)


def test_the_basin_of_a_1d_map_is_bounded_by_its_unstable_fixed_point() -> None:
    basin = estimate_basin(
        quadratic,
        np.zeros(1),
        np.array([[1.0], [-1.0]]),
        max_radius=5.0,
        radius_tol=1e-6,
        max_steps=200,
    )
    np.testing.assert_allclose(basin.radii, [0.5, 1.0], atol=1e-6)
    assert np.all(basin.radii <= [0.5, 1.0]) and np.all(basin.upper >= [0.5, 1.0])
    assert np.all(basin.upper - basin.radii <= 1e-6)
    assert basin.minimum == pytest.approx(0.5, abs=1e-6)
    assert not basin.capped.any()


def test_the_basin_of_a_2d_map_along_sampled_directions() -> None:
    directions = sample_directions(6, 2, seed=0)
    basin = estimate_basin(
        radial, np.zeros(2), directions, max_radius=3.0, radius_tol=1e-5, max_steps=200
    )
    np.testing.assert_allclose(basin.radii, 1.0, atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(basin.directions, axis=1), 1.0)


def test_a_basin_larger_than_the_largest_radius_tried_is_capped() -> None:
    basin = estimate_basin(
        lambda x: 0.5 * x, np.zeros(1), np.array([[2.0]]), max_radius=4.0, radius_tol=0.1
    )
    assert basin.radii.tolist() == [4.0] and basin.capped.tolist() == [True]
    np.testing.assert_array_equal(basin.directions, [[1.0]])  # normalised
    assert json.loads(json.dumps(basin.to_dict()))["basin_upper"] == [None]


def test_an_unstable_fixed_point_has_no_basin() -> None:
    basin = estimate_basin(
        quadratic, np.array([0.5]), np.array([[1.0], [-1.0]]), max_radius=0.2, radius_tol=1e-4
    )
    assert basin.minimum == 0.0 and np.all(basin.upper <= 1e-4)


def test_sampled_directions_are_seeded_unit_vectors_on_the_chosen_coordinates() -> None:
    directions = sample_directions(50, 4, seed=7, coordinates=[2, 3])
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1.0)
    np.testing.assert_array_equal(directions[:, :2], 0.0)
    np.testing.assert_array_equal(directions, sample_directions(50, 4, 7, [2, 3]))
    assert not np.allclose(directions, sample_directions(50, 4, 8, [2, 3]))
    # uniform on the circle: both signs of both coordinates
    assert {tuple(s) for s in np.sign(directions[:, 2:])} == {(1, 1), (1, -1), (-1, 1), (-1, -1)}


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((0, 2, 0), "count must be an integer >= 1"),
        ((3, 0, 0), "dimension must be an integer >= 1"),
        ((3, 2, 0, [2]), "coordinates must be distinct indices in 0..1"),
        ((3, 2, 0, [0, 0]), "coordinates must be distinct"),
        ((3, 2, 0, []), "coordinates must be distinct"),
    ],
)
def test_bad_samples_are_rejected(args: tuple, match: str) -> None:
    with pytest.raises(StabilityError, match=match):
        sample_directions(*args)


def test_bad_basin_input_is_rejected() -> None:
    x = np.zeros(2)
    with pytest.raises(StabilityError, match="max_radius must be finite and > 0"):
        estimate_basin(radial, x, np.eye(2), max_radius=0.0, radius_tol=0.1)
    with pytest.raises(StabilityError, match="radius_tol must be finite and > 0"):
        estimate_basin(radial, x, np.eye(2), max_radius=1.0, radius_tol=-1.0)
    with pytest.raises(StabilityError, match="non-zero rows"):
        estimate_basin(radial, x, np.zeros((1, 2)), max_radius=1.0, radius_tol=0.1)
    with pytest.raises(ShapeError, match="directions"):
        estimate_basin(radial, x, np.ones((2, 3)), max_radius=1.0, radius_tol=0.1)
