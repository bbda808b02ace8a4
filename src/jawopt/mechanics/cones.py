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
of the geometric functions (docs/model.md §4.2: Mason's critical-polygon construction in
algebraic form — the projection of a critical-polygon vertex along the toppling cone
edge onto e_j is a root of one of these determinants).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.mechanics import kernels

__all__ = [
    "SEPARATION_ROOM",
    "cone_generators",
    "critical_values",
    "critical_values_reference",
    "det",
    "force_margin",
    "in_cone",
    "in_cone_reference",
    "jam_excluded",
    "subset_critical_values",
    "subset_dets",
    "tangent",
    "wrench",
]

_COEF_TOL = 1e-10
_DET_TOL = 1e-12
# how far outside the normalised cone a separating direction must put b before a test
# that uses one (see force_margin) decides without in_cone, whose tolerance band is ~1e-9
SEPARATION_ROOM = 1e-3

_R = TypeVar("_R")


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


def det(m: NDArray[np.float64]) -> NDArray[np.float64]:
    """Determinants of stacked small matrices (..., d, d), closed form for d <= 4.

    LAPACK's per-matrix LU dominates for many thousands of 3 × 3 systems; the cofactor
    formula is plain vectorised arithmetic.
    """
    d = m.shape[-1]
    if d == 1:
        return m[..., 0, 0]
    if d == 2:
        return m[..., 0, 0] * m[..., 1, 1] - m[..., 0, 1] * m[..., 1, 0]
    if d == 3:
        a, b, c = m[..., 0, 0], m[..., 0, 1], m[..., 0, 2]
        return (
            a * (m[..., 1, 1] * m[..., 2, 2] - m[..., 1, 2] * m[..., 2, 1])
            - b * (m[..., 1, 0] * m[..., 2, 2] - m[..., 1, 2] * m[..., 2, 0])
            + c * (m[..., 1, 0] * m[..., 2, 1] - m[..., 1, 1] * m[..., 2, 0])
        )
    if d == 4:
        out = np.zeros(m.shape[:-2])
        rest = m[..., 1:, :]
        for col in range(4):
            keep = [c for c in range(4) if c != col]
            sign = 1.0 if col % 2 == 0 else -1.0
            out = out + sign * m[..., 0, col] * det(rest[..., keep])
        return out
    return np.linalg.det(m)


def _cached_up_to(
    limit: int,
) -> Callable[[Callable[[int, int], _R]], Callable[[int, int], _R]]:
    """Memoise a plan builder f(k, d) for k <= ``limit`` only: the plans of the default
    design options (at most 27 columns) are kept for the process's life (a kept solver
    process serves many requests), larger ones — options asking for many modules give
    C(k, 4) growing as k⁴ — are built for the call and freed with it."""

    def wrap(build: Callable[[int, int], _R]) -> Callable[[int, int], _R]:
        cached = functools.cache(build)

        @functools.wraps(build)
        def plan(k: int, d: int) -> _R:
            return cached(k, d) if k <= limit else build(k, d)

        plan.cache_info, plan.cache_clear = (  # type: ignore[attr-defined]
            cached.cache_info,
            cached.cache_clear,
        )
        return plan

    return wrap


@_cached_up_to(32)
def _subsets(k: int, size: int) -> NDArray[np.intp]:
    """Every ``size``-subset of range(k), (C(k, size), size), in
    :func:`itertools.combinations` order: each (size − 1)-subset, in order, extended by
    every larger item in turn.

    >>> import itertools
    >>> bool(np.array_equal(_subsets(5, 3), list(itertools.combinations(range(5), 3))))
    True
    """
    if size == 0:
        return np.zeros((1, 0), dtype=np.intp)
    prev = _subsets(k, size - 1)
    last = prev[:, -1] if size > 1 else np.full(len(prev), -1, dtype=np.intp)
    count = k - 1 - last  # the items above each prefix's last
    rows = np.repeat(np.arange(len(prev)), count)
    start = np.cumsum(count) - count
    nxt = last[rows] + 1 + (np.arange(rows.size) - start[rows])
    return np.concatenate([prev[rows], nxt[:, None]], axis=1).astype(np.intp)


def _rank(combos: NDArray[np.intp], n: int) -> NDArray[np.intp]:
    """The position of each increasing combination (rows of ``combos``, r items of
    range(n)) in :func:`itertools.combinations` order: C(n, r) − 1 − Σ C(n − 1 − c_i,
    r − i) (lexicographic rank by the combinatorial number system).

    >>> subs = _subsets(6, 3)
    >>> bool(np.array_equal(_rank(subs, 6), np.arange(len(subs))))
    True
    """
    r = combos.shape[1]
    table = np.array([[math.comb(m, q) for q in range(r + 1)] for m in range(n + 1)])
    out = np.full(len(combos), math.comb(n, r) - 1, dtype=np.intp)
    for i in range(r):
        out -= table[n - 1 - combos[:, i], r - i]
    return out


def _drop_each(combos: NDArray[np.intp]) -> NDArray[np.intp]:
    """(S, r, r − 1): each combination without its p-th item, for every p."""
    r = combos.shape[1]
    keep = np.array([[q for q in range(r) if q != p] for p in range(r)], dtype=np.intp)
    return combos[:, keep]


@_cached_up_to(33)
def _minor_plan(ncols: int, d: int) -> tuple[tuple[NDArray[np.intp], NDArray[np.intp]], ...]:
    """Index plans for the minors of every column subset, built up one row at a time.

    Level r (2..d) holds the r × r minors of the bottom r rows for every r-subset of the
    columns (itertools.combinations order); per subset T and position p the plan gives the
    column T[p] and where T without T[p] sits in level r − 1 (Laplace along the top row).
    """
    plans = []
    for r in range(2, d + 1):
        col = _subsets(ncols, r)
        rest = _rank(_drop_each(col).reshape(-1, r - 1), ncols).reshape(-1, r)
        plans.append((col, rest))
    return tuple(plans)


def subset_dets(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """The determinant of every d-subset of the columns of (..., d, k) matrices.

    Returns (..., C(k, d)) in :func:`itertools.combinations` order.  Each minor of a level
    is shared by every larger subset that contains it, so the cost is that of C(k, d)
    determinants, not d! products each.
    """
    d, k = a.shape[-2:]
    level = a[..., d - 1, :]
    for r, (col, rest) in enumerate(_minor_plan(k, d), start=2):
        terms = a[..., d - r, :][..., col] * level[..., rest]  # (..., S, r)
        level = terms[..., 0::2].sum(axis=-1) - terms[..., 1::2].sum(axis=-1)
    return level


@_cached_up_to(32)
def _cramer_plan(k: int, d: int) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.float64]]:
    """For the augmented matrix [columns | b] (k + 1 columns): where each d-subset S of
    the columns sits among the subsets, and where S with its i-th column replaced by b
    sits, with the sign of moving b from place i to the end."""
    subs = _subsets(k, d)
    base = _rank(subs, k + 1)
    replaced = np.concatenate(
        [_drop_each(subs), np.full((len(subs), d, 1), k, dtype=np.intp)], axis=2
    )  # S without its i-th column, then b (column k), still increasing
    repl = _rank(replaced.reshape(-1, d), k + 1).reshape(-1, d)
    sign = np.array([(-1.0) ** (d - 1 - i) for i in range(d)])
    return base, repl, sign


def force_margin(weak: ArrayLike, strong: ArrayLike) -> NDArray[np.float64]:
    """How well a direction in the plane separates contact forces, per frame: the largest
    c over the candidate unit directions u with u·w >= 0 for every ``weak`` force
    direction w and c = min u·s over the ``strong`` ones (−inf when no candidate is
    allowed) — the best over all allowed u whenever that is positive, a lower bound
    otherwise (only a positive c decides anything).

    Parameters
    ----------
    weak : (V, K, 2) float, force directions that need only not oppose u (K >= 1)
    strong : (V, S, 2) float, force directions u must be strictly along (S >= 1); both
        are normalised here

    Returns
    -------
    (V,) float

    A cone test whose columns are built from these forces can use it (:func:`jam_excluded`,
    the pinch sets): the force rows of contact columns do not depend on where the
    contacts are, so a u with c > 0 separates every column set built from these forces,
    at any contact points.  The candidates contain the best u when c > 0
    (the strong directions then lie within less than a half-turn): min u·s is largest at
    the bisector of the two extreme strong directions when that is allowed, else at an
    end of the arc of allowed u — normal to a weak direction; so each strong direction,
    the bisector of each pair of them and the normals of the weak ones are tried
    (tested against a search over 20 000 directions).
    """
    weak, strong = (np.asarray(x, dtype=float) for x in (weak, strong))
    weak = weak / np.linalg.norm(weak, axis=2, keepdims=True)
    strong = strong / np.linalg.norm(strong, axis=2, keepdims=True)
    a, b = np.triu_indices(strong.shape[1])  # each direction (a = b) and each pair
    pairs = strong[:, a] + strong[:, b]
    pairs = pairs / np.maximum(np.linalg.norm(pairs, axis=2, keepdims=True), 1e-300)
    normal_to = tangent(weak)  # unit, as the weak directions are
    u = np.concatenate([pairs, normal_to, -normal_to], axis=1)
    dots = np.einsum("vkd,vcd->vck", weak, u)
    # a normal is orthogonal to its own direction: its rounded dot (±1e-17) must not
    # count it out, for it is the end of the arc where the best u often lies
    own = np.arange(weak.shape[1])
    dots[:, len(a) + own, own] = dots[:, len(a) + len(own) + own, own] = 0.0
    allowed = dots.min(axis=2) >= 0.0
    c = np.einsum("vkd,vcd->vck", strong, u).min(axis=2)
    return np.where(allowed, c, -np.inf).max(axis=1)


def jam_excluded(weak: ArrayLike, strong: ArrayLike) -> NDArray[np.bool_]:
    """Per frame, whether the forces alone show that no jam (wedge) is possible, wherever
    the contacts sit: b = (0, 0, 0, 1) outside the cone of the columns (w, 0) of the
    ``weak`` force directions (the table's cone edges, say) and (w, 1) of the ``strong``
    ones (the contacts that must carry a unit normal force in total).  Shapes as for
    :func:`force_margin`.

    A unit u in the plane with u·f >= 0 for the weak directions and c = min u·f > 0 over
    the strong ones gives t = (u_x, u_z, 0, −c) with tᵀcolumn >= 0 for every column and
    tᵀb = −c: b lies outside the cone by c/|t| in the normalised terms of :func:`in_cone`
    (whose tolerance band, coefficients above −1e-10 of unit columns, is ~1e-9 wide).
    Decided when c/|t| > ``SEPARATION_ROOM``, so a case the cone test calls marginal is
    never decided here.
    """
    c = force_margin(weak, strong)
    return c > SEPARATION_ROOM * np.sqrt(1.0 + c * c)


@_cached_up_to(32)
def _packed_minor_plan(
    ncols: int, d: int
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
    """:func:`_minor_plan` packed for the compiled kernel: every level's column and
    position rows stacked (padded to d wide) and the first row of each level."""
    plans = _minor_plan(ncols, d)
    total = sum(len(col) for col, _ in plans)
    cols = np.zeros((max(total, 1), d), dtype=np.intp)
    rests = np.zeros((max(total, 1), d), dtype=np.intp)
    starts = np.zeros(d, dtype=np.intp)
    pos = 0
    for r, (col, rest) in enumerate(plans, start=2):
        cols[pos : pos + len(col), :r] = col
        rests[pos : pos + len(col), :r] = rest
        pos += len(col)
        starts[r - 1] = pos
    return cols, rests, starts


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

    Notes
    -----
    Every d-subset is solved at once by Cramer's rule.  The determinants it needs — each
    subset's, and each subset's with one column replaced by b — are exactly the
    determinants of the d-subsets of the augmented matrix [columns | b], computed once
    each (:func:`subset_dets`).  Rows whose columns span fewer than d dimensions (every
    d-subset singular) fall back to least squares on the lower-dimensional faces.
    """
    b = np.asarray(b, dtype=float)
    g = np.asarray(columns, dtype=float)
    if kernels.ACTIVE and g.ndim == 3 and g.shape[0] > 0 and b.shape == g.shape[:2]:
        _, d, k = g.shape
        plan = _packed_minor_plan(k + 1, d)
        cramer = _cramer_plan(k, d) if k >= d else _NO_CRAMER
        ok, solid = kernels.cramer_in_cone(b, g, plan, cramer, tol, _DET_TOL)
        return _on_faces(ok, solid, g, b, tol, normalised=False)
    return in_cone_reference(b, g, tol=tol)


_NO_CRAMER = (np.zeros(0, dtype=np.intp), np.zeros((0, 1), dtype=np.intp), np.zeros(1))


def _normalised(
    g: NDArray[np.float64], b: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """The columns and b each scaled to unit length, and which b are zero (they stay
    zero)."""
    nb = np.linalg.norm(b, axis=1)
    zero_b = nb <= 1e-300
    b = b / np.where(zero_b, 1.0, nb)[:, None]
    g = g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-300)
    return g, b, zero_b


def _on_faces(
    ok: NDArray[np.bool_],
    solid: NDArray[np.bool_],
    g: NDArray[np.float64],
    b: NDArray[np.float64],
    tol: float,
    *,
    normalised: bool,
) -> NDArray[np.bool_]:
    """``ok`` with the rows whose generators span fewer than d dimensions (no d-subset
    nonsingular, not yet in the cone) decided on every smaller face; ``g`` and ``b`` are
    scaled to unit length here unless ``normalised``."""
    flat = ~ok & ~solid
    if flat.any():
        rows = np.flatnonzero(flat)
        gr, br = g[rows], b[rows]
        if not normalised:
            gr, br, _ = _normalised(gr, br)
        _, d, k = g.shape
        for size in range(min(d - 1, k), 0, -1):
            ok[rows] |= _in_face_cone(gr, br, size, tol)
    return ok


def in_cone_reference(
    b: ArrayLike, columns: ArrayLike, *, tol: float = _COEF_TOL
) -> NDArray[np.bool_]:
    """:func:`in_cone` in numpy: the reference the compiled kernel is tested against."""
    g, b, zero_b = _normalised(np.asarray(columns, dtype=float), np.asarray(b, dtype=float))
    bsz, d, k = g.shape
    ok = zero_b.copy()
    if k >= d:
        base, repl, sign = _cramer_plan(k, d)
        all_d = subset_dets(np.concatenate([g, b[:, :, None]], axis=2))  # (B, C(k+1, d))
        dets = all_d[:, base]  # (B, S)
        good = np.abs(dets) > _DET_TOL
        coef = all_d[:, repl] * sign / np.where(good, dets, 1.0)[:, :, None]
        ok |= np.any(good & np.all(coef >= -tol, axis=2), axis=1)
        solid = np.any(good, axis=1)
    else:
        solid = np.zeros(bsz, dtype=bool)
    return _on_faces(ok, solid, g, b, tol, normalised=True)


def _in_face_cone(
    g: NDArray[np.float64], b: NDArray[np.float64], size: int, tol: float
) -> NDArray[np.bool_]:
    """Whether b is a non-negative combination of some ``size`` linearly independent
    columns (least squares on every face at once, normal equations by Cramer's rule)."""
    idx = _subsets(g.shape[2], size)
    a = np.moveaxis(g[:, :, idx], 2, 1)  # (R, S, d, size)
    gram = np.einsum("rsdi,rsdj->rsij", a, a)
    rhs = np.einsum("rsdi,rd->rsi", a, b)
    dg = det(gram)
    good = np.abs(dg) > _DET_TOL
    x = np.empty(rhs.shape)
    for i in range(size):
        m = gram.copy()
        m[..., :, i] = rhs
        x[..., i] = det(m) / np.where(good, dg, 1.0)
    res = np.linalg.norm(np.einsum("rsdi,rsi->rsd", a, x) - b[:, None, :], axis=2)
    return np.any(good & (res <= 1e-9) & np.all(x >= -tol, axis=2), axis=1)


def subset_critical_values(
    columns_at: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    b: ArrayLike,
    lo: float,
    hi: float,
    degree: int,
) -> NDArray[np.float64]:
    """Every s in (lo, hi) where a Cramer determinant of the system [columns(s)] x = b
    vanishes, for every subset of the columns (one system; see :func:`critical_values`)."""
    if not hi > lo:
        return np.empty(0)
    ss = np.linspace(lo, hi, degree + 1)
    roots = critical_values(
        columns_at(ss)[None], np.asarray(b, dtype=float)[None], np.array([lo]), np.array([hi])
    )
    r = roots[0]
    return r[np.isfinite(r)]


def critical_values(
    cols: NDArray[np.float64],
    b: NDArray[np.float64],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Batched roots of every Cramer determinant, for V systems at once.

    Parameters
    ----------
    cols : (V, P, d, k) float
        The columns of each system sampled at P = degree + 1 equally spaced parameter values
        from lo to hi; each d × d determinant formed from them and b must be a polynomial of
        degree <= P − 1 (1 when one column moves affinely, 2 when two do).
    b : (V, d) float
    lo, hi : (V,) float

    Returns
    -------
    (V, R) float: the real roots in (lo, hi), NaN where a slot has none.  Lower-dimensional
    faces contribute the roots of the minors that decide whether b lies in their span.
    """
    nv, npts, d, k = cols.shape
    # k = 1 has one block of minors, which numpy's einsum below sums in another order
    # (the block is not contiguous); the engine's systems have k >= 2
    if (
        kernels.ACTIVE
        and nv > 0
        and npts in (2, 3)
        and 2 <= d <= 4
        and k >= 2
        and b.shape == (nv, d)
        and np.shape(lo) == np.shape(hi) == (nv,)
    ):
        return kernels.critical_roots(
            cols,
            b,
            lo,
            hi,
            _packed_minor_plan(k + 1, d),
            _packed_face_plan(k, d),
            _inverse_vandermonde(npts),
            critical_value_count(k, d),
        )
    return critical_values_reference(cols, b, lo, hi)


@functools.cache
def critical_value_count(k: int, d: int) -> int:
    """How many determinants :func:`critical_values` takes the roots of, for k columns in
    d rows: every Cramer determinant (when k >= d) and every face minor."""
    return (math.comb(k + 1, d) if k >= d else 0) + sum(
        math.comb(k, size) * math.comb(d, size + 1) for size in range(min(d - 1, k), 0, -1)
    )


@functools.cache
def _inverse_vandermonde(npts: int) -> NDArray[np.float64]:
    x = np.linspace(0.0, 1.0, npts)
    return np.asarray(np.linalg.inv(np.vander(x, npts)), dtype=np.float64)


@_cached_up_to(32)
def _packed_face_plan(
    k: int, d: int
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
    """The lower-dimensional faces of :func:`critical_values` packed for the kernel: the
    column subsets of every face size (largest first), the row subsets of their minors,
    and per size (size, first face, faces, first row subset, row subsets)."""
    faces, rows, plan = [], [], []
    nf = nr = 0
    for size in range(min(d - 1, k), 0, -1):
        idx, sub = _subsets(k, size), _subsets(d, size + 1)
        pad_i = np.zeros((len(idx), d), dtype=np.intp)
        pad_i[:, :size] = idx
        pad_r = np.zeros((len(sub), d), dtype=np.intp)
        pad_r[:, : size + 1] = sub
        faces.append(pad_i)
        rows.append(pad_r)
        plan.append((size, nf, len(idx), nr, len(sub)))
        nf += len(idx)
        nr += len(sub)
    return (
        np.concatenate(faces) if faces else np.zeros((1, d), dtype=np.intp),
        np.concatenate(rows) if rows else np.zeros((1, d), dtype=np.intp),
        np.asarray(plan, dtype=np.intp).reshape(-1, 5),
    )


def critical_values_reference(
    cols: NDArray[np.float64],
    b: NDArray[np.float64],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
) -> NDArray[np.float64]:
    """:func:`critical_values` in numpy: the reference the compiled kernel is tested
    against."""
    nv, npts, d, k = cols.shape
    vals = []
    if k >= d:  # every subset's determinant and its Cramer numerators: the d-subsets of [cols | b]
        bb = np.broadcast_to(b[:, None, :, None], (nv, npts, d, 1))
        vals.append(subset_dets(np.concatenate([cols, bb], axis=3)))
    for size in range(min(d - 1, k), 0, -1):  # b in the span of a face: (size+1)-minors
        idx = _subsets(k, size)
        face = np.moveaxis(cols[:, :, :, idx], 3, 2)  # (V, P, S, d, size)
        bb = np.broadcast_to(b[:, None, None, :, None], (nv, npts, len(idx), d, 1))
        aug = np.concatenate([face, bb], axis=4)
        rows = _subsets(d, size + 1)
        minors = aug[:, :, :, rows, :]  # (V, P, S, R, size+1, size+1)
        vals.append(det(minors).reshape(nv, npts, -1))
    v = np.concatenate(vals, axis=2)  # (V, P, Q)
    x = np.linspace(0.0, 1.0, npts)
    coef = np.einsum("ij,vjq->viq", np.linalg.inv(np.vander(x, npts)), v)  # highest power first
    scale = np.maximum(np.max(np.abs(v), axis=1, keepdims=True), 1e-300)
    coef = np.where(np.abs(coef) < 1e-12 * scale, 0.0, coef)
    with np.errstate(divide="ignore", invalid="ignore"):
        if npts == 2:
            a1, a0 = coef[:, 0], coef[:, 1]
            roots = np.where(a1 != 0, -a0 / a1, np.nan)[..., None]
        elif npts == 3:
            a2, a1, a0 = coef[:, 0], coef[:, 1], coef[:, 2]
            lin = np.where((a2 == 0) & (a1 != 0), -a0 / a1, np.nan)
            disc = a1**2 - 4 * a2 * a0
            sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
            q1 = np.where(a2 != 0, (-a1 + sq) / (2 * a2), np.nan)
            q2 = np.where(a2 != 0, (-a1 - sq) / (2 * a2), np.nan)
            roots = np.stack([lin, q1, q2], axis=-1)
        else:  # pragma: no cover - only degrees 1 and 2 occur
            raise ValueError(f"degree: expected 1 or 2, got {npts - 1}")
    roots = roots.reshape(nv, -1)
    z = lo[:, None] + roots * (hi - lo)[:, None]
    return np.where((z > lo[:, None]) & (z < hi[:, None]), z, np.nan)
