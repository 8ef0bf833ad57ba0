"""The robot as the foot-flat model sees it while the support foot turns down onto the ground.

A foot lands on one point (its toe tip B or its heel A) and turns about it until it lies flat;
the ground then holds it as the foot-flat model assumes (Section 3.2.1). In between, the model's
coordinates are wrong for the whole robot: they are measured from the support toe segment, which
is not on the ground but pitched by a few degrees and turning at up to 30 rad/s after the
impact. The model would read that turn as the whole body turning about a fixed foot, and its
feedback would answer the body's rates with torques of thousands of newton metres.

The controller measures the support foot's pitch over the ground with an inertial sensor in
the trunk (its pitch and pitch rate over the ground, as every walking robot carries): the trunk's
pitch relative to the support toe segment is a sum of joint angles (it does not depend on the
link lengths, masses or inertias), so the toe segment's pitch over the ground is the trunk's
minus that sum. `FlatView.as_if_flat` returns the joint angles and rates with the support foot
turned flat on the ground and every link above its ankle at the pitch and pitch rate it has:
the support metatarsal at its flat angle (the heel segment in line with the toe segment), the
support ankle taking up the foot's pitch. The controller tracks the body with these; its ankle
and metatarsal torques are zero until the ground holds the foot.
"""

from __future__ import annotations

import numpy as np

from biped9.model.robot import Robot

#: The support metatarsal's and ankle's indices in the 8-joint chain.
SUPPORT_MTP, SUPPORT_ANKLE = 0, 1


def _slopes(nominal: Robot, support: str) -> tuple[float, float, np.ndarray]:
    """d(heel pitch)/d(j_mtp), d(shank pitch)/d(j_ankle) (each +-1), d(trunk pitch)/dj (8,).

    Pitches relative to the support toe segment, in the support chain.
    """
    model = nominal.model(support, "kick")
    frames = (f"{support}_A", f"{support}_ankle", "trunk")
    columns = []
    for i in range(8):
        e = np.zeros(8)
        e[i] = 1e-6
        columns.append(
            [(model.frame_pitch(e, f) - model.frame_pitch(-e, f)) / 2e-6 for f in frames]
        )
    G = np.round(np.array(columns).T)  # (3, 8): pitches are sums of joint angles
    return float(G[0, SUPPORT_MTP]), float(G[1, SUPPORT_ANKLE]), G[2]


class FlatView:
    """`as_if_flat` for one controller's nominal robot (module doc)."""

    def __init__(self, nominal: Robot) -> None:
        self.nominal = nominal
        self._slopes = {side: _slopes(nominal, side) for side in ("left", "right")}

    def as_if_flat(
        self,
        support: str,
        j: np.ndarray,
        jd: np.ndarray,
        trunk_pitch: float,
        trunk_rate: float,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(j, j') (8,) each with the support foot flat on the ground (module doc).

        Args:
            support: the support foot.
            j: (8,) measured joint angles in the support chain [rad].
            jd: (8,) measured joint rates [rad/s].
            trunk_pitch: the trunk's measured pitch over the ground [rad].
            trunk_rate: its pitch rate [rad/s].
        """
        c_mtp, c_ankle, d_trunk = self._slopes[support]
        model = self.nominal.model(support, "kick")
        heel = model.frame_pitch(j, f"{support}_A")  # heel segment relative to the toe segment
        toe = trunk_pitch - model.frame_pitch(j, "trunk")  # the toe segment over the ground
        toe_rate = trunk_rate - float(d_trunk @ jd)
        j_flat, jd_flat = j.copy(), jd.copy()
        # the heel segment in line with the toe segment, which lies flat
        j_flat[SUPPORT_MTP] = j[SUPPORT_MTP] - heel / c_mtp
        jd_flat[SUPPORT_MTP] = 0.0
        # the shank keeps its pitch over the ground: toe + heel + c_ankle j_ankle
        j_flat[SUPPORT_ANKLE] = j[SUPPORT_ANKLE] + (toe + heel) / c_ankle
        jd_flat[SUPPORT_ANKLE] = jd[SUPPORT_ANKLE] + (toe_rate + c_mtp * jd[SUPPORT_MTP]) / c_ankle
        return j_flat, jd_flat
