"""Bounds of the model error D~, C~, G~ from relative parameter bounds (paper eq. 18).

The paper bounds each entry of D~ = D^ - D term by term from the relative uncertainties em, eI,
el, ed of the masses, rotational inertias, link lengths and c.o.g. radii (a
`biped9.model.ParameterErrors`), e.g. (Section 4)

    |D~11| <= eI I1 + m1 d1^2 [(1+em)(1+ed)^2 - 1] + (m3+..+m9) l1^2 [(1+em)(1+el)^2 - 1].

`ModelErrorBound` does the same for any fixed-base planar serial chain of revolute joints with
parallel axes, from the nominal Pinocchio model. For a body k and an ancestor joint i, the vector
from joint i to the c.o.g. of k is a sum of segments: the joint-to-joint vectors (the
``jointPlacements`` translations; uncertainty el) and the joint-to-c.o.g. vector of k
(``inertias[k].lever``; uncertainty ed), each rotated to the world at the current q and
projected on the plane of motion. With s_a those segments, e_a their relative bound, I_k the
rotational inertia of k about its c.o.g. and the joint axis, and [k >= i, j] "k descends from
joints i and j":

    |D~_ij| <= dD_ij = sum_k (eI I_k [k >= i, j]
                + m_k sum_{a on (i,k), b on (j,k)} |s_a . s_b| ((1+em)(1+e_a)(1+e_b) - 1))
    |G~_i|  <= dG_i  = sum_k m_k sum_{a on (i,k)} |(axis x s_a) . g| ((1+em)(1+e_a) - 1)

(for gravity along -z and the axis along y, |(axis x s_a) . g| = g |s_a,x|). Every entry of
dD/dq_l is a sum of the same terms with +-(s_a x s_b) in place of s_a . s_b, so with dD'
the cross-product version of dD, |d D~_ij / d q_l| <= dD'_ij for every l, and since Pinocchio's
C is the Christoffel one for these chains,

    |C~_ij| <= dC_ij = sum_l 0.5 (dD'_ij + dD'_il + dD'_jl) |v_l|     (conservative: it ignores
                                                                       which q_l a term depends on)

Each product is multilinear in the relative errors, so its worst case is a corner of the box,
and (1+em)(1+e_a)(1+e_b) - 1 >= 1 - (1-em)(1-e_a)(1-e_b): the bounds hold whenever every mass,
inertia, segment length and c.o.g. offset is off by at most its relative bound (the tests check
this against Pinocchio on randomly perturbed models). The gain of eq. (18) is then

    K_i = sum_j dD_ij |q_r''_j| + sum_j dC_ij |q_r'_j| + dG_i + eta_i.

Everything that does not depend on the state is precomputed once per model (`tables`); a call
is one kernel call (`biped9.control.smc_kernel`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from biped9.control import smc_kernel
from biped9.errors import Biped9Error, check_shape
from biped9.model.uncertainty import PAPER_ERRORS, ParameterErrors

#: Axes closer than this (|a x b|) are taken as parallel.
_PARALLEL_TOL = 1e-9


class UnsupportedModelError(Biped9Error, ValueError):
    """The model is not a fixed-base planar serial chain of revolute joints with parallel axes."""


def _check_chain(model: pin.Model) -> None:
    """Raise `UnsupportedModelError` unless ``model`` is a fixed-base serial revolute chain."""
    n = model.njoints - 1
    if n < 1:
        raise UnsupportedModelError("the model has no joints")
    for j in range(1, n + 1):
        if model.parents[j] != j - 1:
            raise UnsupportedModelError(
                f"not a serial chain: joint {model.names[j]!r} has parent "
                f"{model.names[model.parents[j]]!r}, expected {model.names[j - 1]!r}"
            )
        if model.nqs[j] != 1 or model.nvs[j] != 1:
            raise UnsupportedModelError(
                f"joint {model.names[j]!r} ({model.joints[j].shortname()}) has nq={model.nqs[j]},"
                f" nv={model.nvs[j]}; expected a revolute joint (nq = nv = 1)"
            )


def _common_axis(model: pin.Model, data: pin.Data) -> tuple[np.ndarray, np.ndarray]:
    """The joints' common axis in the world and each joint's sign along it, at q = 0.

    Needs ``computeJointJacobians`` at q = 0 in ``data``.

    Raises:
        UnsupportedModelError: for a joint that is not revolute or axes that are not parallel.
    """
    n = model.njoints - 1
    axes = np.empty((n, 3))
    for j in range(1, n + 1):
        # a revolute joint's own (local) Jacobian column is (0, axis)
        column = pin.getJointJacobian(model, data, j, pin.LOCAL)[:, model.idx_vs[j]]
        if np.linalg.norm(column[:3]) > _PARALLEL_TOL or not np.isclose(
            np.linalg.norm(column[3:]), 1.0
        ):
            raise UnsupportedModelError(
                f"joint {model.names[j]!r} ({model.joints[j].shortname()}) is not revolute"
            )
        axes[j - 1] = data.oMi[j].rotation @ column[3:]
    axis = axes[0]
    for j in range(2, n + 1):
        if np.linalg.norm(np.cross(axis, axes[j - 1])) > _PARALLEL_TOL:
            raise UnsupportedModelError(
                f"joint axes are not parallel: {model.names[1]!r} turns about "
                f"{np.round(axis, 6).tolist()}, {model.names[j]!r} about "
                f"{np.round(axes[j - 1], 6).tolist()} (world frame, q = 0)"
            )
    return axis, np.sign(axes @ axis)


def _plane_basis(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """An orthonormal basis (e1, e2) of the plane normal to ``axis``, with e1 x e2 = axis."""
    trial = np.eye(3)[int(np.argmin(np.abs(axis)))]
    e1 = trial - (trial @ axis) * axis
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(axis, e1)


def _chain_mask(n: int) -> np.ndarray:
    """chain[k, i, a] = 1 if segment a lies between joint i and the c.o.g. of body k.

    Segments 0..n-2 are the joint-to-joint vectors into joints 2..n (1-based, as Pinocchio),
    segments n-1..2n-2 the levers of bodies 1..n; indices k, i here are 0-based.
    """
    chain = np.zeros((n, n, 2 * n - 1))
    for k in range(n):
        for i in range(k + 1):
            chain[k, i, i:k] = 1.0  # into joints i+2 .. k+1 (1-based)
            chain[k, i, n - 1 + k] = 1.0  # the lever of body k
    return chain


class ModelErrorBound:
    """Entry-wise bounds of D~, C~, G~ and of the torque error of eq. (18), for one model.

    Args:
        model: the nominal Pinocchio model (read only; the bound makes its own data).
        bounds: the relative parameter bounds em, eI, el, ed (default: the paper's box).

    Raises:
        UnsupportedModelError: unless the model is a fixed-base planar serial chain of revolute
            joints with parallel (or antiparallel) axes.

    Example:
        >>> from biped9.model import Robot
        >>> kick = Robot().model("left", "kick")
        >>> bound = ModelErrorBound(kick.model)
        >>> bound.mass_matrix(np.zeros(8)).shape
        (8, 8)
    """

    def __init__(self, model: pin.Model, bounds: ParameterErrors = PAPER_ERRORS) -> None:
        _check_chain(model)
        self.bounds = bounds
        n = model.njoints - 1
        self.nv = n
        data = model.createData()
        pin.computeJointJacobians(model, data, np.zeros(model.nq))  # and the kinematics at 0
        R0 = [data.oMi[j].rotation.copy() for j in range(n + 1)]
        axis, sign = _common_axis(model, data)
        e1, e2 = _plane_basis(axis)

        # segments: joint-to-joint j-1 -> j (fixed in body j-1), then the lever of each body k
        body = [j - 1 for j in range(2, n + 1)] + list(range(1, n + 1))
        local = [model.jointPlacements[j].translation for j in range(2, n + 1)]
        local += [model.inertias[k].lever for k in range(1, n + 1)]
        rel = np.array([bounds.length] * (n - 1) + [bounds.com] * n)
        P = len(body)
        rest = np.array([R0[b] @ vec for b, vec in zip(body, local, strict=True)])
        # a segment in the plane as a complex number u + i w (turning by theta: * exp(i theta));
        # at q it has turned by the signed sum of the joint angles up to its body
        z0 = rest @ e1 + 1j * (rest @ e2)

        chain = _chain_mask(n)
        mass = np.array([model.inertias[k].mass for k in range(1, n + 1)])
        em = bounds.mass
        pair = np.einsum("k,kia,kjb->ijab", mass, chain, chain)
        pair *= (1 + em) * np.outer(1 + rel, 1 + rel) - 1
        pair = pair + pair.transpose(0, 1, 3, 2)  # (a, b) and (b, a) give the same |.|
        pair[:, :, np.arange(P), np.arange(P)] /= 2
        single = np.einsum("k,kia->ia", mass, chain) * ((1 + em) * (1 + rel) - 1)
        I_axis = np.array(
            [
                (R0[k].T @ axis) @ model.inertias[k].inertia @ (R0[k].T @ axis)
                for k in range(1, n + 1)
            ]
        )
        below = np.tril(np.ones((n, n)))  # below[k, i]: body k descends from joint i
        dD_inertia = bounds.inertia * np.einsum("k,ki,kj->ij", I_axis, below, below)

        # Every term is |Re| or |Im| of a product p = c conj(e_a) e_b, e_k = exp(i theta_k) the
        # turn of body k (theta_k = sum_{j < k} sign_j q_j, the angle of its segments; e_0 = 1):
        # conj(z_a) z_b for the pairs of segments (Re: s_a . s_b for dD, Im: s_a x s_b for dD'),
        # g' z_a for gravity (Re: (axis x s_a) . g, with g' = e2.g + i e1.g), and a constant 1
        # for eI I_k. [|Re p|, |Im p|]^T @ weights stacks [vec dD, dG] over [vec dD', -].
        g = np.asarray(model.gravity.linear)
        g_lever = complex(e2 @ g, e1 @ g)
        used = [(a, b) for a in range(P) for b in range(a, P) if np.any(pair[:, :, a, b])]
        c = [np.conj(z0[a]) * z0[b] for a, b in used] + [g_lever * z for z in z0] + [1.0]
        first = [body[a] for a, _ in used] + [0] * P + [0]
        second = [body[b] for _, b in used] + body + [0]
        weights = np.zeros((len(c), n * n + n))
        for row, (a, b) in enumerate(used):
            weights[row, : n * n] = pair[:, :, a, b].ravel()
        weights[len(used) : len(used) + P, n * n :] = single.T
        weights[-1, : n * n] = dD_inertia.ravel()
        self._tables = smc_kernel.pack_tables(
            sign, np.array(c, dtype=complex), np.array(first), np.array(second), weights
        )
        self._n = n
        self._no_margin = np.zeros(n)
        self._no_margin.flags.writeable = False

    @property
    def tables(self) -> tuple[np.ndarray, np.ndarray]:
        """The bound's terms packed for `biped9.control.smc_kernel` (read-only arrays)."""
        return self._tables

    # --- the state-dependent part ---------------------------------------------------------------
    def _all(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dD, dD', dG) at q."""
        n = self._n
        nn = n * n
        re, im = np.empty(nn + n), np.empty(nn + n)
        smc_kernel.bound_terms(*self._tables, q, re, im)
        return re[:nn].reshape(n, n), im[:nn].reshape(n, n), re[nn:]

    def _check_q(self, q: np.ndarray) -> np.ndarray:
        q = np.ascontiguousarray(q, dtype=float)
        check_shape("q", q, (self._n,))
        return q

    def _check_v(self, name: str, v: np.ndarray) -> np.ndarray:
        v = np.ascontiguousarray(v, dtype=float)
        check_shape(name, v, (self._n,))
        return v

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """dD: (nv, nv), with |D~_ij| <= dD_ij for every model in the box (paper Section 4).

        Args:
            q: (nv,) joint angles [rad].
        """
        return self._all(self._check_q(q))[0]

    def mass_matrix_derivative(self, q: np.ndarray) -> np.ndarray:
        """dD': (nv, nv), with |d D~_ij / d q_l| <= dD'_ij for every l and every model in the box.

        Args:
            q: (nv,) joint angles [rad].
        """
        return self._all(self._check_q(q))[1]

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """dC: (nv, nv), with |C~_ij| <= dC_ij = sum_l 0.5 (dD'_ij + dD'_il + dD'_jl) |v_l|.

        Args:
            q: (nv,) joint angles [rad].
            v: (nv,) joint velocities [rad/s].
        """
        dDp = self._all(self._check_q(q))[1]
        abs_v = np.abs(self._check_v("v", v))
        w = dDp @ abs_v
        return 0.5 * (dDp * abs_v.sum() + w[:, None] + w[None, :])

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """dG: (nv,), with |G~_i| <= dG_i for every model in the box [N m].

        Args:
            q: (nv,) joint angles [rad].
        """
        return self._all(self._check_q(q))[2]

    def torque_error(
        self, q: np.ndarray, v: np.ndarray, qd_r: np.ndarray, qdd_r: np.ndarray
    ) -> np.ndarray:
        """The bound of |[D~ q_r'' + C~ q_r' + G~]_i| of eq. (18), i.e. K_i - eta_i [N m].

        Args:
            q: (nv,) joint angles [rad].
            v: (nv,) joint velocities [rad/s].
            qd_r: (nv,) reference velocity q_r' of eq. (13) [rad/s].
            qdd_r: (nv,) reference acceleration q_r'' [rad/s^2].

        Returns:
            (nv,) sum_j dD_ij |q_r''_j| + sum_j dC_ij |q_r'_j| + dG_i.
        """
        out = np.empty(self._n)
        q, v = self._check_q(q), self._check_v("v", v)
        qd_r, qdd_r = self._check_v("qd_r", qd_r), self._check_v("qdd_r", qdd_r)
        smc_kernel.torque_error(*self._tables, q, v, qd_r, qdd_r, self._no_margin, out)
        return out
