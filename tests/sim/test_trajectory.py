"""The trajectory file: a round trip keeps every array; other files are refused clearly."""

from __future__ import annotations

import zipfile
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest

from biped9.sim.trajectory import FORMAT, Trajectory, TrajectoryFileError, load_trajectory


def small_trajectory(n: int = 5) -> Trajectory:
    rng = np.random.default_rng(0)
    tracked = np.ones((n, 8), dtype=bool)
    tracked[:3, 0] = False  # foot flat: the support metatarsal is locked
    return Trajectory(
        t=np.arange(n) * 0.002,
        step=np.array([0, 0, 0, 1, 1]),
        support=np.array(["left", "left", "left", "right", "right"]),
        phase=np.array(["foot_flat", "foot_flat", "foot_flat", "kick", "kick"]),
        joints=rng.normal(size=(n, 8)),
        rates=rng.normal(size=(n, 8)),
        joints_ref=rng.normal(size=(n, 8)),
        rates_ref=rng.normal(size=(n, 8)),
        torque=rng.normal(size=(n, 8)),
        tracked=tracked,
        wrench=rng.normal(size=(n, 3)),
        cop=np.array([0.01, 0.02, np.nan, 0.03, 0.04]),
        cop_margin=np.array([0.05, 0.04, -np.inf, 0.02, 0.01]),
        friction_ratio=np.array([0.1, 0.2, np.inf, 0.3, 0.4]),
        q_world=rng.normal(size=(n, 11)),
        v_world=rng.normal(size=(n, 11)),
        contact=rng.random(size=(n, 6)) < 0.5,
        contact_force=rng.normal(size=(n, 6, 2)),
        sliding_violations=np.array([0, 1, 0, 2, 0]),
        filter_change=np.array([0.0, 0.0, 4.5, 0.0, 1.0]),
        regular=np.array([True, True, False, True, True]),
    )


@pytest.mark.parametrize("name", ["walk.npz", "walk"])
def test_save_load_round_trip(tmp_path: Path, name: str) -> None:
    original = small_trajectory()
    path = original.save(tmp_path / name)
    assert path == tmp_path / "walk.npz"
    assert path.exists()
    loaded = load_trajectory(path)
    for f in fields(Trajectory):
        a, b = getattr(original, f.name), getattr(loaded, f.name)
        assert b.shape == a.shape, f.name
        assert b.dtype == a.dtype, f.name
        np.testing.assert_array_equal(b, a, err_msg=f.name)  # nan == nan here
    np.testing.assert_array_equal(loaded.error, original.error)


def test_error_is_zero_where_not_tracked() -> None:
    trajectory = small_trajectory()
    error = trajectory.error
    np.testing.assert_array_equal(error[:3, 0], 0.0)
    np.testing.assert_array_equal(error[3:], trajectory.joints[3:] - trajectory.joints_ref[3:])


def test_an_npz_without_the_marker_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "other.npz"
    np.savez(path, t=np.zeros(3))
    with pytest.raises(
        TrajectoryFileError, match=rf"other\.npz: not a biped9 trajectory \(no '{FORMAT}'"
    ):
        load_trajectory(path)


def test_a_trajectory_missing_arrays_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "partial.npz"
    np.savez(path, format=np.array(FORMAT), t=np.zeros(3))
    with pytest.raises(
        TrajectoryFileError, match=r"an incomplete biped9 trajectory, .*lacks step, support"
    ):
        load_trajectory(path)


def test_other_files_are_refused(tmp_path: Path) -> None:
    text = tmp_path / "notes.txt"
    text.write_text("not a trajectory\n")
    with pytest.raises(TrajectoryFileError, match=r"notes\.txt: not a biped9 trajectory \(not an"):
        load_trajectory(text)
    npy = tmp_path / "array.npy"  # numpy's own format, but one array, not an archive
    np.save(npy, np.zeros(3))
    with pytest.raises(TrajectoryFileError, match=r"array\.npy: not a biped9 trajectory"):
        load_trajectory(npy)
    with pytest.raises(TrajectoryFileError, match=r"missing\.npz: cannot read"):
        load_trajectory(tmp_path / "missing.npz")


def test_trajectory_file_error_is_a_value_error() -> None:
    from biped9.errors import Biped9Error

    assert issubclass(TrajectoryFileError, Biped9Error)
    assert issubclass(TrajectoryFileError, ValueError)


@pytest.fixture
def saved(tmp_path: Path) -> Path:
    path = tmp_path / "trajectory.npz"
    n = 400
    rng = np.random.default_rng(0)
    Trajectory(
        t=np.arange(n) * 0.002,
        step=np.zeros(n, dtype=int),
        support=np.array(["left"] * n),
        phase=np.array(["kick"] * n),
        joints=rng.normal(size=(n, 8)),
        rates=rng.normal(size=(n, 8)),
        joints_ref=rng.normal(size=(n, 8)),
        rates_ref=rng.normal(size=(n, 8)),
        torque=rng.normal(size=(n, 8)),
        tracked=np.ones((n, 8), dtype=bool),
        wrench=rng.normal(size=(n, 3)),
        cop=rng.normal(size=n),
        cop_margin=rng.normal(size=n),
        friction_ratio=rng.normal(size=n),
        q_world=rng.normal(size=(n, 11)),
        v_world=rng.normal(size=(n, 11)),
        contact=rng.random(size=(n, 6)) < 0.5,
        contact_force=rng.normal(size=(n, 6, 2)),
        sliding_violations=np.zeros(n, dtype=int),
        filter_change=np.zeros(n),
        regular=np.ones(n, dtype=bool),
    ).save(path)
    return path


def test_a_file_cut_short_is_reported_as_such(saved: Path) -> None:
    data = saved.read_bytes()
    saved.write_bytes(data[: len(data) // 2])  # a write that stopped half-way
    with pytest.raises(
        TrajectoryFileError, match=r"trajectory\.npz: a biped9 trajectory cut short"
    ):
        load_trajectory(saved)


def test_an_archive_closed_early_is_incomplete(saved: Path) -> None:
    """A full disk: the writer closes the archive over the arrays it could write."""
    with zipfile.ZipFile(saved) as whole:
        kept = [name for name in whole.namelist() if name in ("format.npy", "t.npy", "step.npy")]
        entries = {name: whole.read(name) for name in kept}
    with zipfile.ZipFile(saved, "w") as partial:
        for name, content in entries.items():
            partial.writestr(name, content)
    with pytest.raises(
        TrajectoryFileError, match=r"an incomplete biped9 trajectory, cut short .*lacks support"
    ):
        load_trajectory(saved)


def test_a_corrupt_archive_is_reported_as_such(saved: Path) -> None:
    data = bytearray(saved.read_bytes())
    middle = len(data) // 2
    data[middle : middle + 64] = bytes(64)  # a disk error inside an entry
    saved.write_bytes(bytes(data))
    with pytest.raises(TrajectoryFileError, match=r"a corrupt biped9 trajectory \("):
        load_trajectory(saved)
