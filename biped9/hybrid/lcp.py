"""The unilateral contact problem, solved by a maintained QP solver (proxsuite's ProxQP).

Impacts and the contact forces at an event are the same complementarity problem. With G the
Delassus matrix J D^-1 J^T of the contact rows and c the rows' velocity before the impact (or
their acceleration without contact forces), find the impulses (or forces) x with

    w = G x + c,   x_n >= 0,  w_n >= 0,  x_n w_n = 0   (normal rows: push, never pull)
                   w_t = 0                            (tangential rows: the contact sticks)

where w is the rows' velocity after the impact (or acceleration). For a positive definite G it
is the convex QP  min 1/2 x^T G x + c^T x  s.t. x_n >= 0 (Moreau's impact law; Gauss's principle
of least constraint at the acceleration level). ProxQP finds the active set; the answer is then
polished with one linear solve on that set, so complementarity holds to rounding.
"""

from __future__ import annotations

import numpy as np
import proxsuite

from biped9.errors import Biped9Error
from biped9.hybrid.contacts import Row, X, Z, held_both_ways, point_side


class ContactSolveError(Biped9Error):
    """The contact problem has no acceptable solution (the solver failed)."""


def solve_unilateral(G: np.ndarray, c: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """The impulses (or forces) x of the unilateral contact problem (module doc).

    Args:
        G: (m, m) symmetric positive definite Delassus matrix J D^-1 J^T.
        c: (m,) the rows' velocity (or acceleration) without the contact.
        normal: (m,) bool, True for the rows that may only push (x >= 0).

    Returns:
        (m,) x, with w = G x + c >= 0 on the normal rows, 0 on the others, x_n w_n = 0.

    Raises:
        ContactSolveError: if neither the QP nor its polished solution satisfies the
            conditions to a tolerance of 1e-7 of the problem's scale.
    """
    m = len(c)
    if m == 0:
        return np.zeros(0)
    normal = np.asarray(normal, dtype=bool)
    # the solver's tolerance is absolute: solve the problem scaled to unit size
    scale = float(np.abs(c).max())
    if scale == 0.0:
        return np.zeros(m)
    C = np.eye(m)[normal]
    results = proxsuite.proxqp.dense.solve(
        G,
        c / scale,
        None,
        None,
        C if len(C) else None,
        np.zeros(len(C)) if len(C) else None,
        np.full(len(C), np.inf) if len(C) else None,
        eps_abs=1e-12,
        eps_rel=0.0,
        max_iter=1000,
    )
    x = np.asarray(results.x, dtype=float) * scale
    # complementarity: on each normal row either x or w is zero; the larger one is not
    polished = _polish(G, c, normal, x > G @ x + c)
    for candidate in (polished, x):
        if candidate is not None and _satisfies(G, c, normal, candidate):
            return candidate
    raise ContactSolveError(
        f"the contact problem ({m} rows) has no solution within tolerance: "
        f"x = {np.round(x, 6).tolist()}, w = {np.round(G @ x + c, 6).tolist()}"
    )


def _polish(
    G: np.ndarray, c: np.ndarray, normal: np.ndarray, pushing: np.ndarray
) -> np.ndarray | None:
    """X on the active set: w = 0 on the sticking and pushing rows, x = 0 on the others."""
    active = ~normal | pushing
    x = np.zeros(len(c))
    if not np.any(active):
        return x
    try:
        x[active] = np.linalg.solve(G[np.ix_(active, active)], -c[active])
    except np.linalg.LinAlgError:
        return None
    return x


def _satisfies(G: np.ndarray, c: np.ndarray, normal: np.ndarray, x: np.ndarray) -> bool:
    w = G @ x + c
    tol = 1e-7 * max(1.0, float(np.abs(c).max()), float(np.abs(G).max() * np.abs(x).max()))
    return bool(
        np.all(x[normal] >= -tol)
        and np.all(w[normal] >= -tol)
        and np.all(np.abs(x[normal] * w[normal]) <= tol * max(1.0, float(np.abs(x).max())))
        and np.all(np.abs(w[~normal]) <= tol)
    )


def solve_contact_rows(
    rows: list[Row], G: np.ndarray, c: np.ndarray
) -> tuple[list[Row], np.ndarray]:
    """`solve_unilateral` on contact rows: z rows push, x rows stick while their foot is loaded.

    The z row of a metatarsal held both ways (`contacts.held_both_ways`) is not unilateral,
    as long as the answer keeps its heel and toe pushing: a heel (or toe) that the answer lets
    go takes the sole's stop with it, so then every z row is unilateral and the problem is solved
    again. (Answering with the stop's bilateral row alone lets the heel go while the stop still
    holds the sole up; in the mode that follows the heel falls back at once, and the walk
    chattered, one touchdown every 0.6 us, on a 45 % robot under computed torque.)

    A foot whose points all take no normal impulse (or force) leaves the ground, so it takes no
    tangential one either: its x rows are dropped and the problem solved again.

    Args:
        rows: the (point, axis) rows, z and x (`contacts.constraint_rows`).
        G: (m, m) Delassus matrix J D^-1 J^T of the rows.
        c: (m,) the rows' velocity (or acceleration) without the contact.

    Returns:
        (the rows kept, their impulses or forces).
    """
    points = tuple(p for p, axis in rows if axis == Z)
    normal = np.array([axis == Z and not held_both_ways(p, points) for p, axis in rows], dtype=bool)
    x = solve_unilateral(G, c, normal)
    pushing = tuple(p for (p, axis), value in zip(rows, x, strict=True) if axis == Z and value > 0)
    if any(held_both_ways(p, points) and not held_both_ways(p, (*pushing, p)) for p in points):
        normal = np.array([axis == Z for _, axis in rows], dtype=bool)
        x = solve_unilateral(G, c, normal)
    pushed = {
        point_side(p) for (p, axis), value in zip(rows, x, strict=True) if axis == Z and value > 0
    }
    leaving = {point_side(p) for p, axis in rows if axis == X} - pushed
    if not leaving:
        return list(rows), x
    keep = [i for i, (p, axis) in enumerate(rows) if axis == Z or point_side(p) not in leaving]
    kept = [rows[i] for i in keep]
    return kept, solve_unilateral(G[np.ix_(keep, keep)], c[keep], normal[keep])
