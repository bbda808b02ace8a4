"""Contact wrenches of frictionless point contacts (docs/model.md §6)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.errors import JawoptError
from jawopt.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = ["InvalidContactsError", "matrix_rank", "validate_wrench_matrix", "wrench_matrix"]


class InvalidContactsError(JawoptError, ValueError):
    """Contact points, normals or a wrench matrix that cannot be tested."""


def wrench_matrix(
    points: ArrayLike,
    normals: ArrayLike,
    *,
    center: ArrayLike | None = None,
    length: float | None = None,
) -> NDArray[np.float64]:
    """Wrench matrix of frictionless point contacts, (3, m) float.

    Column k is (n_x, n_z, (r_k × n_k) / L) for the unit inward normal n_k at point p_k,
    with r_k = p_k − center and a × b = a_x b_z − a_z b_x (counter-clockwise positive).
    Dividing the moment by the characteristic length L makes the rows commensurate.

    Parameters
    ----------
    points : (m, 2) float, contact points (x, z)
    normals : (m, 2) float, inward normals (need not be unit; they are normalised)
    center : (2,) float, optional
        Moment reference; default the mean of the points (makes margins invariant under
        rigid motions of the contact set).
    length : float, optional
        Characteristic length L; default the largest distance from ``center`` to a point
        (1 if all points coincide).

    Raises
    ------
    InvalidContactsError
        Mismatched or empty shapes, non-finite numbers, zero-length normals.
    """
    p = _array(points, "points")
    n = _array(normals, "normals")
    if p.shape != n.shape:
        raise InvalidContactsError(
            f"normals: expected one normal per point, shape {p.shape}, got {n.shape}"
        )
    norms = np.linalg.norm(n, axis=1)
    zero = np.flatnonzero(norms <= 1e-12 * max(1.0, float(norms.max())))
    if zero.size:
        raise InvalidContactsError(
            f"normals: normal {int(zero[0])} has zero length ({n[zero[0]].tolist()}); "
            "give the inward normal of the edge at each contact"
        )
    n = n / norms[:, None]
    c = p.mean(axis=0) if center is None else np.asarray(center, dtype=float).reshape(2)
    r = p - c
    if length is None:
        length = float(np.max(np.linalg.norm(r, axis=1))) or 1.0
    if not (np.isfinite(length) and length > 0):
        raise InvalidContactsError(f"length: expected a positive finite number, got {length!r}")
    torque = (r[:, 0] * n[:, 1] - r[:, 1] * n[:, 0]) / length
    return np.vstack([n[:, 0], n[:, 1], torque])


def _array(a: ArrayLike, name: str) -> NDArray[np.float64]:
    try:
        out = np.array(a, dtype=float)
    except (TypeError, ValueError):
        raise InvalidContactsError(f"{name}: expected an (m, 2) array of numbers") from None
    if out.ndim != 2 or out.shape[1] != 2:
        raise InvalidContactsError(f"{name}: expected an (m, 2) array, got shape {out.shape}")
    if out.shape[0] == 0:
        raise InvalidContactsError(f"{name}: the contact set is empty; give at least one contact")
    if not np.isfinite(out).all():
        raise InvalidContactsError(f"{name}: every coordinate must be finite, got NaN or inf")
    return out


def validate_wrench_matrix(wrenches: ArrayLike) -> NDArray[np.float64]:
    """Check a (3, m) wrench matrix: finite, m >= 1.  Returns a float copy."""
    try:
        w = np.array(wrenches, dtype=float)
    except (TypeError, ValueError):
        raise InvalidContactsError("wrenches: expected a (3, m) array of numbers") from None
    if w.ndim != 2 or w.shape[0] != 3:
        raise InvalidContactsError(
            f"wrenches: expected a (3, m) array, one column per contact, got shape {w.shape}"
        )
    if w.shape[1] == 0:
        raise InvalidContactsError("wrenches: the contact set is empty")
    if not np.isfinite(w).all():
        raise InvalidContactsError("wrenches: every entry must be finite, got NaN or inf")
    return w


def matrix_rank(
    w: NDArray[np.float64], tol: Tolerances = DEFAULT_TOLERANCES
) -> tuple[int, NDArray[np.float64]]:
    """Rank of a (3, m) matrix by relative singular values, and the left singular vectors.

    Returns
    -------
    rank : int
    u : (3, 3) float, left singular vectors, the last one spanning the smallest singular value
    """
    u, s, _ = np.linalg.svd(w, full_matrices=True)
    s_full = np.zeros(3)
    s_full[: s.size] = s
    top = s_full[0]
    rank = int(np.sum(s_full > tol.rank * top)) if top > 0 else 0
    return rank, u
