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
by quadprog's dual active-set method (Goldfarb-Idnani), exact to rounding. Only the nominal
robot is used.

Why quadprog, not ProxQP: ProxQP's answer to one problem differed from call to call in one
process by up to 4.5e-13 N m, with where its work arrays landed in memory, and by up to 5.7e-6
N m from the exact answer (its tolerance is on residuals, not on the active set). A walk that
diverges within tens of ms amplified that into failure times that depended on PYTHONHASHSEED
(0.035 s or 0.026 s, sweep case `e2-computed-torque-0000`), so sweeps were not reproducible.

A flat sole has two segments, and the whole sole's CoP inside [A, B] does not keep both on the
ground: the heel segment's balance about M does. The support metatarsal's torque tau_1 (the
load sharing's, `biped9.control.flat_foot`) moves load between the heel A and toe tip B on one
side and M on the other without moving the body, and through the RNEA's metatarsal row,

    tau_1 + (-x_A) f_A = tau_lock(tau),   M_y = -(x_A f_A + x_B f_B),

both f_A and f_B are affine in (tau, tau_1). In foot flat tau_1 is a variable of the QP too,
nearly free in its cost, with f_A, f_B >= `MIN_POINT_FORCE_N` (the measured heel load corrects
tau_lock as the measured wrench corrects w). Without it, 11 of 20 robots of the paper's box
rolled their foot after their first landing (9 within 30 ms), the CoP well inside [A, B],
because the sharing's integrator lagged the ankle torque by a tick (docs/walking.md).

While the filter acts, the sliding condition (eq. 18) is given up on purpose: the robot
deviates from the references instead of rolling its foot, and the feedback takes it back when
the ground allows.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import quadprog

from biped9.control import filter_kernel
from biped9.control.gains import inverse_mass_matrix
from biped9.hybrid.ground_reaction import GroundReactionModel
from biped9.model.parameters import SIDES
from biped9.model.robot import Robot

#: The margin kept inside the support interval, as a fraction of its length at each end.
COP_MARGIN = 0.05
#: The friction coefficient the filter assumes, below the ground's mu = 0.8 (model error).
FRICTION = 0.6
#: The least normal force [N] the filter keeps on the sole (a tenth of the nominal weight).
MIN_NORMAL_FORCE_N = 60.0
#: The least load [N] the filter keeps on the heel A and on the toe tip B of a flat foot.
MIN_POINT_FORCE_N = 20.0
#: How far [N, N m] every condition must hold for `ContactFilter._screen` to pass the torques
#: unchanged without the exact slack: this, plus `SCREEN_RELATIVE` of the wrench's scale (far
#: above the rounding between the two computations, about 2e-12 of it).
SCREEN_MARGIN = 1e-6
SCREEN_RELATIVE = 1e-9
#: The phases the filter acts in (the support foot on the ground).
_PHASES = ("foot_flat", "kick")


class FilterResult(NamedTuple):
    """What the filter did in one tick.

    A named tuple, immutable like a frozen dataclass and cheaper to make at every tick.

    Attributes:
        tau: the torques on the joints the phase drives [N m].
        active: whether the feedback's torques were changed.
        change: the largest change of a torque [N m] (0 if not active).
        tau_1: the support metatarsal's torque [N m] in foot flat (None in the kick).
    """

    tau: np.ndarray
    active: bool
    change: float
    tau_1: float | None = None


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
        # what does not change from tick to tick, looked up once: the phase models and the
        # conditions on the wrench (the settings above are fixed from here on)
        self._models = {
            (side, phase): nominal.model(side, phase) for side in SIDES for phase in _PHASES
        }
        self._bounds = {
            (side, phase): self._wrench_bounds(side, phase) for side in SIDES for phase in _PHASES
        }
        self._screens = {key: (G.tolist(), h.tolist()) for key, (G, h) in self._bounds.items()}
        self._no_acceleration = np.zeros(8)
        self.reset()

    def reset(self) -> None:
        """Forget the last prediction (a step starts, an impact changed the state)."""
        # (w, tau_lock) the model predicted for the last applied torques, as Python floats
        self._predicted: list[float] | None = None
        self._tau_1: float | None = None

    def measured_wrench(self, support: str, sole: np.ndarray) -> np.ndarray:
        """(F_x, F_z, M_y about M) of the sole's measured forces (3, 2): (f_x, f_z) at A, M, B."""
        return np.array(self._sole_wrench(support, sole.tolist()))

    def _sole_wrench(self, support: str, sole: list[list[float]]) -> tuple[float, float, float]:
        """`measured_wrench` on Python floats: for a dozen numbers, arrays cost more than sums."""
        x_A, x_B = self._feet[support]
        (fx_A, fz_A), (fx_M, fz_M), (fx_B, fz_B) = sole
        return fx_A + fx_M + fx_B, fz_A + fz_M + fz_B, -(x_A * fz_A + x_B * fz_B)

    def _measured(self, support: str, sole: np.ndarray) -> list[float]:
        """The measured wrench and the lock torque the heel's load means under the last tau_1.

        tau_lock = tau_1 - x_A f_A (`FlatFootSharing`'s balance); the predicted one when no
        tau_1 was applied.
        """
        assert self._predicted is not None
        forces = sole.tolist()
        x_A = self._feet[support][0]
        lock = self._predicted[3] if self._tau_1 is None else self._tau_1 - x_A * forces[0][1]
        return [*self._sole_wrench(support, forces), lock]

    def conditions(
        self, support: str, phase: str, j: np.ndarray, jd: np.ndarray, cut: slice
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The wrench's affine map and the conditions on it, at the measured state.

        The arguments are the first five of `filter` (the support foot, the phase, the measured
        joints and rates, the joints the phase's model drives).

        Returns:
            (S, c, G, h): w(tau) = S tau + c for tau (n,) on the driven joints (S (3, n),
            c (3,)), and the conditions G w <= h (G (5, 3), h (5,)).
        """
        S, c, _ = self._affine(support, phase, j, jd, cut)
        G, h = self._bounds[support, phase]
        return S[:3], c[:3], G, h

    def _affine(
        self, support: str, phase: str, j: np.ndarray, jd: np.ndarray, cut: slice
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(S, c) of (w, tau_lock)(tau) = S tau + c, and the D^-1 (n, n) they come from.

        Four rows: the wrench, then the support metatarsal's lock torque. D^-1 is Pinocchio's
        computeMinverse, valid in its upper triangle and diagonal (`inverse_mass_matrix`); w_0
        and W are an RNEA and a CRBA of the air model, h^ the phase model's own (so that S tau +
        c is `_prediction`'s wrench to rounding at any metatarsal state: a soft floor's flat sole
        is not exactly at 0); the products are `filter_kernel.wrench_map`'s fixed-order sums.
        """
        model = self._models[support, phase]
        q, v = j[cut], jd[cut]
        D_inv = inverse_mass_matrix(model, q)
        ground = self._ground[support]
        w0 = ground.wrench(j, jd, self._no_acceleration, rows=4)
        W = ground.wrench_rows(j, rows=4)[:, cut]  # (4, n)
        S, c = np.empty(W.shape), np.empty(4)
        filter_kernel.wrench_map(W, D_inv, w0, model.nonlinear_effects(q, v), S, c)
        return S, c, D_inv

    def _prediction(
        self, support: str, phase: str, j: np.ndarray, jd: np.ndarray, cut: slice, tau: np.ndarray
    ) -> list[float]:
        """(w, tau_lock) the model predicts for the torques tau (n,), as Python floats.

        The air model's RNEA at the phase model's accelerations under tau (its ABA): S tau + c
        of `_affine` to rounding, without S (two Pinocchio calls where S takes three and the
        kernel), so that a tick the screen passes needs no S.
        """
        a = np.zeros(8)
        a[cut] = self._models[support, phase].forward_dynamics(j[cut], jd[cut], tau)
        return self._ground[support].wrench(j, jd, a, rows=4).tolist()

    def _sole_loads(
        self, support: str, lock: float, M_y: float, tau_1: float
    ) -> tuple[float, float]:
        """(f_A, f_B): the loads of a flat sole's heel A and toe tip B, from tau_lock, M_y, tau_1.

        The heel segment's balance about M gives f_A = (tau_lock - tau_1) / (-x_A); the sole's
        moment about M, M_y = -(x_A f_A + x_B f_B), gives f_B = (tau_lock - tau_1 - M_y) / x_B (M,
        on the joint's axis, takes what is left of F_z; held both ways by the sole's stop, it
        may pull). Linear in the three: `_point_loads` takes its coefficients from it.
        """
        x_A, x_B = self._feet[support]
        return (lock - tau_1) / -x_A, (lock - tau_1 - M_y) / x_B

    def _point_loads(
        self, support: str, S: np.ndarray, c: np.ndarray
    ) -> tuple[list[list[float]], list[float]]:
        """(L, l): the loads (f_A, f_B) of a flat sole = L (tau, tau_1) + l (`_sole_loads`).

        L (2 rows of n + 1) and l (2,) as Python floats: two dozen divisions cost less than the
        arrays. Column k of L is `_sole_loads` of (S_lock,k, S_M,k, 0), the last of (0, 0, 1),
        and l of (c_lock, c_M, 0).
        """
        S_M, S_lock = S[2:].tolist()  # the rows of M_y and tau_lock
        c_M, c_lock = c[2:].tolist()
        columns = [self._sole_loads(support, s, m, 0.0) for s, m in zip(S_lock, S_M, strict=True)]
        columns.append(self._sole_loads(support, 0.0, 0.0, 1.0))
        heel, toe = (list(row) for row in zip(*columns, strict=True))
        return [heel, toe], list(self._sole_loads(support, c_lock, c_M, 0.0))

    def _wrench_bounds(self, support: str, phase: str) -> tuple[np.ndarray, np.ndarray]:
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
        tau_1c: float | None = None,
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
            tau_1c: in foot flat, the support metatarsal's torque the load sharing asks
                (`FlatFootSharing`); the filter may move it too, so that the heel A and the toe
                tip B each keep `MIN_POINT_FORCE_N` (it moves the loads between the foot's
                segments, not the body). None: the metatarsal is not the filter's.
        """
        predicted = self._prediction(support, phase, j, jd, cut, tau_c)  # the model's alone
        bias = None
        if sole is not None and self._predicted is not None:
            # the measured wrench minus the predicted one, on Python floats: four numbers
            measured = self._measured(support, sole)
            bias = [m - p for m, p in zip(measured, self._predicted, strict=True)]
        if phase != "foot_flat":
            tau_1c = None  # in the kick the metatarsal is a driven joint, in tau_c
        tau = tau_c.copy()
        slack, margin = self._screen(support, phase, predicted, bias, tau_1c)
        if all(s > margin for s in slack):  # most ticks
            self._tau_1 = None if tau_1c is None else float(tau_1c)
            self._predicted = predicted
            return FilterResult(tau, False, 0.0, self._tau_1)
        return self._moved(support, phase, j, jd, cut, bias, tau_c, tau_1c, predicted)

    def _screen(
        self,
        support: str,
        phase: str,
        predicted: list[float],
        bias: list[float] | None,
        tau_1c: float | None,
    ) -> tuple[list[float], float]:
        """(the conditions' slack for tau_c, the margin): tau_c passes if every slack exceeds it.

        The conditions evaluated at the wrench the model predicts for tau_c (plus the bias), on
        Python floats: most ticks the sole gives what the feedback asks, and this costs a small
        part of `_moved`'s (which needs S). Its wrench (`_prediction`'s) and its sums round
        otherwise than `_moved`'s slack (b - A x), by about 2e-12 of the wrench (more in the
        loads, divided by the heel's and the toe's arms), so it decides only where it is clear
        by far more: `SCREEN_MARGIN` plus `SCREEN_RELATIVE` of that scale. `_moved` decides the
        rest.
        """
        seen = predicted if bias is None else [p + b for p, b in zip(predicted, bias, strict=True)]
        F_x, F_z, M_y, lock = seen
        G, h = self._screens[support, phase]
        slack = [
            h_i - (g_x * F_x + g_z * F_z + g_m * M_y)
            for (g_x, g_z, g_m), h_i in zip(G, h, strict=True)
        ]
        if tau_1c is not None:  # the heel's and the toe tip's loads
            f_A, f_B = self._sole_loads(support, lock, M_y, tau_1c)
            slack += [f_A - MIN_POINT_FORCE_N, f_B - MIN_POINT_FORCE_N]
        x_A, x_B = self._feet[support]
        scale = max(abs(F_x), abs(F_z), abs(M_y), abs(lock), abs(tau_1c or 0.0)) / min(-x_A, x_B)
        return slack, SCREEN_MARGIN + SCREEN_RELATIVE * scale

    def _moved(
        self,
        support: str,
        phase: str,
        j: np.ndarray,
        jd: np.ndarray,
        cut: slice,
        bias: list[float] | None,
        tau_c: np.ndarray,
        tau_1c: float | None,
        predicted: list[float],
    ) -> FilterResult:
        """`filter` where `_screen` does not decide: the exact slack, and the QP if one is < 0.

        ``predicted`` is `_prediction`'s for tau_c: the next tick's prediction if it passes.
        """
        S, c, D_inv = self._affine(support, phase, j, jd, cut)
        G, h = self._bounds[support, phase]
        c_seen = c
        if bias is not None:
            c_seen = np.array([c_i + b for c_i, b in zip(c.tolist(), bias, strict=True)])
        n, m = len(tau_c), len(G)
        flat = tau_1c is not None
        # the conditions A x <= b on x = tau (n), and tau_1 in foot flat (2 more), by their
        # slack b - A x_c; tau_1 is not in the wrench's conditions
        A = np.zeros((m + 2, n + 1) if flat else (m, n))
        slack = np.empty(len(A))
        filter_kernel.conditions(G, h, S[:3], c_seen[:3], tau_c, A[:m, :n], slack[:m])
        x_c = tau_c
        if tau_1c is not None:
            # the heel's and the toe tip's loads L x + l >= MIN_POINT_FORCE_N
            L, l = map(np.array, self._point_loads(support, S, c_seen))
            x_c = np.array([*tau_c.tolist(), tau_1c])
            A[m:] = -L
            filter_kernel.affine(L, x_c, l - MIN_POINT_FORCE_N, slack[m:])
        # the sole can give what the feedback asks: every slack is >= 0 (not NaN)
        if all(s >= 0.0 for s in slack.tolist()):
            x, change = (x_c if flat else x_c.copy()), 0.0  # in foot flat, x_c is this call's
        else:
            x = self._nearest(A, slack, self._metric(D_inv, flat), x_c)
            change = float(np.abs(x - x_c).max())
        tau = x[:n]
        self._tau_1 = float(x[n]) if flat else None
        if change > 0.0:
            predicted = self._prediction(support, phase, j, jd, cut, tau)
        self._predicted = predicted
        return FilterResult(tau, change > 0.0, change, self._tau_1)

    @staticmethod
    def _metric(D_inv: np.ndarray, flat: bool) -> np.ndarray:
        """H of the QP's cost (module doc): D^-1's upper triangle, mirrored (`_affine`).

        In foot flat (``flat``) with a last row and column for tau_1.
        """
        upper = np.triu_indices(len(D_inv), 1)
        H = D_inv.copy()
        H[upper[::-1]] = D_inv[upper]
        if not flat:
            return H
        n = len(H)
        # tau_1 does not move the body while the sole stays down: nearly free to change
        H_flat = np.zeros((n + 1, n + 1))
        H_flat[:n, :n], H_flat[n, n] = H, 1e-3 * H.diagonal().min()
        return H_flat

    @staticmethod
    def _nearest(A: np.ndarray, slack: np.ndarray, H: np.ndarray, x_c: np.ndarray) -> np.ndarray:
        """The minimizer of (x - x_c)^T H (x - x_c) s.t. A x <= b, with slack = b - A x_c.

        When no x satisfies the conditions (quadprog finds them inconsistent), x_c: the sole
        cannot give what any torque asks, and the plant shows what follows.
        """
        # quadprog: min 1/2 y^T G y - a^T y s.t. C^T y >= b, here y = x - x_c
        try:
            change = quadprog.solve_qp(H, np.zeros(len(x_c)), -A.T, -slack)[0]
        except ValueError as error:
            if "inconsistent" not in str(error):  # "matrix G is not positive definite": a bug
                raise
            return x_c.copy()
        return x_c + change
