"""Friction cones, force wrenches and closed-form cone membership (no LP).

A contact force on the part is f = N n + T t with t = n turned +90°.  Sliding with
relative velocity of the part along +t (σ = +1) gives T = −μN, so the force lies on the
single cone edge d = n − σ μ t; sticking (σ = 0) allows the whole cone between n ± μ t.
A force f at point r (relative to the pivot P) has the wrench (f_x, f_z, r × f / L), with
a × b = a_x b_z − a_z b_x (counter-clockwise positive) and L the part's scale.

Whether a set of forces can balance a given load is a cone-membership question: is b a
non-negative combination of the generator columns?  :func:`in_cone` answers it in closed
form by Carathéodory: b is in the cone of the columns iff it is in the cone of some d
linearly independent ones (d = 3 here, or 4 for normalised wedge problems), found by
Cramer's rule over every d-subset.  The determinants of those subsets, as functions of
a tip's height, are what :func:`subset_critical_values` turns into the exact breakpoints
of the geometric functions (MODEL.md §4.2: Mason's critical-polygon construction in
algebraic form — the projection of a critical-polygon vertex along the toppling cone
edge onto e_j is a root of one of these determinants).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "cone_generators",
    "in_cone",
    "subset_critical_values",
    "tangent",
    "wrench",
]

_COEF_TOL = 1e-10
_DET_TOL = 1e-12


def tangent(n: ArrayLike) -> NDArray[np.float64]:
    """t = n turned +90°, (..., 2)."""
    n = np.asarray(n, dtype=float)
    return np.stack([-n[..., 1], n[..., 0]], axis=-1)


def cone_generators(n: ArrayLike, mu: float, sigma: int) -> list[NDArray[np.float64]]:
    """Force directions allowed at a contact: one cone edge when sliding, two when sticking.

    Parameters
    ----------
    n : (2,) float, unit inward normal
    mu : float, friction coefficient
    sigma : {-1, 0, +1}, sign of the part's velocity relative to the other body along t
    """
    n = np.asarray(n, dtype=float)
    t = tangent(n)
    if sigma > 0:
        return [n - mu * t]
    if sigma < 0:
        return [n + mu * t]
    if mu == 0:
        return [n]
    return [n - mu * t, n + mu * t]


def wrench(f: ArrayLike, r: ArrayLike, scale: float = 1.0) -> NDArray[np.float64]:
    """(f_x, f_z, (r × f)/scale) for forces (..., 2) at points (..., 2) -> (..., 3)."""
    f = np.asarray(f, dtype=float)
    r = np.asarray(r, dtype=float)
    m = (r[..., 0] * f[..., 1] - r[..., 1] * f[..., 0]) / scale
    return np.concatenate([f, m[..., None]], axis=-1)


def _subsets(k: int, d: int) -> list[tuple[int, ...]]:
    return list(itertools.combinations(range(k), min(d, k)))


def in_cone(b: ArrayLike, columns: ArrayLike, *, tol: float = _COEF_TOL) -> NDArray[np.bool_]:
    """Whether b is a non-negative combination of the columns, batched.

    Parameters
    ----------
    b : (B, d) float
    columns : (B, d, k) float
    tol : float
        Coefficients above −tol (after normalising b and the columns) count as
        non-negative.

    Returns
    -------
    (B,) bool
    """
    b = np.asarray(b, dtype=float)
    g = np.asarray(columns, dtype=float)
    nb = np.linalg.norm(b, axis=1)
    zero_b = nb <= 1e-300
    b = b / np.where(zero_b, 1.0, nb)[:, None]
    g = g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-300)
    bsz, d, k = g.shape
    ok = zero_b.copy()
    for size in range(min(d, k), 0, -1):
        for idx in itertools.combinations(range(k), size):
            sub = g[:, :, idx]
            if size == d:
                det = np.linalg.det(sub)
                good = np.abs(det) > _DET_TOL
                coef = np.empty((bsz, size))
                for i in range(size):
                    m = sub.copy()
                    m[:, :, i] = b
                    coef[:, i] = np.linalg.det(m) / np.where(good, det, 1.0)
                ok |= good & np.all(coef >= -tol, axis=1)
            else:  # lower-dimensional faces: least squares, then check the residual
                x, res = _lstsq(sub, b)
                ok |= (res <= 1e-9) & np.all(x >= -tol, axis=1)
        if ok.all():
            break
    return ok


def _lstsq(a: NDArray[np.float64], b: NDArray[np.float64]):
    pinv = np.linalg.pinv(a)  # (B, size, d)
    x = np.einsum("bij,bj->bi", pinv, b)
    res = np.linalg.norm(np.einsum("bij,bj->bi", a, x) - b, axis=1)
    return x, res


def subset_critical_values(
    columns_at: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    b: ArrayLike,
    lo: float,
    hi: float,
    degree: int,
) -> NDArray[np.float64]:
    """Every s in (lo, hi) where a Cramer determinant of the system [columns(s)] x = b
    vanishes, for every d-subset of the columns.

    ``columns_at(s)`` gives (S, d, k) columns for (S,) parameter values; each column must
    be a polynomial of degree <= ``degree`` in s, and ``b`` (d,) constant.  A d × d
    determinant with c moving columns is then a polynomial of degree <= c·degree; it is
    recovered exactly by sampling and its real roots are returned.
    """
    b = np.asarray(b, dtype=float)
    probe = columns_at(np.array([lo]))
    d, k = probe.shape[1], probe.shape[2]
    deg = degree * min(d, k)
    ss = np.linspace(lo, hi, deg + 1) if hi > lo else np.array([lo])
    cols = columns_at(ss)  # (S, d, k)
    roots: list[float] = []
    for size in range(min(d, k), 0, -1):
        for idx in itertools.combinations(range(k), size):
            sub = cols[:, :, idx]
            mats = [sub]
            if size == d:
                for i in range(size):
                    m = sub.copy()
                    m[:, :, i] = b
                    mats.append(m)
                vals = [np.linalg.det(m) for m in mats]
            else:  # a face of lower dimension: b in its span where a (size+1)-minor vanishes
                aug = np.concatenate([sub, np.broadcast_to(b[None, :, None], (len(ss), d, 1))], 2)
                vals = [np.linalg.det(aug[:, rows, :]) for rows in
                        itertools.combinations(range(d), size + 1)]
            for v in vals:
                roots.extend(_poly_roots(ss, v, lo, hi))
    return np.asarray(roots, dtype=float)


def _poly_roots(ss, vals, lo, hi) -> list[float]:
    if ss.size < 2:
        return []
    coef = np.polyfit(ss - lo, vals, ss.size - 1)
    scale = max(np.max(np.abs(vals)), 1e-300)
    coef[np.abs(coef) < 1e-13 * scale] = 0.0
    coef = np.trim_zeros(coef, "f")
    if coef.size <= 1:
        return []
    r = np.roots(coef)
    r = r[np.abs(r.imag) <= 1e-9 * (1 + np.abs(r.real))].real + lo
    return [float(x) for x in r if lo < x < hi]
