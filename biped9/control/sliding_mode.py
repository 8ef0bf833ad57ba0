"""The robust sliding-mode controller of Section 4 (eqs. 10-22), and the check of its premise."""

from __future__ import annotations

from functools import cache
from typing import NamedTuple

import numpy as np

from biped9.control import smc_kernel
from biped9.control.base import Controller, ControllerDiagnostics
from biped9.control.bounds import ModelErrorBound
from biped9.control.gains import Gain, gain_vector, inverse_mass_matrix
from biped9.control.per_model import PerModel
from biped9.control.reference import Reference, check_state
from biped9.control.settings import ControllerSettings
from biped9.errors import ShapeError, UnknownNameError, check_shape
from biped9.model import ParameterErrors, RigidBodyDynamics

SWITCHINGS = ("sat", "sign")
#: Joints that drive less than this effective inertia [kg m^2] (the biped's swing ankle and
#: metatarsal: 4e-4 .. 1.3e-3; every other joint >= 0.018) get a balanced layer of
#: LIGHT_JOINT_LAYER_FACTOR x lambda. Their own loop stays well inside its sampling limit
#: (3 lambda dt = 0.6 at 100 rad/s), and without it the light foot is where the tracking error
#: goes (measured: mean error 0.016 -> 0.0069 rad at the 45 % upper corner, and the 3x robot
#: walks 10 steps instead of scuffing at 0.29 s); 6 x diverges on the nominal robot.
LIGHT_JOINT_INERTIA = 1e-2
LIGHT_JOINT_LAYER_FACTOR = 3.0


class SlidingModeState(NamedTuple):
    """What one call of `SlidingModeController.torque` computed, for reporting.

    A named tuple, immutable like a frozen dataclass and made at every control tick in a fifth
    of the time (a frozen dataclass sets each of its eight fields through ``object.__setattr__``).
    As a tuple it unpacks and indexes; compare its fields, not two states (``==`` of tuples of
    arrays raises numpy's ambiguous truth value error).

    Attributes:
        s: (nv,) sliding variable s = q~' + Lambda q~ (eq. 11) [rad/s].
        K: (nv,) switching gain of eq. (18) [N m]: the model-error bound plus eta.
        qd_r: (nv,) reference velocity q_r' = q_d' - Lambda q~ (eq. 13) [rad/s].
        qdd_r: (nv,) reference acceleration q_r'' = q_d'' - Lambda q~' [rad/s^2].
        eta: (nv,) the margin eta in K [N m] (K - eta is the model-error bound).
        q: (nv,) the joint angles of the call [rad].
        v: (nv,) their rates [rad/s].
        tau_hat: (nv,) the nominal part D^ q_r'' + C^ q_r' + G^ (eq. 17) [N m].
    """

    s: np.ndarray
    K: np.ndarray
    qd_r: np.ndarray
    qdd_r: np.ndarray
    eta: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau_hat: np.ndarray

    def premise_violations(self, error: np.ndarray) -> int:
        """How many joints have |error_i| > K_i - eta_i (see `premise_violations`)."""
        return premise_violations(error, self.K, self.eta)


class _ModelTerms(NamedTuple):
    bound: ModelErrorBound
    lambda_: np.ndarray
    light_lambda: np.ndarray  # LIGHT_JOINT_LAYER_FACTOR x lambda
    phi: np.ndarray | None  # None: balanced
    eta: np.ndarray


class SlidingModeController(Controller):
    """tau = D^ q_r'' + C^ q_r' + G^ - Kbar sat(s / Phi) (eq. 21), or - K sgn(s) (eq. 16).

    With q~ = q - q_d (eq. 10), s = q~' + Lambda q~ (eq. 11), q_r' = q_d' - Lambda q~ (eq. 13) and
    q_r'' = q_d'' - Lambda q~', the nominal part is tau^ = D^ q_r'' + C^ q_r' + G^ (eq. 17), with
    D^, C^, G^ of the nominal model passed in. K_i = bound_i + eta_i (eq. 18), where bound_i
    bounds |[D~ q_r'' + C~ q_r' + G~]_i| from the uncertainty bounds and the current state
    (`ModelErrorBound.torque_error`), never tuned by hand.

    The boundary layer: by default (phi="balanced") each Phi_i is chosen, at every tick, so that
    Kbar_i / Phi_i = lambda_i m_i, with m_i = 1 / (D^-1)_ii the effective inertia of joint i:
    the paper's rule "the maximum value of each Kbar_i/Phi_i approximately equal to the control
    bandwidth lambda_i" (Section 4), with the gain normalized by the inertia it drives, so that
    inside the layer the robust term is a damping of bandwidth lambda (3 lambda for the light
    joints, see `LIGHT_JOINT_INERTIA`). A fixed Phi cannot do
    this on the biped: its joints' effective inertias span 5e-4 (toes) to 1 kg m^2, and a Phi
    thin enough for the ankle makes the toe's loop K dt / (m Phi) >> 2 unstable at 2 ms; with
    the balanced layer the in-layer loop D^-1 diag(lambda m) has a spectral radius <= ~3 lambda.
    Eq. (22) as printed, Kbar = K - Phi, subtracts a rate [rad/s] from a torque [N m]; in Slotine
    and Li's boundary layer (the paper's ref. [8], Section 7.2) the subtracted term is Phi', and
    the balance condition Phi' + lambda Phi = k makes Phi ~ k / lambda. With the balanced layer we
    take that reading, Kbar = K (Phi' neglected tick to tick): subtracting Phi itself would wipe
    out the robust term of the toe joints, whose Phi ~ K.

    With a fixed phi and switching="sat", Kbar = K - Phi as printed in eq. (22), clamped at 0.
    (In Slotine and
    Li's derivation of the boundary layer the subtracted term is Phi', the layer's rate of
    change, which is zero for a constant Phi; we follow the paper as printed. Note that K is a
    torque [N m] and Phi a rate [rad/s]: the subtraction only goes unnoticed while Phi << K, as
    for the human-sized biped; on a small robot whose K is comparable to Phi, K_bar vanishes and
    so does the robust term.) With switching="sign", tau = tau^ - K sgn(s) (eq. 16) and phi is
    unused.

    After each call, `state` holds s, K, q_r', q_r'' of that call.

    Args:
        settings: lambda_ (Lambda, diagonal [rad/s]), phi (Phi [rad/s], or "balanced": the
            default, Kbar_i / Phi_i = lambda_i m_i at every tick, see above), eta [N m] and
            the relative parameter bounds (default `ControllerSettings()`: the paper's 45 %,
            45 %, 10 %, 20 %).
        switching: "sat" (eq. 21) or "sign" (eq. 16).

    Raises:
        UnknownNameError: for an unknown switching.
    """

    def __init__(self, settings: ControllerSettings | None = None, switching: str = "sat") -> None:
        if switching not in SWITCHINGS:
            raise UnknownNameError("switching", switching, SWITCHINGS)
        self.settings = settings if settings is not None else ControllerSettings()
        self.switching = switching
        self.state: SlidingModeState | None = None
        self._model: RigidBodyDynamics | None = None  # the nominal model of the last call
        self._per_model: PerModel[_ModelTerms] = PerModel()

    @property
    def lambda_(self) -> Gain:
        """Lambda [rad/s]."""
        return self.settings.lambda_

    @property
    def phi(self) -> Gain | str:
        """Phi [rad/s], or "balanced"."""
        return self.settings.phi

    @property
    def eta(self) -> Gain:
        """Eta [N m]."""
        return self.settings.eta

    @property
    def bounds(self) -> ParameterErrors:
        """The relative parameter bounds K is computed from."""
        return self.settings.bounds

    def __repr__(self) -> str:
        return (
            f"SlidingModeController(lambda_={self.lambda_}, phi={self.phi}, eta={self.eta}, "
            f"bounds={self.bounds}, switching={self.switching!r})"
        )

    def _terms(self, model: RigidBodyDynamics) -> _ModelTerms:
        nv = model.nv
        lambda_ = gain_vector("lambda", self.lambda_, nv)
        return _ModelTerms(
            ModelErrorBound(model.model, self.bounds),
            lambda_,
            lambda_ * LIGHT_JOINT_LAYER_FACTOR,
            None if isinstance(self.phi, str) else gain_vector("phi", self.phi, nv),
            gain_vector("eta", self.eta, nv),
        )

    def torque(
        self, t: float, model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, ref: Reference
    ) -> np.ndarray:
        """Joint torques of eq. (21) (or eq. 16); see `Controller.torque`."""
        q, v = check_state(model, q, v, ref)
        return self._torque(model, q, v, ref)

    def _torque(
        self, model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, ref: Reference
    ) -> np.ndarray:
        """`torque` of float arrays that fit the model, unchecked."""
        terms = self._per_model.get(model, self._terms)
        lam, nv = terms.lambda_, len(q)
        qd_r, qdd_r, s, K = np.empty(nv), np.empty(nv), np.empty(nv), np.empty(nv)
        smc_kernel.reference_motion(q, v, ref.q, ref.qd, ref.qdd, lam, qd_r, qdd_r, s)
        tau_hat = reference_torque(model, q, v, qd_r, qdd_r)  # eq. (17)
        smc_kernel.torque_error(*terms.bound.tables, q, v, qd_r, qdd_r, terms.eta, K)  # eq. (18)
        if self.switching == "sat":
            if terms.phi is None:  # balanced: Kbar / Phi = lambda m, with Kbar = K - Phi' ~ K
                # K sat(s / Phi) with Phi = K / (bandwidth m) is clip(bandwidth m s, -K, K),
                # which stays finite where K = 0 (eta = 0, no uncertainty: Phi = 0)
                tau = np.empty(nv)
                smc_kernel.balanced_law(
                    tau_hat, K, s, inverse_mass_matrix(model, q), lam, terms.light_lambda,
                    LIGHT_JOINT_INERTIA, tau,
                )  # fmt: skip
            else:
                K_bar = np.maximum(K - terms.phi, 0.0)
                tau = tau_hat - K_bar * np.minimum(np.maximum(s / terms.phi, -1.0), 1.0)  # sat
        else:
            tau = tau_hat - K * np.sign(s)
        self.state = SlidingModeState(s, K, qd_r, qdd_r, terms.eta, q.copy(), v.copy(), tau_hat)
        self._model = model
        return tau

    def diagnostics(
        self, plant: RigidBodyDynamics, q: np.ndarray, v: np.ndarray
    ) -> ControllerDiagnostics:
        """The premise check of the last call: joints whose true model error exceeds K - eta.

        See `premise_violations`; the model error (`model_error`) is that of ``plant`` against
        the nominal model of the last `torque` call, at its q_r', q_r''.
        """
        if self.state is None or self._model is None:
            return ControllerDiagnostics()
        state = self.state
        q, v = np.asarray(q), np.asarray(v)
        if _equal(q, state.q) and _equal(v, state.v):
            return _at_own_state(plant, state)
        error = model_error(plant, self._model, q, v, state.qd_r, state.qdd_r)
        return _diagnostics(state.premise_violations(error))

    def torque_and_diagnostics(
        self,
        t: float,
        model: RigidBodyDynamics,
        plant: RigidBodyDynamics,
        q: np.ndarray,
        v: np.ndarray,
        ref: Reference,
    ) -> tuple[np.ndarray, ControllerDiagnostics]:
        """`torque`, then `diagnostics` at its state; see `Controller.torque_and_diagnostics`.

        The state is the call's own: the nominal part is its tau^, without comparing the
        states (two array comparisons, a tenth of the premise check's cost). Unchecked, unlike
        `torque`: q and v are float arrays that fit ``model``, and so is ``ref`` (a walk's tick
        builds them for the model; the checks cost as much as the sliding variable's arithmetic).
        """
        tau = self._torque(model, q, v, ref)
        assert self.state is not None
        return tau, _at_own_state(plant, self.state)

    def reset(self) -> None:
        """Forget the last state (the per-model precomputations are kept: they are pure)."""
        self.state = None
        self._model = None


def _at_own_state(plant: RigidBodyDynamics, state: SlidingModeState) -> ControllerDiagnostics:
    """`SlidingModeController.diagnostics` at the state of the call that made ``state``.

    The nominal part of the model error is that call's own tau^ (the same model at the same
    state): one inverse dynamics of the plant, not two.
    """
    error = state.tau_hat - reference_torque(plant, state.q, state.v, state.qd_r, state.qdd_r)
    return _diagnostics(state.premise_violations(error))


@cache
def _diagnostics(sliding_violations: int) -> ControllerDiagnostics:
    """The diagnostics of a count, made once (immutable; a tick would build one each time)."""
    return ControllerDiagnostics(sliding_violations=sliding_violations)


def _equal(a: np.ndarray, b: np.ndarray) -> bool:
    """``np.array_equal(a, b)`` for arrays, without its conversions and dispatch (a tick's cost)."""
    return a.shape == b.shape and bool((a == b).all())


def reference_torque(
    model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, qd_r: np.ndarray, qdd_r: np.ndarray
) -> np.ndarray:
    """D q_r'' + C(q, q') q_r' + G (eq. 17 with ``model``'s D, C, G), by the RNEA.

    D q_r'' + C q_r' + G = (D q_r'' + C q' + G) - C (q' - q_r'): one RNEA and one Coriolis matrix,
    the product a fixed-order loop (`smc_kernel.reference_torque`: the same bits on every CPU).
    """
    tau = model.inverse_dynamics(q, v, qdd_r)
    smc_kernel.reference_torque(tau, model.coriolis_matrix(q, v), v, qd_r, tau)
    return tau


def model_error(
    true: RigidBodyDynamics,
    nominal: RigidBodyDynamics,
    q: np.ndarray,
    v: np.ndarray,
    qd_r: np.ndarray,
    qdd_r: np.ndarray,
) -> np.ndarray:
    """D~ q_r'' + C~ q_r' + G~ with D~ = D^ - D, C~ = C^ - C, G~ = G^ - G (paper Section 4).

    The quantity eq. (18) asks K - eta to bound; in simulation the true model is known.

    Args:
        true: the plant's model (D, C, G).
        nominal: the controller's model (D^, C^, G^), with the same joints.
        q: (nq,) joint angles [rad].
        v: (nv,) joint velocities [rad/s].
        qd_r: (nv,) reference velocity [rad/s].
        qdd_r: (nv,) reference acceleration [rad/s^2].

    Returns:
        (nv,) the torque error [N m].

    Raises:
        ShapeError: for models of different sizes or arrays that do not fit them.
    """
    if (true.nq, true.nv) != (nominal.nq, nominal.nv):
        raise ShapeError(
            f"expected models of the same size, got nv={true.nv} (true) and "
            f"nv={nominal.nv} (nominal)"
        )
    q = np.ascontiguousarray(q, dtype=float)
    check_shape("q", q, (nominal.nq,))
    v, qd_r, qdd_r = (np.ascontiguousarray(x, dtype=float) for x in (v, qd_r, qdd_r))
    for name, array in {"v": v, "qd_r": qd_r, "qdd_r": qdd_r}.items():
        check_shape(name, array, (nominal.nv,))
    return reference_torque(nominal, q, v, qd_r, qdd_r) - reference_torque(true, q, v, qd_r, qdd_r)


def premise_violations(error: np.ndarray, K: np.ndarray, eta: np.ndarray | float) -> int:
    """How many joints break the premise of the sliding condition: |error_i| > K_i - eta_i.

    Eq. (18) needs K_i - eta_i >= |[D~ q_r'' + C~ q_r' + G~]_i|; where it fails, eq. (19) is not
    guaranteed (the plant is outside the uncertainty box the gains were computed for).

    Args:
        error: (nv,) the model error, from `model_error`.
        K: (nv,) the gains of that call (`SlidingModeState.K`).
        eta: the margins, scalar or (nv,).

    Returns:
        the number of joints where the premise fails.
    """
    return int(np.count_nonzero(np.abs(error) > np.asarray(K) - eta))
