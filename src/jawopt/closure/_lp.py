"""LP backends: Clarabel directly (fast path), Clarabel through cvxpy (reference).

The balance LP (Lynch & Park, *Modern Robotics* §12.1.7, with a max–min objective)::

    maximise s   subject to   W k = 0,   1ᵀk = m,   k_i >= s.

It is feasible whenever the columns of W do not lie in a plane missing the origin (the
caller rejects flat sets first), and its optimum s* is positive iff the origin is strictly
inside the hull of the columns: then k / s* >= 1 is Lynch & Park's certificate.  When
s* < 0 the dual's multipliers of W k = 0 give t with tᵀW > 0 (Farkas).

The inradius LP finds the largest octahedron (L1 ball) of radius r about the origin inside
the hull: each vertex ±r e_i is a convex combination of the columns::

    maximise r   subject to   W λ_j = r s_j,   1ᵀλ_j = 1,   λ_j >= 0   (j = 1..6).

The hull then contains the octahedron, hence the Euclidean ball of radius r/√3; and the
Euclidean ball of radius ρ about the origin that touches the nearest facet (the hull
backend's margin) contains ±ρ e_i, so ρ <= r.  Hence r/√3 <= ρ <= r.
"""

from __future__ import annotations

import functools
import threading
from typing import Any

import clarabel
import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from jawopt.closure._result import ClosureResult, ClosureStatus
from jawopt.errors import SolverError
from jawopt.tolerances import Tolerances

__all__ = [
    "OUTSIDE_REASON",
    "closure_clarabel",
    "closure_cvxpy",
    "inradius_clarabel",
    "lp_bounds_outside",
]

OUTSIDE_REASON = "no positive weights balance the wrenches: the origin is outside their hull"
_SOLVED = {clarabel.SolverStatus.Solved, clarabel.SolverStatus.AlmostSolved}
_INFEASIBLE = {clarabel.SolverStatus.PrimalInfeasible, clarabel.SolverStatus.AlmostPrimalInfeasible}
_SIGNS = np.vstack([np.eye(3), -np.eye(3)])  # the octahedron's vertex directions s_j


def _settings() -> clarabel.DefaultSettings:
    s = clarabel.DefaultSettings()
    s.verbose = False
    return s


def _unit(t: NDArray[np.float64], w: NDArray[np.float64]) -> NDArray[np.float64]:
    norm = float(np.linalg.norm(t))
    t = t / norm if norm > 0 else t
    # orient so that tᵀW >= 0 (the certificate's defining property)
    return t if np.min(t @ w) >= np.min(-t @ w) else -t


def _verdict(
    s_star: float,
    method: str,
    w: NDArray[np.float64],
    tol: Tolerances,
    k: NDArray[np.float64] | None = None,
    t: NDArray[np.float64] | None = None,
) -> ClosureResult:
    if s_star > tol.closure_lp:
        return ClosureResult(
            ClosureStatus.CLOSED,
            s_star,
            method,
            3,
            weights=None if k is None else k / s_star,
            reason=f"positive weights balance the wrenches (balance margin {s_star:.3g})",
        )
    if s_star >= -tol.closure_lp:
        return ClosureResult(
            ClosureStatus.MARGINAL,
            s_star,
            method,
            3,
            reason="the balancing weights reach zero: the origin lies on the wrench hull's "
            "boundary",
        )
    return ClosureResult(
        ClosureStatus.NOT_CLOSED,
        s_star,
        method,
        3,
        direction=None if t is None else _unit(t, w),
        reason=OUTSIDE_REASON,
    )


def lp_bounds_outside(w: NDArray[np.float64], t: NDArray[np.float64]) -> NDArray[np.float64]:
    """Upper bounds on the balance LP's optimum s*, one from each row t of ``t`` (k, 3)
    with tᵀw_k > 0 for every column (+inf for a row that does not separate).

    With a_k = tᵀw_k >= δ > 0 and A = max a_k > δ, every feasible (k, s) has
    s <= −δ / (A − δ): write k_k = s + r_k with r_k >= 0, so Σ r_k = m (1 − s), and
    0 = tᵀW k = s Σ a_k + Σ a_k r_k >= s Σ a_k + δ m (1 − s), i.e. s (Σ a_k − δ m) <= −δ m
    with Σ a_k − δ m <= m (A − δ).  (A = δ puts the columns on a plane that misses the
    origin: the flatness check decides those first.)
    """
    a = t @ w
    lo, hi = a.min(axis=1), a.max(axis=1)
    ok = (lo > 0) & (hi > lo)
    return np.where(ok, -lo / np.where(ok, hi - lo, 1.0), np.inf)


class _BalanceTemplate:
    """The balance LP's fixed structure for m contacts; only W's entries change per call."""

    def __init__(self, m: int):
        # per column k_i: rows 0..2 (W), 3 (sum), 4 + i (k_i >= s); column s: rows 4..4+m-1
        rows_k = np.column_stack([np.tile([0, 1, 2, 3], (m, 1)), 4 + np.arange(m)[:, None]])
        data_k = np.column_stack([np.zeros((m, 3)), np.ones(m), -np.ones(m)])
        indices = np.concatenate([rows_k.ravel(), 4 + np.arange(m)])
        data = np.concatenate([data_k.ravel(), np.ones(m)])
        indptr = np.concatenate([np.arange(0, 5 * m + 1, 5), [6 * m]])
        self.a = sparse.csc_matrix((data, indices, indptr), shape=(4 + m, m + 1))
        self.w_view = self.a.data[: 5 * m].reshape(m, 5)[:, :3]  # where Wᵀ goes
        self.b = np.zeros(4 + m)
        self.b[3] = m
        self.q = np.zeros(m + 1)
        self.q[-1] = -1.0
        self.p = sparse.csc_matrix((m + 1, m + 1))
        self.cones = [clarabel.ZeroConeT(4), clarabel.NonnegativeConeT(m)]
        self.settings = _settings()


_templates = threading.local()


def _balance_template(w: NDArray[np.float64]) -> _BalanceTemplate:
    """The per-thread template for w's size, with w written into its constraint matrix."""
    cache = _templates.__dict__.setdefault("by_m", {})
    m = w.shape[1]
    tpl = cache.get(m)
    if tpl is None:
        tpl = cache[m] = _BalanceTemplate(m)
    tpl.w_view[...] = w.T
    return tpl


def closure_clarabel(w: NDArray[np.float64], tol: Tolerances) -> ClosureResult:
    """Balance LP through Clarabel's own API (the fast path)."""
    m = w.shape[1]
    t = _balance_template(w)
    sol = clarabel.DefaultSolver(t.p, t.q, t.a, t.b, t.cones, t.settings).solve()
    z = np.asarray(sol.z)
    if sol.status in _SOLVED:
        x = np.asarray(sol.x)
        return _verdict(float(x[-1]), "lp", w, tol, k=x[:m], t=z[:3])
    if sol.status in _INFEASIBLE:  # only for sets the flatness check lets through by a hair
        return ClosureResult(
            ClosureStatus.NOT_CLOSED,
            -np.inf,
            "lp",
            3,
            direction=_unit(z[:3], w),
            reason="the wrenches lie in a plane that misses the origin",
        )
    raise SolverError(f"Clarabel failed on the balance LP: status {sol.status} (m = {m})")


@functools.lru_cache(maxsize=64)
def _cvxpy_problem(m: int) -> tuple[Any, Any, Any, Any]:  # cvxpy is untyped
    import cvxpy as cp  # imported lazily: cvxpy takes ~1 s to import

    w = cp.Parameter((3, m), name="W")
    k = cp.Variable(m, name="k")
    s = cp.Variable(name="s")
    problem = cp.Problem(cp.Maximize(s), [w @ k == 0, cp.sum(k) == m, k >= s])
    return problem, w, k, s


def closure_cvxpy(w: NDArray[np.float64], tol: Tolerances) -> ClosureResult:
    """Balance LP through cvxpy with Clarabel: readable reference, one problem per m, reused.

    Not thread-safe (the cached problem is shared); the web app solves in processes.
    """
    import cvxpy as cp

    m = w.shape[1]
    problem, wp, k, s = _cvxpy_problem(m)
    wp.value = w
    try:
        problem.solve(solver=cp.CLARABEL)
    except cp.error.SolverError as exc:
        raise SolverError(f"cvxpy/Clarabel failed on the balance LP: {exc}") from None
    if problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
        t = problem.constraints[0].dual_value
        return _verdict(
            float(s.value),
            "lp-cvxpy",
            w,
            tol,
            k=np.asarray(k.value),
            t=None if t is None else -np.asarray(t),
        )
    if problem.status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
        t = problem.constraints[0].dual_value
        return ClosureResult(
            ClosureStatus.NOT_CLOSED,
            -np.inf,
            "lp-cvxpy",
            3,
            direction=None if t is None else _unit(np.asarray(t), w),
            reason="the wrenches lie in a plane that misses the origin",
        )
    raise SolverError(f"cvxpy/Clarabel failed on the balance LP: status {problem.status}")


def inradius_clarabel(w: NDArray[np.float64], tol: Tolerances) -> ClosureResult:
    """Inradius (octahedron) LP through Clarabel: a margin comparable to the hull's."""
    m = w.shape[1]
    nvar = 6 * m + 1
    rows, cols, vals = [], [], []
    for j in range(6):
        base = j * m
        for i in range(3):  # W λ_j - r s_j = 0
            rows.append(np.full(m, 4 * j + i))
            cols.append(base + np.arange(m))
            vals.append(w[i])
        rows.append(np.full(m, 4 * j + 3))  # 1ᵀ λ_j = 1
        cols.append(base + np.arange(m))
        vals.append(np.ones(m))
        rows.append(4 * j + np.arange(3))
        cols.append(np.full(3, nvar - 1))
        vals.append(-_SIGNS[j])
    neq = 24
    rows.append(neq + np.arange(6 * m))  # -λ + slack = 0, slack >= 0
    cols.append(np.arange(6 * m))
    vals.append(-np.ones(6 * m))
    a = sparse.csc_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(neq + 6 * m, nvar),
    )
    b = np.zeros(neq + 6 * m)
    b[3:neq:4] = 1.0
    q = np.zeros(nvar)
    q[-1] = -1.0
    cones = [clarabel.ZeroConeT(neq), clarabel.NonnegativeConeT(6 * m)]
    sol = clarabel.DefaultSolver(
        sparse.csc_matrix((nvar, nvar)), q, a, b, cones, _settings()
    ).solve()
    z = np.asarray(sol.z)
    if sol.status in _SOLVED:
        r = float(sol.x[-1])
        if r > tol.closure:
            return ClosureResult(
                ClosureStatus.CLOSED,
                r,
                "lp-inradius",
                3,
                reason=f"an octahedron of radius {r:.3g} about the origin lies inside the "
                "wrench hull",
            )
        return ClosureResult(
            ClosureStatus.MARGINAL,
            r,
            "lp-inradius",
            3,
            reason="the origin lies on the wrench hull's boundary (within the tolerance)",
        )
    if sol.status in _INFEASIBLE:
        t = z[:neq].reshape(6, 4)[:, :3].sum(axis=0)
        return ClosureResult(
            ClosureStatus.NOT_CLOSED,
            -np.inf,
            "lp-inradius",
            3,
            direction=_unit(t, w),
            reason="the origin is outside the wrench hull (no octahedron about it fits inside)",
        )
    # The inradius LP is infeasible whenever the origin is outside the hull, and Clarabel
    # can stall on one that is only just infeasible (the origin ~1e-5 outside: found by
    # the backend-agreement property test).  The balance LP is well posed there: when it
    # finds the origin outside, that is the answer; otherwise the margin is unknown.
    balance = closure_clarabel(w, tol)
    if balance.status is ClosureStatus.NOT_CLOSED:
        return ClosureResult(
            ClosureStatus.NOT_CLOSED,
            -np.inf,
            "lp-inradius",
            balance.rank,
            direction=balance.direction,
            reason="the origin is outside the wrench hull (decided by the balance LP: the "
            f"inradius LP stopped with {sol.status}, as it can when the origin is just "
            "outside)",
        )
    raise SolverError(
        f"Clarabel failed on the inradius LP: status {sol.status} (m = {m}), and the balance "
        f"LP's verdict is {balance.status.value!r}; use method 'lp' or 'hull' for this set"
    )
