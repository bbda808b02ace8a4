"""Pushing (θ = 0), the end of the driven phase θ_f, and the fall (docs/model.md §3, §4.1).

Fast, closed-form counterparts of the LPs in :mod:`jawopt.mechanics.modes`:

* :func:`pushing_safe_set` — pushing-tip heights z_A′ on e_i at which the part slides
  (v_1, v_2 sliding right, A′ sticking), without premature rolling about v_2 and
  without jamming.
* :func:`rest_windows` — angles at which the part could rest on P and A′ alone (full
  cones, gravity).  θ_f is the end of the window that starts at θ_t; a second window
  opening below θ_d would stop the fall early.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.errors import InvalidArgumentError
from jawopt.geometry.transforms import rotate_many
from jawopt.mechanics._checks import angle, finite, height
from jawopt.mechanics.cones import (
    cone_generators,
    in_cone,
    jam_excluded,
    subset_critical_values,
    tangent,
    wrench,
)
from jawopt.mechanics.contacts import EdgeAtAngle, edge_at, theta_t
from jawopt.mechanics.functions import TipPair
from jawopt.mechanics.intervals import Intervals, cells_where
from jawopt.mechanics.reasons import Phase, Reason
from jawopt.part import Part

__all__ = [
    "RestWindows",
    "final_push",
    "lean_friction",
    "pushing_safe_set",
    "rear_share",
    "rest_possible_fast",
    "rest_possible_many",
    "rest_windows",
    "rest_windows_many",
    "theta_f",
]

_UP = np.array([0.0, 1.0])

# e_i at θ = 0 parametrised by height z (point p0 + z u), for pushing_safe_set:
# (e_i, lowest height (>= 0), highest, u, p0, L = x of v_2, centre of mass)
_PushFrame = tuple[
    EdgeAtAngle, float, float, NDArray[np.float64], NDArray[np.float64], float, NDArray[np.float64]
]
# the fall's rest test: (pair, angles, z_A′) -> whether the part can rest at each angle
RestPredicate = Callable[[TipPair, NDArray[np.float64], float], NDArray[np.bool_]]


def _push_frame(pair: TipPair) -> _PushFrame | None:
    part = pair.part
    ei = edge_at(part, pair.i, 0.0)
    if abs(ei.b[1] - ei.a[1]) <= 1e-12 * ei.length:
        return None
    lo, hi = sorted((ei.a[1], ei.b[1]))
    u = (ei.b - ei.a) / (ei.b[1] - ei.a[1])
    p0 = ei.a - ei.a[1] * u
    length = float(part.vertices[1][0])
    com = part.com
    return ei, max(lo, 0.0), hi, u, p0, length, com


def pushing_safe_set(pair: TipPair) -> tuple[Intervals, dict[str, Intervals]]:
    """Heights z_A′ on e_i (at θ = 0) at which pushing is safe, and where each check fails.

    Returns
    -------
    safe : Intervals
    failures : dict with the sets of heights where ``"no sliding"``,
        ``"premature rolling"`` and ``"jamming"`` occur.

    Notes
    -----
    Premature rolling (v_1 lifts, rotation ω < 0 about the table line): with v_2 and A′
    maintained the twist is v_z = −ωL, v_x = v_L + ω k₂ with
    k₂ = z_A′ + (n_z/n_x)(L − x_A′), so v_2 can stick or slide either way when k₂ > 0 and
    only slides right when k₂ <= 0; A′ slides with the part moving up the jaw
    (σ = sign((L − x_A′)/t_z)).  Each allowed state is a force test with gravity.
    """
    fr = _push_frame(pair)
    if fr is None:
        return Intervals(), {}
    push = _Push(pair, fr)
    sliding, rolling, jamming = push.sliding(), push.premature_rolling(), push.jamming()
    safe = sliding.subtract(rolling).subtract(jamming)
    return safe, {
        "no sliding": Intervals.of((push.lo, push.hi)).subtract(sliding),
        "premature rolling": rolling,
        "jamming": jamming,
    }


def rear_share(pair: TipPair, z_ap: float) -> float:
    """The pushing margin at one height: the largest share of the part's weight the rear
    support v_1 can carry while the part slides along the table pushed by A′ at ``z_ap``
    on e_i (θ = 0; A′ sticking, v_1 and v_2 sliding).  −1 when the part cannot slide
    there at all (or e_i is horizontal).  ``pair.rear_share`` is not used.

    For a vertical e_i on the part's left (x = 0, support length L, COM at c_x) the
    closed form is (1 − μ_s μ_t)⁻¹ − (c_x + z μ_s (1 − μ_s μ_t)⁻¹)/L (tested)."""
    fr = _push_frame(pair)
    if fr is None:
        return -1.0
    return _Push(pair, fr).rear_share(float(z_ap))


class _Push:
    """The push at θ = 0 with A′ on e_i, as a function of A′'s height z: the contacts'
    wrench columns, and the three sets of heights :func:`pushing_safe_set` checks."""

    def __init__(self, pair: TipPair, frame: _PushFrame) -> None:
        ei, lo, hi, u, p0, length, com = frame
        self.pair, self.ei, self.lo, self.hi = pair, ei, lo, hi
        self.u, self.p0, self.length = u, p0, length
        self.scale = scale = pair.scale
        self.b = np.array([0.0, 1.0, com[0] / scale])
        v2 = np.array([length, 0.0])
        slide_right = cone_generators(_UP, pair.mu_s, -1)[0]  # part moves along −t = +x
        self.slide_n = float(slide_right[1])  # its normal component (the table's is +z)
        self.w_v1 = wrench(slide_right, (0.0, 0.0), scale)
        self.w_v2 = wrench(slide_right, v2, scale)
        self.full_v1 = [wrench(g, (0.0, 0.0), scale) for g in cone_generators(_UP, pair.mu_s, 0)]
        self.full_v2 = [wrench(g, v2, scale) for g in cone_generators(_UP, pair.mu_s, 0)]
        self.ap_full = cone_generators(ei.normal, pair.mu_t, 0)
        self.t_i = tangent(ei.normal)

    def pts(self, z: NDArray[np.float64]) -> NDArray[np.float64]:
        """A′ at each height, (Z, 2)."""
        return self.p0 + z[:, None] * self.u

    def cols(
        self,
        fixed: Sequence[NDArray[np.float64]],
        moving: Sequence[NDArray[np.float64]],
        z: NDArray[np.float64],
    ) -> NDArray[np.float64]:
        """(Z, 3, columns): the ``fixed`` wrenches, then A′'s forces ``moving`` at each z."""
        p = self.pts(z)
        out = np.empty((len(z), 3, len(fixed) + len(moving)))
        for c, w in enumerate(fixed):
            out[:, :, c] = w
        for c, g in enumerate(moving):
            out[:, :, len(fixed) + c] = wrench(np.broadcast_to(g, p.shape), p, self.scale)
        return out

    def k2(self, z: NDArray[np.float64]) -> NDArray[np.float64]:
        p = self.pts(z)
        return z + self.ei.normal[1] / self.ei.normal[0] * (self.length - p[:, 0])

    def ap_slip(self, z: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.sign((self.length - self.pts(z)[:, 0]) / self.t_i[1])

    def sliding(self) -> Intervals:
        """The heights at which v_1, v_2 slide right with A′ sticking (gravity balanced),
        v_1 carrying at least ``pair.rear_share`` of the weight: a force of that normal
        component on v_1's sliding cone edge is taken out of the wrench to balance."""
        pair, lo, hi = self.pair, self.lo, self.hi
        b = self.with_rear(pair.rear_share)

        def sliding_cols(z: NDArray[np.float64]) -> NDArray[np.float64]:
            return self.cols([self.w_v1, self.w_v2], self.ap_full, z)

        cuts = list(subset_critical_values(sliding_cols, b, lo, hi, 2 if pair.mu_t > 0 else 1))
        return cells_where(
            lambda z: in_cone(np.broadcast_to(b, (len(z), 3)), sliding_cols(z)), lo, hi, cuts
        )

    def with_rear(self, share: float) -> NDArray[np.float64]:
        """The wrench the other forces must balance when v_1 carries ``share`` of the
        weight (unit weight: its normal force ``share``, on the sliding cone edge)."""
        if share <= 0:
            return self.b
        return self.b - share / self.slide_n * self.w_v1

    def rear_share(self, z: float) -> float:
        """The largest share of the weight v_1 can carry while the part slides with A′ at
        height ``z`` (-1 when it cannot slide): a bisection on the sliding cone test."""
        cols = self.cols([self.w_v1, self.w_v2], self.ap_full, np.array([z]))

        def slides(share: float) -> bool:
            return bool(in_cone(self.with_rear(share)[None], cols)[0])

        if not slides(0.0):
            return -1.0
        # v_1 can carry more than the weight when A′'s friction pulls the part down: at
        # most the total table normal force, 1/(1 − μ_s μ_t) for a sticking A′
        mu = self.pair.mu_s * self.pair.mu_t
        lo, hi = 0.0, 1.0 / (1.0 - mu) if mu < 1 else 1e6
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if slides(mid) else (lo, mid)
        return lo

    def premature_rolling(self) -> Intervals:
        """The heights at which the part can roll early, v_1 lifting (see the Notes of
        :func:`pushing_safe_set`)."""
        pair, ei, u, p0, length = self.pair, self.ei, self.u, self.p0, self.length
        b, lo, hi, w_v2, full_v2 = self.b, self.lo, self.hi, self.w_v2, self.full_v2
        # breakpoints where k2 = 0 or A′'s slip flips (x_A′ = L)
        c_n = ei.normal[1] / ei.normal[0]
        slope = 1 - c_n * u[0]
        pcuts: list[float] = []
        if slope != 0:
            pcuts.append(-(c_n * (length - p0[0])) / slope)
        if u[0] != 0:
            pcuts.append((length - p0[0]) / u[0])
        for sig in (-1, 1):
            d = cone_generators(ei.normal, pair.mu_t, sig)
            for fixed in ([w_v2], full_v2):
                pcuts += list(
                    subset_critical_values(functools.partial(self.cols, fixed, d), b, lo, hi, 1)
                )

        def premature(z: NDArray[np.float64]) -> NDArray[np.bool_]:
            ok = np.zeros(len(z), dtype=bool)
            kk = self.k2(z)
            sg = self.ap_slip(z)
            for sig in (-1.0, 0.0, 1.0):
                for free in (False, True):
                    sel = (sg == sig) & ((kk > 0) == free)
                    if not sel.any():
                        continue
                    d = cone_generators(ei.normal, pair.mu_t, int(sig))
                    fixed = full_v2 if free else [w_v2]
                    ok[sel] = in_cone(
                        np.broadcast_to(b, (int(sel.sum()), 3)), self.cols(fixed, d, z[sel])
                    )
            return ok

        return cells_where(premature, lo, hi, pcuts)

    def jamming(self) -> Intervals:
        """The heights at which the table and A′ can wedge the part (no gravity)."""
        pair, lo, hi, ap_full = self.pair, self.lo, self.hi, self.ap_full
        b4 = np.array([0.0, 0.0, 0.0, 1.0])

        def jam_cols(z: NDArray[np.float64]) -> NDArray[np.float64]:
            c3 = self.cols(self.full_v1 + self.full_v2, ap_full, z)
            marker = np.zeros((len(z), 1, c3.shape[2]))
            marker[:, 0, -len(ap_full) :] = 1.0
            return np.concatenate([c3, marker], axis=1)

        jamming = Intervals()  # the forces alone mostly show that no height jams
        table, tips = (np.array(g)[None] for g in (cone_generators(_UP, pair.mu_s, 0), ap_full))
        if not jam_excluded(table, tips)[0]:
            jcuts = subset_critical_values(jam_cols, b4, lo, hi, 2 if pair.mu_t > 0 else 1)
            jamming = cells_where(
                lambda z: in_cone(np.broadcast_to(b4, (len(z), 4)), jam_cols(z)), lo, hi, jcuts
            )
        return jamming


def rest_possible_fast(
    pair: TipPair, thetas: NDArray[np.float64], z_ap: ArrayLike
) -> NDArray[np.bool_]:
    """Whether the part can rest on P and A′ (full cones, gravity) at each θ, vectorised;
    ``z_ap`` is one height or one per angle."""
    th = np.atleast_1d(np.asarray(thetas, dtype=float))
    return rest_possible_many(
        pair.part, pair.i, np.full(th.shape, pair.mu_s), np.full(th.shape, pair.mu_t), th, z_ap
    )


def rest_possible_many(
    part: Part, i: int, mu_s: ArrayLike, mu_t: ArrayLike, thetas: ArrayLike, z_ap: ArrayLike
) -> NDArray[np.bool_]:
    """:func:`rest_possible_fast` with its own friction values and z_A′ at every entry."""
    th = np.atleast_1d(np.asarray(thetas, dtype=float))
    mu_s, mu_t, z_ap = (
        np.broadcast_to(np.asarray(x, dtype=float), th.shape) for x in (mu_s, mu_t, z_ap)
    )
    scale = part.scale
    # e_i's ends and inward normal at every angle, (T, 3, 2)
    a, b, n = rotate_many(
        np.stack([part.vertices[i], part.vertices[(i + 1) % part.n], part.inward_normals[i]]), th
    ).transpose(1, 0, 2)
    dz = b[:, 1] - a[:, 1]
    valid = (
        (np.minimum(a[:, 1], b[:, 1]) - 1e-12 <= z_ap)
        & (z_ap <= np.maximum(a[:, 1], b[:, 1]) + 1e-12)
        & (np.abs(dz) >= 1e-12)
    )
    out = np.zeros(th.shape, dtype=bool)
    if not valid.any():
        return out
    a, b, n, dz, z = a[valid], b[valid], n[valid], dz[valid], z_ap[valid]
    ms, mt = mu_s[valid][:, None], mu_t[valid][:, None]
    p = a + ((z - a[:, 1]) / dz)[:, None] * (b - a)
    t = tangent(n)
    up = np.broadcast_to(_UP, p.shape)
    t_up = tangent(up)
    zeros = np.zeros_like(p)
    cols = np.stack(
        [
            wrench(up - ms * t_up, zeros, scale),
            wrench(up + ms * t_up, zeros, scale),
            wrench(n - mt * t, p, scale),
            wrench(n + mt * t, p, scale),
        ],
        axis=-1,
    )
    rhs = np.zeros((len(p), 3))
    rhs[:, 1] = 1.0
    rhs[:, 2] = rotate_many(part.com, th)[valid, 0] / scale  # the COM's x
    out[valid] = in_cone(rhs, cols)
    return out


@dataclass(frozen=True)
class RestWindows:
    """Where the part could rest on {P, A′} between θ_t and an upper angle.

    Attributes
    ----------
    theta_t : float
    theta_f : float, end of the rest window starting at θ_t (θ_f = θ_t when there is none)
    next_rest : float, start of the next rest window above θ_f (inf if none below the limit)
    """

    theta_t: float
    theta_f: float
    next_rest: float


def _bisect_many(
    pred: Callable[[NDArray[np.intp], NDArray[np.float64]], ArrayLike],
    brackets: Sequence[tuple[int, float, float, bool]],
    points: int = 31,
    tol: float = 1e-13,
) -> list[float]:
    """Transitions of a boolean function of (job, θ), for many brackets in lockstep.

    ``brackets`` holds (job, a, b, fa): the value is fa at a and not fa at b.  Each round
    tests ``points`` interior angles of every open bracket in one call of
    ``pred(jobs, thetas)`` and keeps the sub-bracket where the value first changes,
    shrinking it 32-fold.
    """
    state = [[job, a, b, fa] for job, a, b, fa in brackets]
    while True:
        live = [st for st in state if st[2] - st[1] > tol]
        if not live:
            return [0.5 * (st[1] + st[2]) for st in state]
        xs = [np.linspace(st[1], st[2], points + 2)[1:-1] for st in live]
        jobs = np.repeat([st[0] for st in live], points)
        vals = np.asarray(pred(jobs, np.concatenate(xs)), dtype=bool).reshape(len(live), points)
        for st, x, v in zip(live, xs, vals, strict=True):
            change = np.flatnonzero(v != st[3])
            if change.size == 0:
                st[1] = x[-1]
            else:
                k = int(change[0])
                st[1], st[2] = (x[k - 1] if k > 0 else st[1]), x[k]


def rest_windows(
    pair: TipPair,
    z_ap: float,
    theta_hi: float,
    step: float = math.radians(0.25),
    predicate: RestPredicate | None = None,
) -> RestWindows:
    """θ_f and the start of the next rest window on {P, A′}, scanning θ_t .. theta_hi.

    Sampled every ``step`` with bisection at each transition to 1e-13 rad; a rest window
    narrower than ``step`` can be missed (tests check that halving the step changes nothing
    on the benchmark instances).  ``predicate(pair, thetas, z_ap)`` defaults to the closed
    form :func:`rest_possible_fast`.
    """
    z_ap = height(z_ap, pair.scale, "z_ap")
    theta_hi = angle(theta_hi, "theta_hi", 0.0, math.pi)
    if not finite(step, "step") > 0:
        raise InvalidArgumentError(f"step: expected an angle step > 0 (radians), got {step!r}")
    return rest_windows_many([(pair, z_ap)], theta_hi, step, predicate)[0]


def rest_windows_many(
    jobs: Sequence[tuple[TipPair, float]],
    theta_hi: float,
    step: float = math.radians(0.25),
    predicate: RestPredicate | None = None,
) -> list[RestWindows]:
    """:func:`rest_windows` for many (pair, z_A′) jobs on one part and pushing edge,
    scanned and bisected in lockstep (one predicate call per round for all of them)."""
    if not jobs:
        return []
    tt = theta_t(jobs[0][0].part)
    if theta_hi <= tt:
        return [RestWindows(tt, tt, math.inf) for _ in jobs]
    pred = _jobs_predicate(jobs, predicate)
    n = max(2, math.ceil((theta_hi - tt) / step) + 1)
    grid = np.linspace(tt, theta_hi, n)
    grid[0] = tt + 1e-12
    ok = pred(np.repeat(np.arange(len(jobs)), n), np.tile(grid, len(jobs))).reshape(len(jobs), n)
    out: list[list[float]] = [[tt, math.inf] for _ in jobs]
    starts: dict[int, int] = {}
    first: list[tuple[int, float, float, bool]] = []  # θ_f brackets
    for q in range(len(jobs)):
        if not ok[q, 0]:
            starts[q] = 0
            continue
        off = np.flatnonzero(~ok[q])
        if off.size == 0:
            out[q][0] = theta_hi
            continue
        k = int(off[0])
        starts[q] = k
        first.append((q, grid[k - 1], grid[k], True))
    for (q, *_), x in zip(first, _bisect_many(pred, first), strict=True):
        out[q][0] = x
    second: list[tuple[int, float, float, bool]] = []  # next-window brackets
    for q, k in starts.items():
        on = np.flatnonzero(ok[q, k:]) + k
        on = on[on > k] if ok[q, 0] else on
        if on.size == 0:
            continue
        j = int(on[0])
        if j == 0:
            out[q][1] = grid[0]
        else:
            second.append((q, grid[j - 1], grid[j], False))
    for (q, *_), x in zip(second, _bisect_many(pred, second), strict=True):
        out[q][1] = x
    return [RestWindows(tt, float(a), float(b)) for a, b in out]


def _jobs_predicate(
    jobs: Sequence[tuple[TipPair, float]], predicate: RestPredicate | None
) -> Callable[[ArrayLike, NDArray[np.float64]], NDArray[np.bool_]]:
    """The rest test of :func:`rest_windows_many`'s jobs: ``pred(idx, th)`` whether job
    ``idx[k]`` can rest at angle ``th[k]`` — the closed form in one call for all of them
    (the default), else ``predicate`` once per job."""
    part, i = jobs[0][0].part, jobs[0][0].i
    mu_s = np.array([pair.mu_s for pair, _ in jobs])
    mu_t = np.array([pair.mu_t for pair, _ in jobs])
    zs = np.array([float(z) for _, z in jobs])

    def pred(idx: ArrayLike, th: NDArray[np.float64]) -> NDArray[np.bool_]:
        idx = np.asarray(idx, dtype=np.intp)
        if predicate is None or predicate is rest_possible_fast:
            return rest_possible_many(part, i, mu_s[idx], mu_t[idx], th, zs[idx])
        out = np.zeros(len(idx), dtype=bool)
        for q in np.unique(idx):
            sel = idx == q
            out[sel] = predicate(jobs[q][0], th[sel], float(zs[q]))
        return out

    return pred


def theta_f(pair: TipPair, z_ap: float, theta_hi: float | None = None) -> float:
    """θ_f for one friction value: where the driven phase really ends (docs/model.md §3).

    Never before θ_t (until the centre of mass passes over P the part cannot fall ahead
    of the jaw); ``theta_hi`` (default θ_max) ends the scan for the rest window above θ_t,
    so θ_f = θ_t when ``theta_hi`` <= θ_t.
    """
    hi = theta_hi if theta_hi is not None else pair.part.exterior_angle(0)
    return rest_windows(pair, z_ap, hi).theta_f


def lean_holds(
    part: Part,
    theta_d: float,
    points: NDArray[np.float64],
    normals: NDArray[np.float64],
    *,
    mu_s: float,
    mu_t: float,
) -> bool:
    """Whether the part can rest at θ_d on the table at P (friction ``mu_s``) leaning on the
    left jaw's flush faces (contacts ``points``, inward ``normals``, friction ``mu_t``),
    the jaws at rest: some non-negative forces in the cones balance gravity (docs/model.md
    §3.3, the lean after the fall)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    normals = np.asarray(normals, dtype=float).reshape(-1, 2)
    if len(points) == 0:
        return False
    table = np.array(cone_generators(_UP, mu_s, 0))  # P's full cone
    return _faces_hold(part, theta_d, table, points, normals, mu_t)


def _faces_hold(
    part: Part,
    theta_d: float,
    at_p: NDArray[np.float64],
    points: NDArray[np.float64],
    normals: NDArray[np.float64],
    mu_t: float,
    where: NDArray[np.float64] | None = None,
) -> bool:
    """Whether forces ``at_p`` (rows, at P, or at the rows of ``where``) and the faces'
    cones (μ_t) — each with a non-negative weight — balance gravity at θ_d: the contacts
    supply (0, 1, x_c / s)."""
    scale = part.scale
    c, s = math.cos(theta_d), math.sin(theta_d)
    com_x = c * part.com[0] - s * part.com[1]
    b = np.array([[0.0, 1.0, com_x / scale]])
    p_cols = wrench(at_p, np.zeros((len(at_p), 2)) if where is None else where, scale)
    cols = np.concatenate([p_cols, *_face_cols(points, normals, mu_t, scale)], axis=0).T[None]
    return bool(in_cone(b, cols)[0])


def lean_friction(
    part: Part,
    theta_d: float,
    points: NDArray[np.float64],
    normals: NDArray[np.float64],
    *,
    mu_t: float,
    mu_max: float = 57.29,
    rel: float = 1e-9,
) -> float:
    """The least table friction μ_s at which the part rests at θ_d leaning on the left
    jaw's flush faces (:func:`lean_holds`; a ladder condition): the lean holds for every
    μ_s at or above it (the table's cone only widens).  0 when it holds on a frictionless
    table, inf when it does not hold even at ``mu_max``.  Bisection to ``rel`` of μ_s."""

    def holds(mu: float) -> bool:
        return lean_holds(part, theta_d, points, normals, mu_s=mu, mu_t=mu_t)

    if holds(0.0):
        return 0.0
    if not holds(mu_max):
        return math.inf
    lo, hi = 0.0, mu_max
    while hi - lo > rel * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if holds(mid) else (mid, hi)
    return hi


def final_push(
    part: Part,
    theta_d: float,
    points: NDArray[np.float64],
    normals: NDArray[np.float64],
    *,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    supports: NDArray[np.float64] | None = None,
) -> Reason | None:
    """Whether the left jaw's flush faces can push the part along the table at θ_d (the
    fixturing phase, docs/model.md §3.4); None when they can, otherwise why not.

    ``supports`` are the part's points on the table, relative to P (default P alone; a
    part landed on its next face stands on both ends of that edge, docs/model.md §3.5):
    each slides right with its friction pointing left, and each has its full cone in the
    jam test.

    The part stands on P only (the pivot; nothing else touches the table at θ_d < θ_max)
    and touches the left jaw at ``points`` (both ends of every flush face, inward normals
    ``normals``, relative to P at θ_d).  Two conditions, each a cone test:

    * **sliding** — the part translating with the jaw (P sliding right, so its force is the
      cone edge n − μ_s t with the friction pointing left; the faces sticking, full cones)
      balances gravity, at ``mu_s_max`` — the largest table friction at which the push
      happens: μ_s,max, or less where the part reaches θ_d on both tips above it (the
      design search passes the height sample's ``push_friction``) — and at μ_t,min (the
      faces' cones only help).  The feasible μ_s form an
      interval (a ratio of a convex cone's coordinates) that need not reach 0: a part
      leaning on the left jaw past θ_t has no quasi-static equilibrium on a frictionless
      table (nothing resists the lean's horizontal thrust) and slides ahead of the jaw
      dynamically — beyond what this model decides, left to the simulation;
    * **no jamming** — no non-negative forces at P and the faces with a unit face normal
      total balance without gravity (the push would be resisted by the table alone), at the
      largest cones (``mu_s_max``, μ_t,max).

    Other modes (the part turning about P while pushed) are not excluded here; the
    rigid-body simulation checks the whole closing.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    normals = np.asarray(normals, dtype=float).reshape(-1, 2)
    if len(points) == 0:
        return Reason.of(
            Phase.FINAL_PUSH,
            "no-face",
            "the left jaw has no flush face to push with",
            theta=theta_d,
        )
    table_at = np.zeros((1, 2)) if supports is None else np.asarray(supports, float).reshape(-1, 2)
    if _final_push_jams(part, points, normals, mu_s_max, mu_t_max, table_at):
        return Reason.of(
            Phase.FINAL_PUSH,
            "jam",
            "the final push jams: the table and the left jaw's faces wedge the part at θ_d",
            theta=theta_d,
            friction=mu_t_max,
        )
    if not _final_push_slides(part, theta_d, points, normals, mu_s_max, mu_t_min, table_at):
        return Reason.of(
            Phase.FINAL_PUSH,
            "no-sliding",
            "the final push fails: the left jaw's faces cannot slide the part along the "
            f"table at θ_d (table friction {mu_s_max:.3g}, jaw friction {mu_t_min:.3g})",
            theta=theta_d,
            friction=mu_t_min,
        )
    return None


def _face_cols(
    points: NDArray[np.float64], normals: NDArray[np.float64], mu: float, scale: float
) -> list[NDArray[np.float64]]:
    """The wrenches of the faces' cone edges n − μt and n + μt at their points."""
    return [wrench(f, points, scale) for f in _face_forces(normals, mu)]


def _face_forces(normals: NDArray[np.float64], mu: float) -> list[NDArray[np.float64]]:
    t = tangent(normals)
    return [normals - mu * t, normals + mu * t]


def _final_push_jams(
    part: Part,
    points: NDArray[np.float64],
    normals: NDArray[np.float64],
    mu_s_max: float,
    mu_t_max: float,
    supports: NDArray[np.float64] | None = None,
) -> bool:
    """Whether the table at ``supports`` (default P) and the faces (full cones, μ_s,max,
    μ_t,max) can balance without gravity with a unit face normal force in total
    (:func:`final_push`'s jam)."""
    scale = part.scale
    at = np.zeros((1, 2)) if supports is None else supports
    up = np.array([[0.0, 1.0]])
    table = [up - mu_s_max * tangent(up), up + mu_s_max * tangent(up)]
    p_cols = [wrench(np.repeat(e, len(at), axis=0), at, scale) for e in table]
    faces = _face_cols(points, normals, mu_t_max, scale)
    cols = np.concatenate(
        [
            np.concatenate([np.concatenate(p_cols, axis=0), np.zeros((2 * len(at), 1))], axis=1),
            *(np.concatenate([f, np.ones((len(f), 1))], axis=1) for f in faces),
        ],
        axis=0,
    ).T[None]
    # the forces alone mostly show that no jam is possible (see jam_excluded)
    pushing = np.concatenate(_face_forces(normals, mu_t_max))
    return bool(
        not jam_excluded(np.concatenate(table)[None], pushing[None])[0]
        and in_cone(np.array([[0.0, 0.0, 0.0, 1.0]]), cols)[0]
    )


def _final_push_slides(
    part: Part,
    theta_d: float,
    points: NDArray[np.float64],
    normals: NDArray[np.float64],
    mu_s_max: float,
    mu_t_min: float,
    supports: NDArray[np.float64] | None = None,
) -> bool:
    """Whether the table contacts (P, or ``supports``) sliding right (μ_s,max) and the faces
    sticking (μ_t,min) balance gravity at θ_d (:func:`final_push`'s sliding)."""
    at = np.zeros((1, 2)) if supports is None else supports
    sliding = np.repeat(np.array([[-mu_s_max, 1.0]]), len(at), axis=0)  # (−μ_s N, N) each
    return _faces_hold(part, theta_d, sliding, points, normals, mu_t_min, at)
