from __future__ import annotations

import numpy as np
import pytest

from biped9.control import Reference
from biped9.errors import ShapeError


def test_reference_copies_to_read_only_float_arrays() -> None:
    q = np.array([0.1, 0.2])
    ref = Reference(q=q, qd=[0, 0], qdd=(1, 2))
    q[0] = 5.0
    assert ref.q[0] == 0.1
    assert ref.qdd.dtype == float
    assert ref.nv == 2
    with pytest.raises(ValueError, match="read-only"):
        ref.q[0] = 1.0


def test_handed_over_keeps_the_arrays_and_makes_them_read_only() -> None:
    q, qd, qdd = np.array([0.1, 0.2]), np.array([0.0, 1.0]), np.array([2.0, 3.0])
    ref = Reference.handed_over(q, qd, qdd)
    assert ref.q is q and ref.qd is qd and ref.qdd is qdd
    assert ref.nv == 2
    with pytest.raises(ValueError, match="read-only"):
        ref.qdd[0] = 1.0


def test_hold_is_a_set_point() -> None:
    ref = Reference.hold(np.array([1.0, -1.0, 0.5]))
    np.testing.assert_array_equal(ref.qd, np.zeros(3))
    np.testing.assert_array_equal(ref.qdd, np.zeros(3))


def test_reference_shapes_must_agree() -> None:
    with pytest.raises(ShapeError, match=r"expected reference qd of shape \(8,\), got \(7,\)"):
        Reference(q=np.zeros(8), qd=np.zeros(7), qdd=np.zeros(8))
    with pytest.raises(ShapeError, match=r"expected reference qdd of shape \(2,\), got \(2, 1\)"):
        Reference(q=np.zeros(2), qd=np.zeros(2), qdd=np.zeros((2, 1)))
    with pytest.raises(ShapeError, match=r"expected reference q of shape \(nv,\), got \(\)"):
        Reference(q=0.0, qd=0.0, qdd=0.0)
