"""A walk's trajectory: what happened at every control tick, as arrays, and its file format."""

from __future__ import annotations

import tokenize
import zipfile
import zlib
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from biped9.errors import Biped9Error

#: Marks a biped9 trajectory file.
FORMAT = "biped9-trajectory-1"


class TrajectoryFileError(Biped9Error, ValueError):
    """A file is not a biped9 trajectory (or cannot be read)."""


@dataclass(frozen=True)
class Trajectory:
    """The samples of a walk, one per control tick (N ticks).

    Attributes:
        t: (N,) time [s].
        step: (N,) step index (0-based).
        support: (N,) support foot, "left" / "right".
        phase: (N,) "foot_flat" / "kick".
        joints: (N, 8) joint angles j, support-rooted chain order [rad].
        rates: (N, 8) joint rates [rad/s].
        joints_ref: (N, 8) reference angles [rad].
        rates_ref: (N, 8) reference rates [rad/s].
        torque: (N, 8) applied torques [N m] (in foot flat the support metatarsal's is the load
            sharing's, `biped9.control.flat_foot`).
        tracked: (N, 8) True where the joint is tracked in that tick's phase (not the support
            metatarsal in foot flat).
        wrench: (N, 3) ground reaction (F_x, F_z, M_y about the support M) [N, N, N m].
        cop: (N,) centre of pressure, x from the support M [m].
        cop_margin: (N,) signed distance of the CoP inside the support [m].
        friction_ratio: (N,) |F_x| / F_z.
        q_world: (N, 11) the whole robot in the left-rooted air model (x, z, pitch of the
            left toe's frame, then its 8 joints), for plots and animation.
        v_world: (N, 11) its velocity.
        contact: (N, 6) True where a contact point is on the ground (left A, M, B, right A, M,
            B: `biped9.hybrid.contacts.CONTACT_POINTS`).
        contact_force: (N, 6, 2) the ground's force (F_x, F_z) on each contact point [N]; a
            foot's x force sits on its first point on the ground.
        sliding_violations: (N,) joints whose model error exceeded K - eta (SMC only, else 0).
        filter_change: (N,) the largest change of a torque by the contact filter [N m] (0: the
            controller's torques were applied as they came).
        regular: (N,) True for the ticks that ran their control period; False for a tick an
            impact cut short (the controller ticks again at every impact, so ``t`` is uneven
            there, by microseconds at a landing).
    """

    t: np.ndarray
    step: np.ndarray
    support: np.ndarray
    phase: np.ndarray
    joints: np.ndarray
    rates: np.ndarray
    joints_ref: np.ndarray
    rates_ref: np.ndarray
    torque: np.ndarray
    tracked: np.ndarray
    wrench: np.ndarray
    cop: np.ndarray
    cop_margin: np.ndarray
    friction_ratio: np.ndarray
    q_world: np.ndarray
    v_world: np.ndarray
    contact: np.ndarray
    contact_force: np.ndarray
    sliding_violations: np.ndarray
    filter_change: np.ndarray
    regular: np.ndarray

    @property
    def error(self) -> np.ndarray:
        """(N, 8) tracking error j - j_ref [rad] (0 where not tracked)."""
        return np.where(self.tracked, self.joints - self.joints_ref, 0.0)

    def save(self, path: str | Path) -> Path:
        """Write the trajectory to a ``.npz`` file (read back with `load_trajectory`)."""
        path = Path(path)
        arrays = {f.name: np.asarray(getattr(self, f.name)) for f in fields(self)}
        np.savez_compressed(path, format=np.array(FORMAT), **arrays)  # type: ignore[arg-type]
        return path if path.suffix == ".npz" else path.with_name(path.name + ".npz")


#: The first bytes of a zip archive (an npz file is one).
_ZIP_MAGIC = b"PK\x03\x04"


def _not_an_archive(path: Path) -> TrajectoryFileError | None:
    """The error for a file that is not a whole npz archive (None: it is one, or is missing)."""
    try:
        with path.open("rb") as handle:
            head = handle.read(len(_ZIP_MAGIC))
    except OSError:
        return None  # np.load says why
    if zipfile.is_zipfile(path):
        return None
    if head == _ZIP_MAGIC:
        return TrajectoryFileError(
            f"{path}: a biped9 trajectory cut short or corrupt (an npz archive without its end: "
            "a write that did not finish?); write it again"
        )
    return TrajectoryFileError(f"{path}: not a biped9 trajectory (not an npz archive)")


def load_trajectory(path: str | Path) -> Trajectory:
    """Read a trajectory written by `Trajectory.save`.

    Raises:
        TrajectoryFileError: if the file is missing, unreadable, cut short, corrupt or not a
            biped9 trajectory.
    """
    path = Path(path)
    error = _not_an_archive(path)
    if error is not None:
        raise error
    try:
        with np.load(path, allow_pickle=False) as data:
            if "format" not in data or str(data["format"]) != FORMAT:
                raise TrajectoryFileError(f"{path}: not a biped9 trajectory (no '{FORMAT}' marker)")
            missing = [f.name for f in fields(Trajectory) if f.name not in data]
            if missing:
                raise TrajectoryFileError(
                    f"{path}: an incomplete biped9 trajectory, cut short while it was written? "
                    f"(it lacks {', '.join(missing)}); write it again"
                )
            return Trajectory(**{f.name: data[f.name] for f in fields(Trajectory)})
    except TrajectoryFileError:
        raise
    # a damaged entry's header fails numpy's parse of it (TokenError, SyntaxError)
    except (zipfile.BadZipFile, zlib.error, EOFError, tokenize.TokenError, SyntaxError) as error:
        raise TrajectoryFileError(
            f"{path}: a corrupt biped9 trajectory ({type(error).__name__}: {error}); write it again"
        ) from None
    except (OSError, ValueError) as error:
        raise TrajectoryFileError(f"{path}: cannot read a biped9 trajectory ({error})") from None
