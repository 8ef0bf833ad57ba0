"""Contact-aware torques: the feedback's torques moved least to a wrench the sole can give.

The paper's controllers track the references as if the support foot were bolted down (its
fixed-base models, Section 3). A real sole can push, not pull, and only under itself: with the
ground wrench (F_x, F_z, M_y about the support M) the motion needs,

    F_z >= F_min,   |F_x| <= mu' F_z,   x_low + m <= -M_y / F_z <= x_high - m,

where [x_low, x_high] is the support interval ([A, B] with the foot flat, [M, B] in the kick,
`biped9.hybrid.ground_reaction.support_interval`) and m a margin. On a robot that is not the
nominal one, tracking the nominal references exactly can ask for a centre of pressure beyond the
heel or toe: the foot then rolls about that edge, which the fixed-base model does not know, and
the feedback that follows from the wrong model diverges within tens of milliseconds.

In the controller's model of the phase (D^ q'' + h^ = tau on the joints it drives), the ground
wrench is affine in the torques: the air model's root rows of the inverse dynamics with the
root held,

    w(tau) = w_0(q, q') + W(q) D^^-1 (tau - h^),

(W = the root rows of the air model's mass matrix, w_0 its bias at zero joint acceleration).
The nominal model's w_0 is off on a robot that is not the nominal one (by up to 45 % of the
weight in F_z). The sole's load sensors (the paper's Section 4) correct it: the wrench measured
under the last tick's torques minus the one the model predicted for them is a bias b, added to
w(tau) at the next tick (it changes little in 2 ms; the sensitivity W D^^-1 stays the model's).
`ContactFilter` keeps the feedback's tau_c when w(tau_c) + b satisfies the conditions, and
otherwise solves the small QP

    min (tau - tau_c)^T D^^-1 (tau - tau_c)   s.t. the five linear conditions on w(tau),

the change of torque that changes the joint accelerations least in the model's kinetic metric,
with proxsuite's ProxQP. Only the nominal robot is used. While the filter acts, the sliding
condition (eq. 18) is given up on purpose: the robot deviates from the references instead of
rolling its foot, and the feedback takes it back when the ground allows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import proxsuite

from biped9.hybrid.ground_reaction import GroundReactionModel
from biped9.model.parameters import SIDES
from biped9.model.robot import Robot

#: The margin kept inside the support interval, as a fraction of its length at each end.
COP_MARGIN = 0.05
#: The friction coefficient the filter assumes, below the ground's mu = 0.8 (model error).
FRICTION = 0.6
#: The least normal force [N] the filter keeps on the sole (a tenth of the nominal weight).
MIN_NORMAL_FORCE_N = 60.0


@dataclass(frozen=True)
class FilterResult:
    """What the filter did in one tick.

    Attributes:
        tau: the torques on the joints the phase drives [N m].
        active: whether the feedback's torques were changed.
        change: the largest change of a torque [N m] (0 if not active).
    """

    tau: np.ndarray
    active: bool
    change: float


class ContactFilter:
    """The contact-aware torque filter (module doc), one per walk.

    Args:
        nominal: the controller's robot.
        cop_margin: the margin m as a fraction of the support interval's length.
        friction: the friction coefficient mu' the filter holds the wrench to.
        min_normal_force: F_min [N].
    """

    def __init__(
        self,
        nominal: Robot,
        cop_margin: float = COP_MARGIN,
        friction: float = FRICTION,
        min_normal_force: float = MIN_NORMAL_FORCE_N,
    ) -> None:
        self.nominal = nominal
        self.cop_margin, self.friction, self.min_normal_force = (
            cop_margin,
            friction,
            min_normal_force,
        )
        self._ground = {side: GroundReactionModel(nominal, side) for side in SIDES}
        self._feet = {
            side: (float(nominal.foot(side).A[0]), float(nominal.foot(side).B[0])) for side in SIDES
        }
        self.reset()

    def reset(self) -> None:
        """Forget the last prediction (a step starts, an impact changed the state)."""
        self._predicted: np.ndarray | None = None

    def measured_wrench(self, support: str, sole: np.ndarray) -> np.ndarray:
        """(F_x, F_z, M_y about M) of the sole's measured forces (3, 2): (f_x, f_z) at A, M, B."""
        x_A, x_B = self._feet[support]
        return np.array(
            [sole[:, 0].sum(), sole[:, 1].sum(), -(x_A * sole[0, 1] + x_B * sole[2, 1])]
        )

    def conditions(
        self, support: str, phase: str, j: np.ndarray, jd: np.ndarray, cut: slice
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The wrench's affine map and the conditions on it, at the measured state.

        Args:
            support: the support foot.
            phase: "foot_flat" or "kick".
            j: (8,) joint angles in the support chain [rad].
            jd: (8,) joint rates [rad/s].
            cut: the joints the phase's model drives.

        Returns:
            (S, c, G, h): w(tau) = S tau + c for tau (n,) on the driven joints (S (3, n),
            c (3,)), and the conditions G w <= h (G (5, 3), h (5,)).
        """
        S, c, _ = self._affine(support, phase, j, jd, cut)
        G, h = self._bounds(support, phase)
        return S, c, G, h

    def _affine(
        self, support: str, phase: str, j: np.ndarray, jd: np.ndarray, cut: slice
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(S, c) of w(tau) = S tau + c, and the phase model's D^-1 (n, n) they come from."""
        model = self.nominal.model(support, phase)
        q, v = j[cut], jd[cut]
        D_inv = np.linalg.inv(model.mass_matrix(q))
        ground = self._ground[support]
        w0 = ground.wrench(j, jd, np.zeros(8))
        W = ground.wrench_per_acceleration(j, np.eye(8)[:, cut])  # (3, n): one CRBA
        S = W @ D_inv
        return S, w0 - S @ model.nonlinear_effects(q, v), D_inv

    def _bounds(self, support: str, phase: str) -> tuple[np.ndarray, np.ndarray]:
        """The conditions G w <= h on the wrench (G (5, 3), h (5,))."""
        interval = self._ground[support].intervals[phase].shrunk(self.cop_margin)
        mu = self.friction
        # rows on (F_x, F_z, M_y): -F_z <= -F_min; M_y + low F_z <= 0; -M_y - high F_z <= 0;
        # +-F_x - mu F_z <= 0
        G = np.array(
            [
                [0.0, -1.0, 0.0],
                [0.0, interval.low, 1.0],
                [0.0, -interval.high, -1.0],
                [1.0, -mu, 0.0],
                [-1.0, -mu, 0.0],
            ]
        )
        h = np.array([-self.min_normal_force, 0.0, 0.0, 0.0, 0.0])
        return G, h

    def filter(
        self,
        support: str,
        phase: str,
        j: np.ndarray,
        jd: np.ndarray,
        cut: slice,
        tau_c: np.ndarray,
        sole: np.ndarray | None,
    ) -> FilterResult:
        """The torques nearest tau_c whose ground wrench the sole can give (module doc).

        Args:
            support: the support foot.
            phase: "foot_flat" or "kick".
            j: (8,) joint angles in the support chain [rad].
            jd: (8,) joint rates [rad/s].
            cut: the joints the phase's model drives.
            tau_c: (n,) the feedback's torques on those joints [N m].
            sole: (3, 2) the forces (f_x, f_z) [N] measured at the support A, M, B under the
                last tick's torques (0 where a point is off the ground), or None when nothing
                was measured since the last `reset` (then no bias).
        """
        S, c, D_inv = self._affine(support, phase, j, jd, cut)
        G, h = self._bounds(support, phase)
        bias = np.zeros(3)
        if sole is not None and self._predicted is not None:
            bias = self.measured_wrench(support, sole) - self._predicted
        tau = self._nearest(S, c + bias, G, h, D_inv, tau_c)
        self._predicted = S @ tau + c  # what the model alone predicts for the applied torques
        change = float(np.abs(tau - tau_c).max())
        return FilterResult(tau, change > 0.0, change)

    @staticmethod
    def _nearest(
        S: np.ndarray,
        c: np.ndarray,
        G: np.ndarray,
        h: np.ndarray,
        D_inv: np.ndarray,
        tau_c: np.ndarray,
    ) -> np.ndarray:
        """Tau_c if G (S tau_c + c) <= h, else the QP's minimizer (module doc)."""
        if np.all(G @ (S @ tau_c + c) <= h):
            return tau_c.copy()
        H = 0.5 * (D_inv + D_inv.T)
        # the solver's tolerance is absolute: solve for the change in units of the torque's size
        scale = max(float(np.abs(tau_c).max()), 1.0)
        A, b = G @ S, (h - G @ (S @ tau_c + c)) / scale
        results = proxsuite.proxqp.dense.solve(
            H,
            np.zeros(len(tau_c)),
            None,
            None,
            A,
            np.full(len(b), -np.inf),
            b,
            eps_abs=1e-10,
            eps_rel=0.0,
            max_iter=1000,
        )
        return tau_c + np.asarray(results.x, dtype=float) * scale
