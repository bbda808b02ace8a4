"""The geometric functions of toppling, in closed form (docs/model.md §4.2, fast path).

For a tip pair (A′ on left edge e_i at height z_A′, A on right edge e_j) at rotation θ:

* :func:`rolling_set` — heights z_A on e_j at which the *rolling mode* is possible: both
  tips maintained, P on the table, ω > 0, every contact sliding the way the K2 twist says
  (sticking where the slip speed is zero), forces in balance with gravity.
  H_j(θ) is its infimum.
* :func:`wedge_set` — heights at which a *wedge* exists: full friction cones at P, A′
  and A balance a squeeze with N_A >= 1 and no gravity (a stall under position control).
  J_j(θ) is its supremum (a strict bound: report tolerances as (J, z_max]).
* :func:`pinch_set` — heights at which the tips alone can hold the part against gravity
  (full tip cones, no table force): the conservative liftoff screen.

Each set is computed exactly, without an LP: every force question is a cone membership
(:func:`jawopt.mechanics.cones.in_cone`), the columns are affine in z_A, so the only
heights where the answer can change are the slip transitions (x_A = 0, k_A = k_A′,
v_L k_A + v_R k_A′ = 0) and the roots of the Cramer determinants; one closed-form test per
cell between them decides the cell (:func:`jawopt.mechanics.intervals.cells_where`).
The LP reference in :mod:`jawopt.mechanics.modes` must agree (tested on random parts).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.errors import InvalidArgumentError
from jawopt.mechanics import kernels
from jawopt.mechanics._checks import angle, edge_index, finite_array, friction, height, non_negative
from jawopt.mechanics.cones import (
    SEPARATION_ROOM,
    critical_values,
    force_margin,
    in_cone,
    jam_excluded,
    tangent,
    wrench,
)
from jawopt.mechanics.intervals import Intervals
from jawopt.part import Part

__all__ = [
    "TipPair",
    "jamming_height",
    "pinch_set",
    "pinch_sets",
    "pinch_sets_rows",
    "rolling_height",
    "rolling_set",
    "rolling_sets",
    "rolling_sets_rows",
    "wedge_set",
    "wedge_sets",
    "wedge_sets_rows",
]

_STICK_TOL = 1e-12
_NORMAL_UP = np.array([0.0, 1.0])


@dataclass(frozen=True)
class TipPair:
    """A toppling set-up: the placed part, tip edges, friction values and jaw speeds.

    Attributes
    ----------
    part : Part, placed (pivot at the origin, support edge 0)
    i : int, left-chain edge carrying the pushing tip A′
    j : int, right-chain edge carrying the toppling tip A
    mu_s, mu_t : float, table and jaw friction coefficients (one value each)
    v_l, v_r : float, closing speeds of the left and right jaws (symmetric: 1, 1)
    rear_share : float in [0, 1), the pushing margin: the share of the part's weight the
        rear support v_1 must carry while the part is pushed along the table (0: sliding
        with any v_1 force, the paper's condition; see docs/model.md §3.1)
    """

    part: Part
    i: int
    j: int
    mu_s: float
    mu_t: float
    v_l: float = 1.0
    v_r: float = 1.0
    rear_share: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.part, Part):
            raise InvalidArgumentError(
                f"TipPair.part: expected a jawopt Part (placed), got {type(self.part).__name__}; "
                "build one with Part.from_vertices or take Instance.canonical"
            )
        hint = "Tip edges come from left_chain / right_chain of the placed part."
        i = edge_index(self.i, self.part.n, "TipPair.i", hint)
        j = edge_index(self.j, self.part.n, "TipPair.j", hint)
        if i == j:
            raise InvalidArgumentError(
                f"TipPair.i, TipPair.j: the two tips need different edges, got e_{i} for both"
            )
        friction(self.mu_s, "TipPair.mu_s")
        friction(self.mu_t, "TipPair.mu_t")
        if not 0 <= non_negative(self.rear_share, "TipPair.rear_share") < 1:
            raise InvalidArgumentError(
                f"TipPair.rear_share: expected a share of the weight in [0, 1), got "
                f"{self.rear_share!r}"
            )
        if non_negative(self.v_l, "TipPair.v_l") + non_negative(self.v_r, "TipPair.v_r") <= 0:
            raise InvalidArgumentError(
                "TipPair.v_l, TipPair.v_r: at least one jaw must close (a speed > 0), got 0 and 0"
            )

    @classmethod
    def trusted(cls, part: Part, i: int, j: int, mu_s: float, mu_t: float) -> TipPair:
        """A set-up from values the engine has validated already (a placed part, two
        different edges of it, friction values ≥ 0), without checking them again: the
        analysis builds one per tip pair and jaw friction for every rotation it looks at.
        """
        pair = object.__new__(cls)
        given = {"part": part, "i": i, "j": j, "mu_s": mu_s, "mu_t": mu_t}
        for f in dataclasses.fields(cls):  # the rest at their defaults
            object.__setattr__(pair, f.name, given.get(f.name, f.default))
        return pair

    @property
    def scale(self) -> float:
        return self.part.scale


@dataclass(frozen=True)
class _Frames:
    """Everything about (θ, z_A′) that does not depend on z_A, for the valid angles.

    Attributes (V = number of valid angles)
    ----------
    where : (V,) int, index of each valid angle in the input
    p_ap : (V, 2) A′'s point; n_i, n_j : (V, 2) the tip edges' inward normals
    sigma_ap : (V,) A′'s slip sign for ω > 0 (0 = sticking)
    k_ap : (V,) K2's k of A′; com_x : (V,) the COM's x
    lo, hi : (V,) e_j's height range; u, p0 : (V, 2) e_j's line as p0 + z u
    mu_s, mu_t : (V,) the friction values of each frame's set-up
    """

    count: int
    where: NDArray[np.intp]
    p_ap: NDArray[np.float64]
    n_i: NDArray[np.float64]
    n_j: NDArray[np.float64]
    sigma_ap: NDArray[np.float64]
    k_ap: NDArray[np.float64]
    com_x: NDArray[np.float64]
    lo: NDArray[np.float64]
    hi: NDArray[np.float64]
    u: NDArray[np.float64]
    p0: NDArray[np.float64]
    mu_s: NDArray[np.float64]
    mu_t: NDArray[np.float64]


def _rotate(
    p: NDArray[np.float64], c: NDArray[np.float64], s: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Rows of points (N, 2), each rotated by its own angle (cosines c, sines s)."""
    return np.column_stack([c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1]])


@dataclass(frozen=True)
class _Setups:
    """One set-up per row (see :func:`rolling_sets_rows`): the first one's part and jaw
    speeds (shared by all), each row's tip edges and friction values."""

    proto: TipPair
    i: NDArray[np.intp]
    j: NDArray[np.intp]
    mu_s: NDArray[np.float64]
    mu_t: NDArray[np.float64]


def _setups(pairs: object, count: int) -> _Setups | None:
    """The per-row set-ups, checked: one TipPair per row, all on the same part with the
    same jaw speeds (None when there are no rows)."""
    pairs = list(pairs) if isinstance(pairs, list | tuple) else pairs
    if not isinstance(pairs, list) or len(pairs) != count:
        got = f"{len(pairs)}" if isinstance(pairs, list) else type(pairs).__name__
        raise InvalidArgumentError(
            f"pairs: expected a list of one TipPair per angle ({count}), got {got}"
        )
    if count == 0:
        return None
    proto = pairs[0]
    seen: dict[int, TipPair] = {}
    for p in pairs:
        if id(p) in seen:
            continue
        seen[id(p)] = p
        if not isinstance(p, TipPair):
            raise InvalidArgumentError(
                f"pairs: expected TipPair set-ups, got a {type(p).__name__}; build them with "
                "TipPair(part, i, j, mu_s, mu_t)"
            )
        same_part = p.part is proto.part or (
            np.array_equal(p.part.vertices, proto.part.vertices)
            and np.array_equal(p.part.com, proto.part.com)
        )
        if not same_part or (p.v_l, p.v_r) != (proto.v_l, proto.v_r):
            raise InvalidArgumentError(
                "pairs: expected set-ups on one part with the same jaw speeds (tips and "
                f"friction may differ), got e_{proto.i}/e_{proto.j} beside e_{p.i}/e_{p.j} on "
                "another part or with other speeds; call once per part"
            )
    return _Setups(
        proto,
        np.fromiter((p.i for p in pairs), np.intp, count),
        np.fromiter((p.j for p in pairs), np.intp, count),
        np.fromiter((p.mu_s for p in pairs), float, count),
        np.fromiter((p.mu_t for p in pairs), float, count),
    )


def _frames(st: _Setups, thetas: NDArray[np.float64], z_ap: ArrayLike) -> _Frames:
    """The tip frames at each row's angle (vectorised); ``z_ap`` is one height or one per
    angle."""
    part = st.proto.part
    th = finite_array(thetas, "theta")
    z_ap = finite_array(z_ap, "z_ap")
    if th.size:  # the farthest angle and height decide (the checks of the scalar case)
        angle(float(th.flat[np.argmax(np.abs(th))]), "theta")
    if z_ap.size:
        height(float(z_ap.flat[np.argmax(np.abs(z_ap))]), part.scale, "z_ap")
    if z_ap.ndim > 1 or z_ap.size not in (1, th.size):
        raise InvalidArgumentError(
            f"z_ap: expected one height or one per angle ({th.size}), got shape {z_ap.shape}"
        )
    z_ap = np.broadcast_to(z_ap, th.shape)
    c, s = np.cos(th), np.sin(th)
    n = part.n
    ia, ib = st.i % n, (st.i + 1) % n
    ja, jb = st.j % n, (st.j + 1) % n
    ai, bi = _rotate(part.vertices[ia], c, s), _rotate(part.vertices[ib], c, s)
    aj, bj = _rotate(part.vertices[ja], c, s), _rotate(part.vertices[jb], c, s)
    n_i = _rotate(part.inward_normals[ia], c, s)
    n_j = _rotate(part.inward_normals[ja], c, s)
    dzi, dzj = bi[:, 1] - ai[:, 1], bj[:, 1] - aj[:, 1]
    lo_i, hi_i = np.minimum(ai[:, 1], bi[:, 1]), np.maximum(ai[:, 1], bi[:, 1])
    # a horizontal tip edge cannot carry a tip at a fixed height
    keep = (
        (np.abs(dzi) > 1e-12 * part.edge_lengths[ia])
        & (np.abs(dzj) > 1e-12 * part.edge_lengths[ja])
        & (lo_i - 1e-12 <= z_ap)
        & (z_ap <= hi_i + 1e-12)
    )
    where = np.flatnonzero(keep)
    ai, bi, aj, bj, n_i, n_j = (x[where] for x in (ai, bi, aj, bj, n_i, n_j))
    dzi, dzj, z, c, s = dzi[where], dzj[where], z_ap[where], c[where], s[where]
    p_ap = ai + ((z - ai[:, 1]) / dzi)[:, None] * (bi - ai)
    k_ap = p_ap[:, 1] - p_ap[:, 0] * n_i[:, 1] / n_i[:, 0]
    x_ap = p_ap[:, 0]
    sigma = np.where(np.abs(x_ap) <= _STICK_TOL * part.scale, 0.0, np.sign(x_ap / n_i[:, 0]))
    com_x = c * part.com[0] - s * part.com[1]
    lo, hi = np.minimum(aj[:, 1], bj[:, 1]), np.maximum(aj[:, 1], bj[:, 1])
    u = (bj - aj) / dzj[:, None]
    return _Frames(
        len(where),
        where.astype(np.intp),
        p_ap,
        n_i,
        n_j,
        sigma,
        k_ap,
        com_x,
        lo,
        hi,
        u,
        aj - aj[:, 1:2] * u,
        st.mu_s[where],
        st.mu_t[where],
    )


def _row_frames(
    pairs: object, thetas: ArrayLike, z_ap: ArrayLike
) -> tuple[NDArray[np.float64], TipPair | None, _Frames | None]:
    """(angles, the first set-up, frames) of a call with a set-up per row, checked; the
    set-up and frames are None when there are no rows."""
    thetas = np.atleast_1d(finite_array(thetas, "theta"))
    st = _setups(pairs, len(thetas))
    if st is None:
        return thetas, None, None
    return thetas, st.proto, _frames(st, thetas, z_ap)


# the frame fields _within carries over unchanged (it clips lo and hi, and keeps mu_s, mu_t)
_KEPT = ("where", "p_ap", "n_i", "n_j", "sigma_ap", "k_ap", "com_x", "u", "p0")


def _gens(
    n: NDArray[np.float64], mu: NDArray[np.float64], sigma: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Two cone generators per row (friction ``mu`` per row): both the sliding edge
    n − σμt when σ = ±1, the two cone edges n ∓ μt when sticking (σ = 0).  (N, 2) each."""
    t = tangent(n)
    s1 = np.where(sigma == 0, 1.0, sigma)[:, None]
    s2 = np.where(sigma == 0, -1.0, sigma)[:, None]
    return n - mu[:, None] * s1 * t, n - mu[:, None] * s2 * t


def _columns(
    pair: TipPair,
    f: _Frames,
    v: NDArray[np.intp],
    z: NDArray[np.float64],
    sig_p: NDArray[np.float64],
    sig_a: NDArray[np.float64],
    sig_ap: NDArray[np.float64],
    *,
    table: bool = True,
) -> NDArray[np.float64]:
    """(N, 3, 6) wrench columns (P, A′, A, two each) at frames v and heights z; without the
    table, (N, 3, 4)."""
    if kernels.ACTIVE and len(v):
        return kernels.columns(f, v, z, sig_p, sig_a, sig_ap, pair.scale, table)
    return _columns_reference(pair, f, v, z, sig_p, sig_a, sig_ap, table=table)


def _columns_reference(
    pair: TipPair,
    f: _Frames,
    v: NDArray[np.intp],
    z: NDArray[np.float64],
    sig_p: NDArray[np.float64],
    sig_a: NDArray[np.float64],
    sig_ap: NDArray[np.float64],
    *,
    table: bool = True,
) -> NDArray[np.float64]:
    """:func:`_columns` in numpy: the reference its kernel is tested against."""
    sc = pair.scale
    p_a = f.p0[v] + z[:, None] * f.u[v]
    n_up = np.broadcast_to(_NORMAL_UP, (len(v), 2))
    blocks = []
    if table:
        blocks += [wrench(g, np.zeros_like(g), sc) for g in _gens(n_up, f.mu_s[v], sig_p)]
    blocks += [wrench(g, f.p_ap[v], sc) for g in _gens(f.n_i[v], f.mu_t[v], sig_ap)]
    blocks += [wrench(g, p_a, sc) for g in _gens(f.n_j[v], f.mu_t[v], sig_a)]
    return np.stack(blocks, axis=-1)


def _rolling_signs(
    pair: TipPair, f: _Frames, v: NDArray[np.intp], z: NDArray[np.float64]
) -> tuple[NDArray[np.bool_], NDArray[np.float64], NDArray[np.float64]]:
    """(ω > 0, σ_P, σ_A) at frames v and heights z (K1, K2)."""
    p = f.p0[v] + z[:, None] * f.u[v]
    n = f.n_j[v]
    k_a = p[:, 1] - p[:, 0] * n[:, 1] / n[:, 0]
    omega_pos = k_a > f.k_ap[v]
    v_px = pair.v_l * k_a + pair.v_r * f.k_ap[v]  # the sign of v_Px when ω > 0
    sig_p = -np.sign(np.where(np.abs(v_px) <= _STICK_TOL * pair.scale, 0.0, v_px))
    x = np.where(np.abs(p[:, 0]) <= _STICK_TOL * pair.scale, 0.0, p[:, 0])
    sig_a = np.sign(x / n[:, 0])  # t_z = n_x
    return omega_pos, sig_p, sig_a


def _gravity_b(pair: TipPair, f: _Frames, v: NDArray[np.intp]) -> NDArray[np.float64]:
    # minus the gravity wrench: gravity (0, -1) at the COM has wrench (0, -1, -c_x / L)
    b = np.zeros((len(v), 3))
    b[:, 1] = 1.0
    b[:, 2] = f.com_x[v] / pair.scale
    return b


def _breakpoints(pair: TipPair, f: _Frames) -> NDArray[np.float64]:
    """(V, 3) heights where a slip state changes: x_A = 0, k_A = k_A′, v_Px = 0 (NaN: none)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        x0 = np.where(f.u[:, 0] != 0, -f.p0[:, 0] / f.u[:, 0], np.nan)
        c = f.n_j[:, 1] / f.n_j[:, 0]
        slope = 1 - f.u[:, 0] * c
        k0 = -f.p0[:, 0] * c
        k1 = np.where(slope != 0, (f.k_ap - k0) / slope, np.nan)
        k2 = np.where(slope != 0, (-pair.v_r * f.k_ap / pair.v_l - k0) / slope, np.nan)
    return np.column_stack([x0, k1, k2])


def _sample_heights(f: _Frames, degree: int) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """(frame, height) of degree + 1 equally spaced heights from lo to hi of every frame,
    frame by frame: (V (P,), V (P,)) flattened."""
    x = np.linspace(0.0, 1.0, degree + 1)
    v = np.repeat(np.arange(f.count), degree + 1)
    z = (f.lo[:, None] + x[None, :] * (f.hi - f.lo)[:, None]).ravel()
    return v, z


def _sample_columns(
    f: _Frames,
    degree: int,
    build: Callable[[NDArray[np.intp], NDArray[np.float64]], NDArray[np.float64]],
) -> NDArray[np.float64]:
    """Columns of every frame at degree + 1 heights from lo to hi: (V, P, d, k)."""
    cols = build(*_sample_heights(f, degree))
    return cols.reshape(f.count, degree + 1, *cols.shape[1:])


def _assemble(
    count_total: int,
    f: _Frames,
    cuts: NDArray[np.float64],
    predicate: Callable[[NDArray[np.intp], NDArray[np.float64]], ArrayLike],
) -> list[Intervals]:
    """Per angle, the set {z in [lo, hi] : predicate}, testing each cell between cuts once
    (and each distinct cut itself); all angles' cells in one call of the predicate."""
    out = [Intervals() for _ in range(count_total)]
    if f.count == 0:
        return out
    inside = np.isfinite(cuts) & (cuts > f.lo[:, None]) & (cuts < f.hi[:, None])
    # the cuts inside, packed to the left (most of the candidate roots are not inside)
    r, c = np.nonzero(inside)
    packed = np.full((f.count, int(inside.sum(axis=1).max(initial=0))), np.nan)
    packed[r, (np.cumsum(inside, axis=1) - 1)[r, c]] = cuts[r, c]
    pts = np.sort(
        np.concatenate([f.lo[:, None], packed, f.hi[:, None]], axis=1), axis=1
    )  # (V, C): lo, the cuts inside, hi, then NaN
    mids = 0.5 * (pts[:, :-1] + pts[:, 1:])
    ok_pt = np.zeros(pts.shape, dtype=bool)
    ok_mid = np.zeros(mids.shape, dtype=bool)
    fin_pt, fin_mid = np.isfinite(pts), np.isfinite(mids) & (pts[:, 1:] > pts[:, :-1])
    fin_pt[:, 1:] &= pts[:, 1:] != pts[:, :-1]  # a repeated cut is tested once
    rows_pt, rows_mid = np.nonzero(fin_pt)[0], np.nonzero(fin_mid)[0]
    ok = np.asarray(
        predicate(
            np.concatenate([rows_mid, rows_pt]), np.concatenate([mids[fin_mid], pts[fin_pt]])
        ),
        dtype=bool,
    )
    ok_mid[fin_mid] = ok[: rows_mid.size]
    ok_pt[fin_pt] = ok[rows_mid.size :]
    rm, qm = np.nonzero(ok_mid)  # cells (row, q): [pts[q], pts[q + 1]]
    rp, qp = np.nonzero(ok_pt)  # points: [pts[q], pts[q]]
    sets = Intervals.many_from_spans(
        f.count,
        np.concatenate([rm, rp]),
        np.concatenate([pts[rm, qm], pts[rp, qp]]),
        np.concatenate([pts[rm, qm + 1], pts[rp, qp]]),
    )
    for w, found in zip(f.where.tolist(), sets, strict=True):
        out[w] = found
    return out


_SLIDING = [0, 2, 3, 4]  # one column for P, both for A′ (it may stick), one for A


def rolling_sets(pair: TipPair, thetas: ArrayLike, z_ap: float) -> list[Intervals]:
    """:func:`rolling_set` at many angles at once (one batched evaluation)."""
    thetas = np.atleast_1d(finite_array(thetas, "theta"))
    return rolling_sets_rows([pair] * len(thetas), thetas, z_ap)


def rolling_sets_rows(
    pairs: Sequence[TipPair], thetas: ArrayLike, z_ap: ArrayLike
) -> list[Intervals]:
    """Row k: :func:`rolling_set` of ``pairs[k]`` at ``thetas[k]`` and ``z_ap`` (one height,
    or one per row), all rows in one batched evaluation.

    The set-ups may differ in their tip edges and friction values, not in the part or the
    jaw speeds: the toppling analysis asks every tip pair, height, angle and sampled jaw
    friction of a stage at once.  Each row's answer is the one a call for it alone gives.
    """
    thetas, pair, f = _row_frames(pairs, thetas, z_ap)
    if pair is None or f is None:  # no rows (both None together)
        return []
    if f.count == 0:
        return [Intervals() for _ in thetas]
    # the sliding states' Cramer determinants, all four (σ_P, σ_A) sign pairs in one call:
    # block m of the rows is sign pair m for every frame
    count = f.count
    signs = np.array([(sp, sa) for sp in (-1.0, 1.0) for sa in (-1.0, 1.0)])
    v1, z1 = _sample_heights(f, 1)  # two heights a frame
    v, z = np.tile(v1, len(signs)), np.tile(z1, len(signs))
    sp, sa = (np.repeat(signs[:, m], 2 * count) for m in (0, 1))
    cols = _columns(pair, f, v, z, sp, sa, f.sigma_ap[v])[:, :, _SLIDING]
    roots = critical_values(
        cols.reshape(len(signs) * count, 2, *cols.shape[1:]),
        np.tile(_gravity_b(pair, f, np.arange(count)), (len(signs), 1)),
        np.tile(f.lo, len(signs)),
        np.tile(f.hi, len(signs)),
    ).reshape(len(signs), count, -1)
    cuts = [_breakpoints(pair, f), *roots]
    return _assemble(
        len(thetas),
        f,
        np.concatenate(cuts, axis=1),
        lambda v, z: rolls_at(pair, f, v, z),
    )


def rolls_at(
    pair: TipPair, f: _Frames, v: NDArray[np.intp], z: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """Whether the rolling mode is possible at frames v, heights z: ω > 0 (K2) and gravity
    balanced by the contacts' cones, each sliding one on its K1 edge."""
    omega_pos, sig_p, sig_a = _rolling_signs(pair, f, v, z)
    cols = _columns(pair, f, v, z, sig_p, sig_a, f.sigma_ap[v])
    b = _gravity_b(pair, f, v)
    ok = np.zeros(len(v), dtype=bool)
    sliding = (sig_p != 0) & (sig_a != 0)  # sticking happens at isolated heights only
    if sliding.any():
        ok[sliding] = in_cone(b[sliding], cols[sliding][:, :, _SLIDING])
    if (~sliding).any():
        ok[~sliding] = in_cone(b[~sliding], cols[~sliding])
    return omega_pos & ok


def _within(f: _Frames, within: tuple[ArrayLike, ArrayLike]) -> _Frames:
    """The frames with each one's height range [lo, hi] clipped to within[0][k], within[1][k]
    (per angle, for all angles given); frames left empty are dropped."""
    lo = np.maximum(f.lo, np.asarray(within[0], dtype=float)[f.where])
    hi = np.minimum(f.hi, np.asarray(within[1], dtype=float)[f.where])
    return _take(f, lo <= hi, lo, hi)


def _take(
    f: _Frames,
    keep: NDArray[np.bool_],
    lo: NDArray[np.float64] | None = None,
    hi: NDArray[np.float64] | None = None,
) -> _Frames:
    """The frames where ``keep`` holds, with height ranges ``lo``, ``hi`` (default: their
    own)."""
    keep = np.flatnonzero(keep)
    lo, hi = (f.lo if lo is None else lo), (f.hi if hi is None else hi)
    fields = {name: getattr(f, name)[keep] for name in _KEPT}
    return _Frames(
        len(keep), lo=lo[keep], hi=hi[keep], mu_s=f.mu_s[keep], mu_t=f.mu_t[keep], **fields
    )


def _cone_edges(n: NDArray[np.float64], mu: NDArray[np.float64]) -> NDArray[np.float64]:
    """(V, 2, 2): the two edges of each frame's friction cone (normal n, friction mu)."""
    return np.stack(_gens(n, mu, np.zeros(len(n))), axis=1)


def _forces_cannot_wedge(f: _Frames) -> NDArray[np.bool_]:
    """Frames at which no height of A has a wedge, decided from the contact forces alone
    (:func:`jam_excluded`: P's and A′'s cone edges weak, A's strong; the columns' force
    rows do not depend on the height, only their moments do).  On 16 generated 10-gons
    that is 2117 of the 2855 frames without a wedge (55 % of all), agreeing with the full
    test on every frame (tested)."""
    up = np.broadcast_to(_NORMAL_UP, (f.count, 2))
    weak = np.concatenate([_cone_edges(up, f.mu_s), _cone_edges(f.n_i, f.mu_t)], axis=1)
    return jam_excluded(weak, _cone_edges(f.n_j, f.mu_t))


def _forces_cannot_pinch(pair: TipPair, f: _Frames) -> NDArray[np.bool_]:
    """Frames at which the tips cannot hold the part up at any height of A, decided from
    the contact forces alone.

    The pinch set is b = (0, 1, c_x/L) (minus the gravity wrench) in the cone of A′'s and
    A's cone edges (:func:`pinch_set`); the force rows do not depend on the height.  A
    unit u with u·f >= 0 for the four edges and u_z < 0 gives t = (u_x, u_z, 0) with
    tᵀcolumn >= 0 for every column at every height and tᵀb̂ = u_z/|b| < 0: the tips'
    forces cannot lift the part.  Decided when −u_z/|b| > ``SEPARATION_ROOM`` (as in
    :func:`jam_excluded`; u from :func:`force_margin` with "down" the strong direction).
    On 16 generated 10-gons it decides 742 of the 3859 frames asked (2180 have no pinch),
    agreeing with the full test (tested).
    """
    weak = np.concatenate([_cone_edges(f.n_i, f.mu_t), _cone_edges(f.n_j, f.mu_t)], axis=1)
    down = np.broadcast_to(-_NORMAL_UP, (f.count, 1, 2))
    c = force_margin(weak, down)
    return c > SEPARATION_ROOM * np.hypot(1.0, f.com_x / pair.scale)


def _full_cone_sets(
    pairs: Sequence[TipPair],
    thetas: ArrayLike,
    z_ap: ArrayLike,
    *,
    wedge: bool,
    within: tuple[ArrayLike, ArrayLike] | None = None,
) -> list[Intervals]:
    thetas, pair, f = _row_frames(pairs, thetas, z_ap)
    if pair is None or f is None:  # no rows (both None together)
        return []
    if within is not None:
        f = _within(f, within)
    if f.count:  # most frames have no wedge, and the forces alone show it; many no pinch
        f = _take(f, ~(_forces_cannot_wedge(f) if wedge else _forces_cannot_pinch(pair, f)))
    if f.count == 0:
        return [Intervals() for _ in thetas]

    def build(v: NDArray[np.intp], z: NDArray[np.float64]) -> NDArray[np.float64]:
        return full_cone_columns(pair, f, v, z, wedge=wedge)

    every = np.arange(f.count)
    cuts = critical_values(
        _sample_columns(f, 2, build), full_cone_rhs(pair, f, every, wedge=wedge), f.lo, f.hi
    )
    return _assemble(
        len(thetas),
        f,
        cuts,
        lambda v, z: in_cone(full_cone_rhs(pair, f, v, wedge=wedge), build(v, z)),
    )


def full_cone_columns(
    pair: TipPair, f: _Frames, v: NDArray[np.intp], z: NDArray[np.float64], *, wedge: bool
) -> NDArray[np.float64]:
    """The columns of the wedge test (full cones at P, A′ and A, and a row fixing A's
    normal weight) or of the pinch test (full cones at the tips alone) at frames v,
    heights z."""
    zero = np.zeros(len(v))
    cols = _columns(pair, f, v, z, zero, zero, zero, table=wedge)
    if not wedge:
        return cols
    marker = np.zeros((len(v), 1, cols.shape[2]))
    marker[:, 0, -2:] = 1.0  # A's normal weight (each cone edge has n-component 1)
    return np.concatenate([cols, marker], axis=1)


def full_cone_rhs(
    pair: TipPair, f: _Frames, v: NDArray[np.intp], *, wedge: bool
) -> NDArray[np.float64]:
    """What :func:`full_cone_columns` must reach: (0, 0, 0, 1) for the wedge (no gravity,
    A's normal weight 1), minus the gravity wrench for the pinch."""
    if wedge:
        b4 = np.zeros((len(v), 4))
        b4[:, 3] = 1.0
        return b4
    return _gravity_b(pair, f, v)


def wedge_sets(
    pair: TipPair,
    thetas: ArrayLike,
    z_ap: ArrayLike,
    within: tuple[ArrayLike, ArrayLike] | None = None,
) -> list[Intervals]:
    """:func:`wedge_set` at many angles at once; with ``within`` = (lo, hi), one bound
    each per angle, only the heights between them are decided (the rest count as no
    wedge) — the caller needs the set only where rolling is possible."""
    thetas = np.atleast_1d(finite_array(thetas, "theta"))
    return wedge_sets_rows([pair] * len(thetas), thetas, z_ap, within)


def wedge_sets_rows(
    pairs: Sequence[TipPair],
    thetas: ArrayLike,
    z_ap: ArrayLike,
    within: tuple[ArrayLike, ArrayLike] | None = None,
) -> list[Intervals]:
    """:func:`wedge_sets` with a set-up per row (as :func:`rolling_sets_rows`)."""
    return _full_cone_sets(pairs, thetas, z_ap, wedge=True, within=within)


def pinch_sets(
    pair: TipPair,
    thetas: ArrayLike,
    z_ap: ArrayLike,
    within: tuple[ArrayLike, ArrayLike] | None = None,
) -> list[Intervals]:
    """:func:`pinch_set` at many angles at once (``within`` as for :func:`wedge_sets`)."""
    thetas = np.atleast_1d(finite_array(thetas, "theta"))
    return pinch_sets_rows([pair] * len(thetas), thetas, z_ap, within)


def pinch_sets_rows(
    pairs: Sequence[TipPair],
    thetas: ArrayLike,
    z_ap: ArrayLike,
    within: tuple[ArrayLike, ArrayLike] | None = None,
) -> list[Intervals]:
    """:func:`pinch_sets` with a set-up per row (as :func:`rolling_sets_rows`)."""
    return _full_cone_sets(pairs, thetas, z_ap, wedge=False, within=within)


def rolling_set(pair: TipPair, theta: float, z_ap: float) -> Intervals:
    """Heights z_A on e_j at which the rolling mode is possible (docs/model.md §4.1).

    The whole edge is considered (no ε clearance); empty when A′ is not on e_i at z_A′.
    """
    theta, z_ap = angle(theta, "theta"), height(z_ap, pair.scale, "z_ap")
    return rolling_sets(pair, [theta], z_ap)[0]


def wedge_set(pair: TipPair, theta: float, z_ap: float) -> Intervals:
    """Heights z_A on e_j at which a wedge (stall) exists (docs/model.md §4.1).

    Full cones at P, A′ and A, no gravity, N_A >= 1: a non-negative combination of the
    contact wrenches vanishes with A's normal weight 1, i.e. (0, 0, 0, 1) is in the cone
    of the columns (w, 0) for P and A′ and (w, 1) for A (each cone edge n ± μt has unit
    normal component).
    """
    theta, z_ap = angle(theta, "theta"), height(z_ap, pair.scale, "z_ap")
    return wedge_sets(pair, [theta], z_ap)[0]


def pinch_set(pair: TipPair, theta: float, z_ap: float) -> Intervals:
    """Heights z_A at which the two tips alone (full cones) can hold the part up.

    The conservative liftoff screen of docs/model.md §4.1: where it is empty, P cannot leave
    the table in any tip slip state.
    """
    theta, z_ap = angle(theta, "theta"), height(z_ap, pair.scale, "z_ap")
    return pinch_sets(pair, [theta], z_ap)[0]


def rolling_height(pair: TipPair, theta: float, z_ap: float) -> float:
    """H_j(θ): the lowest height on e_j at which rolling is possible (+inf if none)."""
    return rolling_set(pair, theta, z_ap).lo


def jamming_height(pair: TipPair, theta: float, z_ap: float) -> float:
    """J_j(θ): the highest height on e_j at which a wedge exists (-inf if none)."""
    return wedge_set(pair, theta, z_ap).hi
