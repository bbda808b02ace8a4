"""Form closure of frictionless point contacts in the plane (docs/model.md §6).

A set of contacts immobilises a rigid part to first order (form closure) iff the origin
lies strictly inside the convex hull of their wrenches (Mishra, Schwartz & Sharir 1987).
Every backend shares the same front end:

* input checks and scaling (:func:`wrench_matrix`);
* flat sets decided before any backend runs: fewer than 4 contacts, rank W < 3, or
  columns on a plane that misses the origin are *not closed*;
* then one backend, chosen with ``method=``:

==================  ===================================================================
``"lp"`` (default)  balance LP (Lynch & Park, *Modern Robotics* §12.1.7) solved by
                    Clarabel's own API; margin = the least balancing weight, mean 1
``"lp-cvxpy"``      the same LP through cvxpy + Clarabel (readable reference, slower)
``"lp-inradius"``   inradius LP: largest octahedron about the origin in the hull, radius
                    r with r/√3 <= hull margin <= r (a quantitative LP score)
``"hull"``          qhull via scipy.spatial.ConvexHull; margin = distance from the
                    origin to the nearest facet (negative outside)
==================  ===================================================================

All four agree on the verdict away from the tolerance band; see ``docs/closure.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.closure._hull import closure_hull
from jawopt.closure._lp import (
    OUTSIDE_REASON,
    closure_clarabel,
    closure_cvxpy,
    inradius_clarabel,
    lp_bounds_outside,
)
from jawopt.closure._result import ClosureResult, ClosureStatus
from jawopt.closure._wrench import (
    InvalidContactsError,
    matrix_rank,
    validate_wrench_matrix,
    wrench_matrix,
)
from jawopt.errors import UnknownMethodError
from jawopt.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "ClosureResult",
    "ClosureStatus",
    "InvalidContactsError",
    "METHODS",
    "form_closure",
    "form_closure_batch",
    "form_closure_wrench",
    "lp_not_closed_by",
    "wrench_matrix",
]

Backend = Callable[[NDArray[np.float64], Tolerances], ClosureResult]

METHODS: dict[str, Backend] = {
    "lp": closure_clarabel,
    "lp-cvxpy": closure_cvxpy,
    "lp-inradius": inradius_clarabel,
    "hull": closure_hull,
}


def _backend(method: str) -> Backend:
    try:
        return METHODS[method]
    except (KeyError, TypeError):
        raise UnknownMethodError(
            f"method: expected one of {sorted(METHODS)}, got {method!r}",
            field="method",
        ) from None


def _flat(w: NDArray[np.float64], method: str, tol: Tolerances) -> ClosureResult | None:
    """The shared verdict for sets no backend needs to see, or None.

    A set whose columns are affinely flat (they lie in a plane: the centred matrix has
    σ_3 <= tol.rank · σ_1) has a hull with empty interior: never closed.  Affine rank 3
    implies rank 3, so the centred matrix decides it; the linear rank is computed only for
    the flat sets, to report it.  The singular values come from an SVD of the centred
    matrix, not from eigenvalues of its scatter matrix, which would square the condition
    number and lose σ_3 to round-off.
    """
    m = w.shape[1]
    centred = w - w.sum(axis=1, keepdims=True) / m
    if m >= 4 and _surely_solid(centred, tol):
        return None
    if m >= 4:
        s = np.linalg.svd(centred, compute_uv=False)
        if s[2] > tol.rank * s[0]:
            return None
    rank, u = matrix_rank(w, tol)
    if rank < 3:
        return ClosureResult(
            ClosureStatus.NOT_CLOSED,
            0.0,
            method,
            rank,
            direction=u[:, 2].copy(),
            reason=f"the wrenches span only {rank} dimension{'s' * (rank != 1)} of 3 (rank "
            f"{rank} < 3): some twist is resisted by no contact",
        )
    if m < 4:
        return ClosureResult(
            ClosureStatus.NOT_CLOSED,
            0.0,
            method,
            rank,
            direction=_plane_normal(w),
            reason=f"{m} contacts cannot enclose the origin: form closure in the plane needs at "
            "least 4",
        )
    _, u_aff = matrix_rank(centred, tol)
    t = u_aff[:, 2]
    t = t if float(np.mean(t @ w)) >= 0 else -t
    return ClosureResult(
        ClosureStatus.NOT_CLOSED,
        0.0,
        method,
        rank,
        direction=t.copy(),
        reason="the wrenches lie in a plane that misses the origin",
    )


_FAST_SOLID = 1e-8


def _surely_solid(centred: NDArray[np.float64], tol: Tolerances) -> bool:
    """Cheap sufficient test that the centred columns span 3 dimensions.

    With S = C Cᵀ (eigenvalues λ_1 >= λ_2 >= λ_3 = σ_i²): λ_3 >= det S / tr² S, so
    det S > 1e-8 tr³ S gives λ_3 > 1e-8 λ_1, i.e. σ_3 > 1e-4 σ_1 >= tol.rank σ_1.  The bound
    sits far above det's round-off (~1e-16 tr³), so it never passes a flat set.
    """
    if tol.rank > 1e-4:
        return False
    (a, b, c), (_, d, e), (_, _, f) = (centred @ centred.T).tolist()
    det = a * (d * f - e * e) - b * (b * f - e * c) + c * (b * e - d * c)
    return det > _FAST_SOLID * (a + d + f) ** 3


def _decide(w: NDArray[np.float64], method: str, tol: Tolerances) -> ClosureResult:
    flat = _flat(w, method, tol)
    return flat if flat is not None else METHODS[method](w, tol)


def _plane_normal(w: NDArray[np.float64]) -> NDArray[np.float64]:
    """For 3 independent wrenches: a unit t with tᵀw_k > 0 for all (t = W⁻ᵀ 1)."""
    t = np.linalg.solve(w.T, np.ones(3))
    return t / np.linalg.norm(t)


def form_closure_wrench(
    wrenches: ArrayLike, *, method: str = "lp", tol: Tolerances = DEFAULT_TOLERANCES
) -> ClosureResult:
    """Form closure of a wrench matrix.

    Parameters
    ----------
    wrenches : (3, m) float
        Columns (f_x, f_z, τ) of unit contact normals with commensurately scaled moments.
    method : {"lp", "lp-cvxpy", "lp-inradius", "hull"}
    tol : Tolerances

    Returns
    -------
    ClosureResult

    Examples
    --------
    Modern Robotics Example 12.7's planar wrench matrix is form-closed:

    >>> W = [[0, 0, -1, 2], [-1, 0, 1, 0], [0, -1, 0, 1]]
    >>> form_closure_wrench(W).status
    <ClosureStatus.CLOSED: 'closed'>
    """
    _backend(method)
    w = validate_wrench_matrix(wrenches)
    return _decide(w, method, tol)


def lp_not_closed_by(
    wrenches: ArrayLike,
    directions: Iterable[ArrayLike],
    *,
    tol: Tolerances = DEFAULT_TOLERANCES,
) -> ClosureResult | None:
    """The ``"lp"`` backend's verdict on a wrench matrix when it is *not closed* and one of
    ``directions`` proves it without solving the LP; None when none does.

    A flat set gets the shared verdict (as from :func:`form_closure_wrench`); a nearly
    flat one (σ_3 <= 1e-4 σ_1 of the centred columns) None.  Otherwise a unit t with
    tᵀw_k > 0 for every column bounds the balance LP's optimum s* from above
    (``lp_bounds_outside``); a bound below −1000 × ``tol.closure_lp`` (and −1e-6) leaves no
    doubt — Clarabel's answer is within ~1e-8 of s* — that the LP says NOT_CLOSED.  The
    result is that verdict with the LP's reason; its ``margin`` is the bound (s* is at
    most that) and its ``direction`` the separating t.  A search that tests many similar
    contact sets passes the directions earlier LPs returned: most sets that are not closed
    are refuted by one of them, or by a coordinate axis.

    >>> W = [[1, 0, 1, 2], [1, 1, 0, 1], [0, 1, 1, 1]]  # all in the open half-space x+y+z > 0
    >>> lp_not_closed_by(W, [[1, 1, 1]]).status
    <ClosureStatus.NOT_CLOSED: 'not closed'>
    """
    w = validate_wrench_matrix(wrenches)
    m = w.shape[1]
    if not (m >= 4 and _surely_solid(w - w.sum(axis=1, keepdims=True) / m, tol)):
        # the shared verdict of a flat set; None for a nearly flat one: the LP may find
        # it infeasible and say so in other words
        return _flat(w, "lp", tol)
    if not isinstance(directions, np.ndarray):
        directions = list(directions)
    t = np.asarray(directions, dtype=float).reshape(-1, 3)
    t = t / np.linalg.norm(t, axis=1, keepdims=True)
    bound = lp_bounds_outside(w, t)
    hits = np.flatnonzero(bound < -max(1e3 * tol.closure_lp, 1e-6))
    if not hits.size:
        return None
    k = int(hits[0])
    return ClosureResult(
        ClosureStatus.NOT_CLOSED,
        float(bound[k]),
        "lp",
        3,
        direction=t[k],
        reason=OUTSIDE_REASON,
    )


def form_closure(
    points: ArrayLike,
    normals: ArrayLike,
    *,
    method: str = "lp",
    tol: Tolerances = DEFAULT_TOLERANCES,
    center: ArrayLike | None = None,
    length: float | None = None,
) -> ClosureResult:
    """Form closure of frictionless point contacts on a planar part.

    Parameters
    ----------
    points : (m, 2) float, contact points (x, z)
    normals : (m, 2) float, inward contact normals (pointing into the part)
    method : {"lp", "lp-cvxpy", "lp-inradius", "hull"}, default "lp"
    tol : Tolerances
    center, length
        Moment reference and characteristic length; see :func:`wrench_matrix`.

    Returns
    -------
    ClosureResult
        A "no" is a status, never an exception.

    Raises
    ------
    InvalidContactsError
        Bad shapes, NaN, zero-length normals, an empty set.
    UnknownMethodError
    SolverError
        The LP solver failed to answer.

    See Also
    --------
    form_closure_wrench : the same test on a wrench matrix.
    form_closure_batch : many contact sets at once.

    Examples
    --------
    A unit square touched once on each side, left at height a = 0.2, right at b = 0.7,
    bottom at c = 0.3, top at e = 0.6, is closed iff (b − a)(c − e) < 0:

    >>> pts = [(0, 0.2), (1, 0.7), (0.3, 0), (0.6, 1)]
    >>> nrm = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    >>> form_closure(pts, nrm, method="hull").is_closed
    True
    """
    _backend(method)
    w = wrench_matrix(points, normals, center=center, length=length)
    return _decide(w, method, tol)


def form_closure_batch(
    wrench_sets: Iterable[ArrayLike],
    *,
    method: str = "lp",
    tol: Tolerances = DEFAULT_TOLERANCES,
) -> list[ClosureResult]:
    """Form closure of many wrench matrices; the same answers as one call each.

    Parameters
    ----------
    wrench_sets : (B, 3, m) float array, or a sequence of (3, m_b) arrays
    method, tol : as for :func:`form_closure_wrench`

    Notes
    -----
    For a stacked (B, 3, m) array the flatness checks (rank and affine rank by SVD) run
    vectorised over the batch; only the full-rank sets reach the backend.
    """
    backend = _backend(method)
    if isinstance(wrench_sets, np.ndarray) and wrench_sets.ndim == 3:
        stack = wrench_sets.astype(float)
        if stack.shape[1] != 3:
            raise InvalidContactsError(
                f"wrench_sets: expected a (B, 3, m) array, got shape {stack.shape}"
            )
        if not np.isfinite(stack).all():
            raise InvalidContactsError("wrench_sets: every entry must be finite, got NaN or inf")
        sets: Sequence[NDArray[np.float64]] = list(stack)
        needs_check = _batch_needs_backend(stack, tol)
    else:
        sets = [validate_wrench_matrix(w) for w in wrench_sets]
        needs_check = np.zeros(len(sets), dtype=bool)
    out = []
    for w, full in zip(sets, needs_check, strict=True):
        # sets the vectorised check passed are full-rank and not flat: straight to the backend
        out.append(backend(w, tol) if full else _decide(w, method, tol))
    return out


def _batch_needs_backend(stack: NDArray[np.float64], tol: Tolerances) -> NDArray[np.bool_]:
    """Vectorised :func:`_flat` screen: True where a set certainly reaches the backend."""
    if stack.shape[2] < 4:
        return np.zeros(len(stack), dtype=bool)
    centred = stack - stack.mean(axis=2, keepdims=True)
    s = np.linalg.svd(centred, compute_uv=False)
    return s[:, 2] > tol.rank * s[:, 0]
