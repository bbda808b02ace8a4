"""Compiled kernels of the mechanics' hot loops (numba), beside their numpy references.

The profile of a design is flat, and much of it is numpy's per-call overhead on small
batches: the cone test (:func:`jawopt.mechanics.cones.in_cone`) is called some 500
times per 10-gon design, most calls with fewer than 50 rows of 3 × 4 systems, each
paying ~0.25 ms of array set-up for a few microseconds of arithmetic.  A kernel here does
the same arithmetic in the same order on one row at a time, so its answers are those of
the reference bit for bit (``tests/mechanics/test_kernels.py`` compares them on random
and degenerate systems and on whole designs); the reference stays the specification.

**When they are used.**  Importing numba and loading the compiled code costs a process
about half a second, ten designs' worth of what the kernels save, so a process that
designs once (``jawopt solve``) runs the numpy references and never imports numba.  The
kernels are switched on (:func:`activate`) by work that repeats: a process's second
:func:`jawopt.design_jaws` call, a rotation map, the web tool's solver warm-up.  The
answers are the same either way, so when they come on does not matter to a result.
``JAWOPT_KERNELS`` overrides it: ``numpy`` never, ``numba`` from the first design,
``auto`` (the default) as above.

The compiled code is cached on disk (``cache=True``: numba's ``__pycache__`` beside this
file, or a user-wide cache where that is not writable), so only the first process ever
compiles it (5–8 s of CPU); :func:`activate` compiles (or loads) every kernel at once.
"""

from __future__ import annotations

import os
import threading
import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "ACTIVE",
    "MODE",
    "activate",
    "columns",
    "cramer_in_cone",
    "critical_roots",
    "note_design",
    "warm",
]

_MODES = ("auto", "numba", "numpy")
MODE: str = os.environ.get("JAWOPT_KERNELS", "auto").strip().lower() or "auto"
"""``JAWOPT_KERNELS``: ``auto`` (default), ``numba`` or ``numpy`` (see the module text)."""
if MODE not in _MODES:
    warnings.warn(
        f"JAWOPT_KERNELS: expected one of {', '.join(_MODES)}, got {MODE!r}; using 'auto' "
        "(set it to 'numpy' to keep the compiled kernels off)",
        RuntimeWarning,
        stacklevel=1,
    )
    MODE = "auto"

ACTIVE: bool = False
"""Whether the compiled kernels are in use now; every caller tests it and otherwise runs
its numpy reference."""

_KERNELS: list[str] = []  # the functions marked @_njit, compiled by activate()
_lock = threading.Lock()
_designs = 0
_state = "new"  # "new", "compiled" or "unavailable" (numba missing, or it could not compile)


def activate() -> bool:
    """Compile (or load from the cache) every kernel and use them from now on, unless
    ``JAWOPT_KERNELS=numpy``; returns whether they are on.

    Every kernel is compiled here, for the one argument type each is ever called with (the
    wrappers pass writable C arrays), so no later call compiles or touches numba's cache.
    If numba cannot be imported or cannot compile and cache them (no writable cache
    directory, a full disk), the kernels stay off and the numpy references run: the same
    answers, only slower."""
    global ACTIVE, _state
    if ACTIVE or MODE == "numpy":
        return ACTIVE
    with _lock:
        if _state == "new":
            _state = "compiled" if _compile() else "unavailable"
        ACTIVE = _state == "compiled"
    return ACTIVE


def _compile() -> bool:
    space = globals()
    plain = {name: space[name] for name in _KERNELS}
    try:
        import numba

        # every one replaced before any is compiled (at its first call, in _exercise), so a
        # kernel calling another finds the compiled one
        for name in _KERNELS:
            space[name] = numba.njit(cache=True, nogil=True)(plain[name])
        _exercise()
    except Exception:  # any failure leaves the references in charge
        space.update(plain)
        return False
    return True


def note_design() -> None:
    """Count a design call: the second one in a process switches the kernels on
    (``auto``); with ``JAWOPT_KERNELS=numba`` the first does."""
    global _designs
    _designs += 1
    if not ACTIVE and (MODE == "numba" or (MODE == "auto" and _designs >= 2)):
        activate()


def _njit(fn: Any) -> Any:
    """Marks a kernel: :func:`activate` compiles it (``_KERNELS`` lists them)."""
    _KERNELS.append(fn.__name__)
    return fn


def _c(x: Any, dtype: Any = np.float64) -> Any:
    """``x`` as the one array type a kernel is compiled for: C-ordered and writable (a
    read-only view, such as a broadcast, is copied), of ``dtype``."""
    return np.require(x, dtype=dtype, requirements=["C", "W"])


@_njit
def _cramer_rows(
    b: NDArray[np.float64],
    g: NDArray[np.float64],
    cols: NDArray[np.intp],
    rests: NDArray[np.intp],
    starts: NDArray[np.intp],
    base: NDArray[np.intp],
    repl: NDArray[np.intp],
    sign: NDArray[np.float64],
    tol: float,
    det_tol: float,
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:  # pragma: no cover
    """Per row: whether b is zero or some d-subset of the columns solves the system with
    coefficients above −tol, and whether some d-subset is nonsingular — the numpy
    reference's ``ok`` (before its lower-dimensional fallback) and ``solid``, with its
    operations in its order (normalising by the Euclidean norms, summed in index order;
    the minors level by level along ``cols``/``rests``; coef = (numerator · sign) / det).
    """
    nrows, d, k = g.shape
    kk = k + 1
    nsub = base.shape[0]
    ok = np.zeros(nrows, dtype=np.bool_)
    solid = np.zeros(nrows, dtype=np.bool_)
    aug = np.empty((d, kk))
    level, nxt = _level_buffers(starts, d, kk)
    for row in range(nrows):
        s = b[row, 0] * b[row, 0]
        for i in range(1, d):
            s = s + b[row, i] * b[row, i]
        nb = np.sqrt(s)
        zb = nb <= 1e-300
        div = 1.0 if zb else nb
        for i in range(d):
            aug[i, k] = b[row, i] / div
        for c in range(k):
            s = g[row, 0, c] * g[row, 0, c]
            for i in range(1, d):
                s = s + g[row, i, c] * g[row, i, c]
            nc = max(np.sqrt(s), 1e-300)
            for i in range(d):
                aug[i, c] = g[row, i, c] / nc
        if k < d:
            ok[row] = zb
            continue
        _minors_into(aug, cols, rests, starts, level, nxt)
        found = zb
        any_good = False
        for q in range(nsub):
            det = level[base[q]]
            if not abs(det) > det_tol:
                continue
            any_good = True
            if found:
                continue
            inside = True
            for p in range(d):
                if not (level[repl[q, p]] * sign[p]) / det >= -tol:
                    inside = False
                    break
            if inside:
                found = True
        ok[row] = found
        solid[row] = any_good
    return ok, solid


@_njit
def _level_buffers(
    starts: NDArray[np.intp], d: int, m: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:  # pragma: no cover
    """Scratch for :func:`_minors_into` on a (d, m) matrix: two arrays as long as the
    plan's widest level (its first level has m entries)."""
    width = m
    for r in range(2, d + 1):
        width = max(width, starts[r - 1] - starts[r - 2])
    return np.empty(width), np.empty(width)


@_njit
def _minors_into(
    top_rows: NDArray[np.float64],
    cols: NDArray[np.intp],
    rests: NDArray[np.intp],
    starts: NDArray[np.intp],
    level: NDArray[np.float64],
    nxt: NDArray[np.float64],
) -> None:  # pragma: no cover
    """The determinants of every d-subset of the columns of the (d, m) matrix
    ``top_rows``, into ``level`` (:func:`jawopt.mechanics.cones.subset_dets`, its order)."""
    d, m = top_rows.shape
    for c in range(m):
        level[c] = top_rows[d - 1, c]
    for r in range(2, d + 1):
        lo, hi = starts[r - 2], starts[r - 1]
        for q in range(hi - lo):
            even = top_rows[d - r, cols[lo + q, 0]] * level[rests[lo + q, 0]]
            odd = top_rows[d - r, cols[lo + q, 1]] * level[rests[lo + q, 1]]
            for p in range(2, r):
                t = top_rows[d - r, cols[lo + q, p]] * level[rests[lo + q, p]]
                if p % 2 == 0:
                    even = even + t
                else:
                    odd = odd + t
            nxt[q] = even - odd
        for q in range(hi - lo):
            level[q] = nxt[q]


@_njit
def _det3(m: NDArray[np.float64]) -> float:  # pragma: no cover
    return (
        m[0, 0] * (m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1])
        - m[0, 1] * (m[1, 0] * m[2, 2] - m[1, 2] * m[2, 0])
        + m[0, 2] * (m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0])
    )


@_njit
def _det(m: NDArray[np.float64], sub: NDArray[np.float64]) -> float:  # pragma: no cover
    """:func:`jawopt.mechanics.cones.det` of one 2 × 2, 3 × 3 or 4 × 4 matrix, its order
    (``sub``: a 3 × 3 scratch matrix for the 4 × 4 cofactors)."""
    d = m.shape[0]
    if d == 2:
        return m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]
    if d == 3:
        return _det3(m)
    out = 0.0
    for col in range(4):
        w = 0
        for c in range(4):
            if c != col:
                for i in range(3):
                    sub[i, w] = m[i + 1, c]
                w += 1
        sign = 1.0 if col % 2 == 0 else -1.0
        out = out + sign * m[0, col] * _det3(sub)
    return out


@_njit
def _critical_rows(
    cols: NDArray[np.float64],
    b: NDArray[np.float64],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    mcols: NDArray[np.intp],
    mrests: NDArray[np.intp],
    mstarts: NDArray[np.intp],
    faces: NDArray[np.intp],
    face_rows: NDArray[np.intp],
    face_plan: NDArray[np.intp],
    vinv: NDArray[np.float64],
    nq: int,
) -> NDArray[np.float64]:  # pragma: no cover
    """:func:`jawopt.mechanics.cones.critical_values` row by row, in its order: the values
    of every Cramer determinant and face minor at the P sample points, the polynomial's
    coefficients through the inverse Vandermonde matrix, small ones zeroed, the real
    roots of degree 1 or 2 mapped from [0, 1] to (lo, hi), NaN where a slot has none.
    ``face_plan`` rows: (size, first face, face count, first row subset, row count)."""
    nv, npts, d, k = cols.shape
    per = 1 if npts == 2 else 3
    out = np.full((nv, nq * per), np.nan)
    vals = np.empty((npts, nq))
    aug = np.empty((d, k + 1))
    level, nxt = _level_buffers(mstarts, d, k + 1)
    buf = np.empty((d + 1, d + 1))
    sub = np.empty((3, 3))
    coef = np.empty(npts)
    roots = np.empty(3)
    for v in range(nv):
        for p in range(npts):
            q0 = 0
            if k >= d:
                for i in range(d):
                    for c in range(k):
                        aug[i, c] = cols[v, p, i, c]
                    aug[i, k] = b[v, i]
                _minors_into(aug, mcols, mrests, mstarts, level, nxt)
                nsub = mstarts[d - 1] - mstarts[d - 2] if d >= 2 else 0
                for q in range(nsub):
                    vals[p, q0 + q] = level[q]
                q0 += nsub
            for f in range(face_plan.shape[0]):
                size = face_plan[f, 0]
                fs, fn = face_plan[f, 1], face_plan[f, 2]
                rs, rn = face_plan[f, 3], face_plan[f, 4]
                m = buf[: size + 1, : size + 1]
                for s in range(fn):
                    for rr in range(rn):
                        for a in range(size + 1):
                            row = face_rows[rs + rr, a]
                            for c in range(size):
                                m[a, c] = cols[v, p, row, faces[fs + s, c]]
                            m[a, size] = b[v, row]
                        vals[p, q0] = _det(m, sub)
                        q0 += 1
        for q in range(nq):
            scale = abs(vals[0, q])
            for p in range(1, npts):
                scale = max(scale, abs(vals[p, q]))
            scale = max(scale, 1e-300)
            for i in range(npts):
                acc = vinv[i, 0] * vals[0, q]
                for j in range(1, npts):
                    acc = acc + vinv[i, j] * vals[j, q]
                coef[i] = 0.0 if abs(acc) < 1e-12 * scale else acc
            span = hi[v] - lo[v]
            if npts == 2:
                a1, a0 = coef[0], coef[1]
                root = -a0 / a1 if a1 != 0 else np.nan
                z = lo[v] + root * span
                if z > lo[v] and z < hi[v]:
                    out[v, q] = z
            else:
                a2, a1, a0 = coef[0], coef[1], coef[2]
                roots[:] = np.nan
                if a2 == 0 and a1 != 0:
                    roots[0] = -a0 / a1
                if a2 != 0:
                    disc = a1 * a1 - 4 * a2 * a0
                    if disc >= 0:
                        sq = np.sqrt(disc)
                        roots[1] = (-a1 + sq) / (2 * a2)
                        roots[2] = (-a1 - sq) / (2 * a2)
                for t in range(3):
                    z = lo[v] + roots[t] * span
                    if z > lo[v] and z < hi[v]:
                        out[v, 3 * q + t] = z
    return out


def critical_roots(
    cols: NDArray[np.float64],
    b: NDArray[np.float64],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    plan: tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]],
    face_plan: tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]],
    vinv: NDArray[np.float64],
    nq: int,
) -> NDArray[np.float64]:
    """:func:`_critical_rows` on (V, P, d, k) sampled columns, (V, d) loads and (V,)
    parameter ranges, with the minor plan of the (d, k + 1) augmented matrices, the packed
    face plan (faces, their row subsets, one row per face size) and the inverse
    Vandermonde matrix of the P sample points; ``nq`` determinants in all."""
    mcols, mrests, mstarts = plan
    faces, face_rows, rows_plan = face_plan
    return _critical_rows(
        _c(cols),
        _c(b),
        _c(lo),
        _c(hi),
        _c(mcols, np.intp),
        _c(mrests, np.intp),
        _c(mstarts, np.intp),
        _c(faces, np.intp),
        _c(face_rows, np.intp),
        _c(rows_plan, np.intp),
        _c(vinv),
        int(nq),
    )


@_njit
def _columns_rows(
    p0: NDArray[np.float64],
    u: NDArray[np.float64],
    p_ap: NDArray[np.float64],
    n_i: NDArray[np.float64],
    n_j: NDArray[np.float64],
    mu_s: NDArray[np.float64],
    mu_t: NDArray[np.float64],
    v: NDArray[np.intp],
    z: NDArray[np.float64],
    sig_p: NDArray[np.float64],
    sig_a: NDArray[np.float64],
    sig_ap: NDArray[np.float64],
    scale: float,
    table: bool,
) -> NDArray[np.float64]:  # pragma: no cover
    """:func:`jawopt.mechanics.functions._columns` row by row, in its order: per contact
    (P on the table when ``table``, A′, A at p0 + z u) its two cone generators
    n − (μ s) t (s = ±1 for the two edges when sticking, σ twice when sliding; t = n
    turned +90°) and their wrenches (f_x, f_z, (r_x f_z − r_z f_x) / scale)."""
    rows = v.shape[0]
    first = 1 if table else 0
    out = np.empty((rows, 3, 2 * (first + 2)))
    for q in range(rows):
        f = v[q]
        pax = p0[f, 0] + z[q] * u[f, 0]
        paz = p0[f, 1] + z[q] * u[f, 1]
        for c in range(first + 2):
            if c == 0 and table:
                nx, nz, mu, sg, rx, rz = 0.0, 1.0, mu_s[f], sig_p[q], 0.0, 0.0
            elif c == first:
                nx, nz, mu, sg = n_i[f, 0], n_i[f, 1], mu_t[f], sig_ap[q]
                rx, rz = p_ap[f, 0], p_ap[f, 1]
            else:
                nx, nz, mu, sg, rx, rz = n_j[f, 0], n_j[f, 1], mu_t[f], sig_a[q], pax, paz
            tx, tz = -nz, nx
            for e in range(2):
                s = (1.0 if e == 0 else -1.0) if sg == 0 else sg
                ms = mu * s
                gx = nx - ms * tx
                gz = nz - ms * tz
                col = 2 * c + e
                out[q, 0, col] = gx
                out[q, 1, col] = gz
                out[q, 2, col] = (rx * gz - rz * gx) / scale
    return out


def columns(
    f: Any,
    v: NDArray[np.intp],
    z: NDArray[np.float64],
    sig_p: NDArray[np.float64],
    sig_a: NDArray[np.float64],
    sig_ap: NDArray[np.float64],
    scale: float,
    table: bool,
) -> NDArray[np.float64]:
    """:func:`_columns_rows` on a toppling frame set ``f`` (``functions._Frames``)."""
    return _columns_rows(
        _c(f.p0),
        _c(f.u),
        _c(f.p_ap),
        _c(f.n_i),
        _c(f.n_j),
        _c(f.mu_s),
        _c(f.mu_t),
        _c(v, np.intp),
        _c(z),
        _c(np.broadcast_to(sig_p, v.shape)),
        _c(np.broadcast_to(sig_a, v.shape)),
        _c(np.broadcast_to(sig_ap, v.shape)),
        float(scale),
        bool(table),
    )


def cramer_in_cone(
    b: NDArray[np.float64],
    g: NDArray[np.float64],
    plan: tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]],
    cramer: tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.float64]],
    tol: float,
    det_tol: float,
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """:func:`_cramer_rows` on (B, d) loads ``b`` and (B, d, k) columns ``g`` (not yet
    normalised), with the minor plan of the augmented (d, k + 1) matrices (``plan``:
    packed columns, positions in the level below and each level's first row) and the
    Cramer plan (``cramer``: the subsets' places, their numerators' places and signs)."""
    cols, rests, starts = plan
    base, repl, sign = cramer
    return _cramer_rows(
        _c(b),
        _c(g),
        _c(cols, np.intp),
        _c(rests, np.intp),
        _c(starts, np.intp),
        _c(base, np.intp),
        _c(repl, np.intp),
        _c(sign),
        float(tol),
        float(det_tol),
    )


def warm() -> None:
    """Switch the kernels on now (compiled, or loaded from the cache), so that no request
    pays for it."""
    activate()


def _exercise() -> None:
    """Call every kernel once, through its wrapper, so that each is compiled (or loaded
    from the cache) now, for the argument types the engine passes."""
    from jawopt.mechanics import cones

    rng = np.random.default_rng(0)
    for d, k in ((3, 4), (4, 6), (3, 2)):
        cramer = cones._cramer_plan(k, d) if k >= d else cones._NO_CRAMER
        cramer_in_cone(
            rng.standard_normal((2, d)),
            rng.standard_normal((2, d, k)),
            cones._packed_minor_plan(k + 1, d),
            cramer,
            1e-10,
            1e-12,
        )
    for npts in (2, 3):
        critical_roots(
            rng.standard_normal((2, npts, 3, 4)),
            rng.standard_normal((2, 3)),
            np.zeros(2),
            np.ones(2),
            cones._packed_minor_plan(5, 3),
            cones._packed_face_plan(4, 3),
            cones._inverse_vandermonde(npts),
            cones.critical_value_count(4, 3),
        )

    class _Frame:
        p0, u, p_ap, n_i, n_j = (rng.standard_normal((2, 2)) for _ in range(5))
        mu_s = mu_t = np.full(2, 0.2)

    v = np.arange(2, dtype=np.intp)
    for table in (True, False):
        columns(_Frame, v, np.ones(2), np.zeros(2), np.ones(2), -np.ones(2), 1.0, table)
