"""Candidate segments: the heights at which a flush module is usable (docs/model.md §5).

A module's contact face lies on a part edge at the final pose θ_d.  The left jaw's face on
a left-facing edge e at height z sits, in the jaw's own frame, at
f(z) = x_e(z, θ_d) − X_L(θ_d); at angle θ the jaw is at X_L(θ), so the face is at
f(z) + X_L(θ).  The module fills the slice from the plate to the face, so height z is
usable iff f(z) + X_L(θ) <= x_min(z, θ) for every sampled θ of the motion (and mirrored
for the right jaw, whose frame is fixed by the final grasp).  The final closing cannot
make a flush module penetrate: at height z it moves toward a face that ends on the part's
boundary.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np
from numpy.typing import NDArray

from jawopt.design.motion import JawMotion, left_track, right_track
from jawopt.design.slices import rotated_vertices
from jawopt.mechanics.contacts import edges_at
from jawopt.mechanics.intervals import Intervals
from jawopt.part import Part

__all__ = [
    "CandidateSegment",
    "JawCandidates",
    "Module",
    "REFINE",
    "TipModule",
    "UsableHeights",
    "candidate_segments",
    "facing_edges",
    "usable_heights",
    "usable_heights_many",
    "vertex_tracks",
]

REFINE = 16  # vertex tracks' angles per motion step: the motion's angles are every REFINE-th
_FACE_TOL = 1e-9  # relative to the part's scale: the face may touch the part (flush)

Tracks = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]
"""(angles (P,), jaw positions (P,), the part's vertices (P, n, 2)): see vertex_tracks."""
# the spans' faces, lowest and highest heights (see _edge_spans)
_Spans = tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.float64]]
# disjoint runs of heights: their starts and ends, ascending (see _runs)
_Runs = tuple[NDArray[np.float64], NDArray[np.float64]]


@dataclass(frozen=True)
class CandidateSegment:
    """A maximal run of usable heights on one edge for one jaw.

    Attributes
    ----------
    jaw : "L" or "R"
    edge : int, canonical edge of the placed part
    z_lo, z_hi : float, heights of the segment's ends at θ_d
    length : float, length along the edge (the contact length it offers)
    """

    jaw: str
    edge: int
    z_lo: float
    z_hi: float
    length: float

    is_tip: ClassVar[Literal[False]] = False  # a flush module (see TipModule)

    def endpoints(self, part: Part, theta_d: float) -> NDArray[np.float64]:
        """The segment's two end points on the edge at θ_d, (2, 2)."""
        e = edges_at(part, theta_d)[self.edge]
        return np.stack([e.point_at_height(self.z_lo), e.point_at_height(self.z_hi)])


@dataclass(frozen=True)
class TipModule:
    """A dedicated toppling-tip module on the right jaw: its corner is the tip A at
    ``z_hi``, its face runs down and back from there, and it touches the part only as the
    tip — no flush face, so no contact length and no contact in the final grasp.

    Attributes
    ----------
    jaw : "R"
    z_lo, z_hi : float, heights of the module's bottom and of the tip
    """

    jaw: str
    z_lo: float
    z_hi: float

    is_tip: ClassVar[Literal[True]] = True
    length: ClassVar[float] = 0.0  # it offers no contact length
    edge: ClassVar[None] = None  # it lies on no edge of the part


Module = CandidateSegment | TipModule
"""A module of a jaw profile: a flush candidate segment or a dedicated tip module."""


def facing_edges(part: Part, theta: float, side: int, margin: float = 1e-6) -> list[int]:
    """Edges whose outward normal points toward the jaw on ``side`` (−1 left, +1 right) at θ,
    and that are not horizontal."""
    out = []
    for k, e in enumerate(edges_at(part, theta)):
        if -side * e.normal[0] > margin and abs(e.b[1] - e.a[1]) > 1e-12 * e.length:
            out.append(k)
    return out


def usable_heights(
    part: Part,
    edge: int,
    side: int,
    motion: JawMotion,
    x_final: float,
    theta_d: float,
    epsilon: float,
    refine: int = REFINE,
    tracks: Tracks | None = None,
    clearance: float = 0.0,
) -> Intervals:
    """Heights of ``edge`` (at θ_d) where a flush module on the ``side`` jaw never penetrates.

    ``x_final`` is the jaw's position (its tip's x in the pivot frame) in the final grasp;
    the jaw's positions over the motion are ``motion.x_left`` / ``x_right``.

    Exact at every angle tested: the module's face at height z sits at
    x_f(z) = face(z) + X(θ), linear in z, and the part's boundary is a union of straight
    edges, so on each part edge the gap side·(x_f − x_edge) is linear along the edge and the
    heights where it is negative form one interval per edge, found in closed form.  The
    union of those intervals over every edge and angle is removed from the face's heights.
    Angles: the motion's samples refined ``refine`` times (the jaw position interpolated
    linearly between samples), so that a vertex cannot poke into a module between samples;
    ``tracks`` passes :func:`vertex_tracks` (same ``refine``) when many edges share them.

    ``clearance`` > 0 keeps the module that distance (Euclidean) from every part edge but
    its own and the two next to it, at every angle tested: such an edge's gap to the face
    line must be at least clearance·√(1 + c1²) (c1 the face's slope dx/dz), and the heights
    it blocks are widened by the clearance at both ends (the module's horizontal sides).
    The module's own edge closes onto its face at the end (its flush contact; for the
    pushing tip's module, all along) and is held to non-penetration only; its neighbours
    meet it at the vertices the face ends ε short of, so their least gap to the face line
    rises linearly from 0 at that vertex to the full one at their far end (no widening).
    """
    return usable_heights_many(
        part, [edge], side, motion, x_final, theta_d, epsilon, refine, tracks, clearance
    )[0]


def usable_heights_many(
    part: Part,
    edges: Sequence[int],
    side: int,
    motion: JawMotion,
    x_final: float,
    theta_d: float,
    epsilon: float,
    refine: int = REFINE,
    tracks: Tracks | None = None,
    clearance: float = 0.0,
) -> list[Intervals]:
    """:func:`usable_heights` of several edges for one jaw, all faces in one array pass
    over the shared vertex tracks (see :class:`UsableHeights`)."""
    return UsableHeights(
        part, edges, side, motion, x_final, theta_d, epsilon, refine, tracks, clearance
    ).refined()


class UsableHeights:
    """:func:`usable_heights` of several edges for one jaw, in two steps: the heights clear
    at the motion's samples (:meth:`at_samples`, computed on construction — a superset of
    the answer, as refining only removes heights: an upper bound a search can rank by
    before it decides), then the answer (:meth:`refined`, computed on first call).

    A part edge's gap to a face is linear along it, so only the edges with a negative gap
    at an end can cross the face; at the motion's samples the edges' end gaps are the
    vertices' gaps (computed once per face), and only the refined angles and edges that
    can add a crossing are evaluated (see the bounds in :meth:`_refine_candidates`):
    those that come near the face, reach its heights and reach what the samples left
    clear of them (a refined span inside the samples' removed heights removes nothing
    more).
    """

    def __init__(
        self,
        part: Part,
        edges: Sequence[int],
        side: int,
        motion: JawMotion,
        x_final: float,
        theta_d: float,
        epsilon: float,
        refine: int = REFINE,
        tracks: Tracks | None = None,
        clearance: float = 0.0,
    ) -> None:
        if tracks is None:
            tracks = vertex_tracks(part, motion, side, refine)
        self._part, self._side, self._motion, self._refine = part, side, motion, refine
        self._tracks = tracks
        self._answer: list[Intervals] | None = None
        _, jaw, verts = tracks  # (P,), (P, n, 2)
        self._tol = tol = _FACE_TOL * part.scale
        self._out = out = [Intervals() for _ in edges]
        self._faces = faces = _module_faces(part, edges, theta_d, epsilon, x_final)
        self._samples = list(out)
        if not faces:
            self._answer = list(out)
            return
        n = part.n
        cv, cj = verts[::refine], jaw[::refine]
        self._slack = slack = 1e-12 * part.scale
        self._nxt = nxt = (np.arange(n) + 1) % n  # edge k runs from vertex k to nxt[k]
        zc, zn = cv[..., 1], cv[..., 1][:, nxt]  # edge k's end heights, (T, n)
        self._ez = ez_lo, ez_hi = np.minimum(zc, zn), np.maximum(zc, zn)
        # every face at once, (F, ...): the vertices' gaps at the samples (>= 0 where
        # clear); part edge k's gaps at the samples are gap[..., k] and gap[..., nxt[k]]
        self._qs = qs = [face[0] for face in faces]
        lo_f, hi_f, c0, c1 = (np.array([face[m] for face in faces]) for m in (1, 2, 3, 4))
        self._lo_f, self._hi_f, self._c0, self._c1 = lo_f, hi_f, c0, c1
        gap = side * (c0[:, None, None] + c1[:, None, None] * cv[..., 1] + cj[:, None] - cv[..., 0])
        self._gap = gap = gap + tol
        # the clearance: per face and part edge, the least gap to the face line (0 on the
        # face's own edge) and the widening of the heights it blocks (see usable_heights)
        self._clr = clr = float(clearance)
        self._thr: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
        self._pad: NDArray[np.float64] | None = None
        if clr > 0:
            # the least gap at each part edge's start and end vertex, (F, n) each: full on
            # every edge but the face's own (none) and its neighbours (none at the vertex
            # they share with it, rising linearly to full at their far end)
            own = np.array([edges[q] % n for q in qs])
            full = np.repeat((clr * np.hypot(1.0, c1))[:, None], n, axis=1)
            rows = np.arange(len(faces))
            thr_a, thr_b, pad = full.copy(), full.copy(), np.full(full.shape, clr)
            thr_a[rows, own] = thr_b[rows, own] = 0.0
            thr_a[rows, (own + 1) % n] = 0.0  # starts where the face's edge ends
            thr_b[rows, (own - 1) % n] = 0.0  # ends where the face's edge starts
            for k in (own, (own + 1) % n, (own - 1) % n):
                pad[rows, k] = 0.0
            self._thr, self._pad = (thr_a, thr_b), pad
        # the motion's samples: each face's heights clear at every sample, U0
        sg0, sg1 = gap.reshape(len(faces), -1), gap[:, :, nxt].reshape(len(faces), -1)
        if self._thr is not None:
            shape = gap.shape
            sg0 = sg0 - np.broadcast_to(self._thr[0][:, None, :], shape).reshape(len(faces), -1)
            sg1 = sg1 - np.broadcast_to(self._thr[1][:, None, :], shape).reshape(len(faces), -1)
        reach_face = (ez_hi.ravel()[None] >= (lo_f - slack - clr)[:, None]) & (
            ez_lo.ravel()[None] <= (hi_f + slack + clr)[:, None]
        )
        sf, si = np.nonzero(((sg0 < 0) | (sg1 < 0)) & reach_face)
        s_pad = None if self._pad is None else self._pad[sf, si % n]
        s_face, s_lo, s_hi = _edge_spans(
            sf, zc.ravel()[si], zn.ravel()[si], sg0[sf, si], sg1[sf, si], lo_f, hi_f, s_pad
        )
        self._runs0 = runs0 = _runs_all(len(faces), s_face, s_lo, s_hi)
        self._clear0 = [_clear(float(lo_f[f]), float(hi_f[f]), runs0[f]) for f in range(len(faces))]
        for q, heights in zip(qs, self._clear0, strict=True):
            self._samples[q] = heights

    def at_samples(self) -> list[Intervals]:
        """Per edge, the heights clear at every motion sample (they contain the answer)."""
        return list(self._samples)

    def refined(self) -> list[Intervals]:
        """Per edge, the usable heights (:func:`usable_heights`)."""
        if self._answer is None:
            self._answer = self._refined()
        return list(self._answer)

    def _refined(self) -> list[Intervals]:
        """The usable heights: the spans the refined angles add (of the candidates
        :meth:`_refine_candidates` keeps) joined to the samples' runs."""
        part, side, refine = self._part, self._side, self._refine
        _, jaw, verts = self._tracks
        faces, out, qs = self._faces, list(self._out), self._qs
        n, nxt, tol = part.n, self._nxt, self._tol
        lo_f, hi_f, c0, c1 = self._lo_f, self._hi_f, self._c0, self._c1
        runs0, clear0 = self._runs0, self._clear0
        fi, iq, k = self._refine_candidates()
        vx, vz = verts[..., 0].ravel(), verts[..., 1].ravel()  # (P n,): flat gathers
        rows = (iq[:, None] * refine + np.arange(1, refine)[None, :]).ravel()
        redges, rface = np.repeat(k, refine - 1), np.repeat(fi, refine - 1)
        ia, ib, jw = rows * n + redges, rows * n + nxt[redges], jaw[rows]
        az, bz = vz[ia], vz[ib]
        g0 = side * (c0[rface] + c1[rface] * az + jw - vx[ia]) + tol
        g1 = side * (c0[rface] + c1[rface] * bz + jw - vx[ib]) + tol
        r_pad = None
        if self._thr is not None:
            g0, g1 = g0 - self._thr[0][rface, redges], g1 - self._thr[1][rface, redges]
        bad = (g0 < 0) | (g1 < 0)
        if self._pad is not None:
            r_pad = self._pad[rface[bad], redges[bad]]
        r_face, r_lo, r_hi = _edge_spans(
            rface[bad], az[bad], bz[bad], g0[bad], g1[bad], lo_f, hi_f, r_pad
        )
        # the union of all spans is that of the samples' runs and the refined spans
        counts = [run[0].size for run in runs0]
        runs = _runs_all(
            len(faces),
            np.concatenate([np.repeat(np.arange(len(faces)), counts), r_face]),
            np.concatenate([*(run[0] for run in runs0), r_lo]),
            np.concatenate([*(run[1] for run in runs0), r_hi]),
        )
        for f, q in enumerate(qs):
            refined = runs[f][0].size != runs0[f][0].size or not (
                np.array_equal(runs[f][0], runs0[f][0]) and np.array_equal(runs[f][1], runs0[f][1])
            )
            out[q] = _clear(float(lo_f[f]), float(hi_f[f]), runs[f]) if refined else clear0[f]
        return out

    def _refine_candidates(self) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
        """(face, motion interval, part edge) of every refined angle's edge that can add a
        crossing to a face's heights, by the bounds below."""
        part, motion = self._part, self._motion
        nxt, slack, c1 = self._nxt, self._slack, self._c1
        lo_f, hi_f = self._lo_f, self._hi_f
        gap, (ez_lo, ez_hi) = self._gap, self._ez
        clear0 = self._clear0
        # Between two motion samples a vertex (at distance r from P) moves along an arc of
        # angle Δθ and the jaw linearly, and the gap side·(c0 + c1 z + X − x) is linear in
        # the vertex's position (gradient norm √(1 + c1²)) and in the jaw's: at a fraction
        # s of the interval it differs from (1 − s) g0 + s g1 only by the arc's departure
        # from its chord, at most the sagitta r (1 − cos(Δθ/2)) = 2 r sin²(Δθ/4).  So the
        # gap stays >= min(g0, g1) − √(1 + c1²) · sagitta at every refined angle, and only
        # the intervals where that can be negative are refined (the result is that of
        # refining everywhere; twice the bound and 1e-12 of the part's scale cover
        # rounding).  A part edge can only cut a face's heights [lo, hi] where its own
        # heights reach them, and a vertex's height moves by at most r Δθ over an
        # interval: edges out of reach of the face's heights are dropped too.
        r = np.hypot(part.vertices[:, 0], part.vertices[:, 1])
        dth = np.diff(motion.thetas)
        sag = 2.0 * r[None, :] * np.sin(0.25 * dth)[:, None] ** 2  # (T − 1, n)
        reach = (r.max() * dth)[:, None] + slack  # (T − 1, 1)
        iz_lo = np.minimum(ez_lo[:-1], ez_lo[1:]) - reach  # (T − 1, n): interval, edge
        iz_hi = np.maximum(ez_hi[:-1], ez_hi[1:]) + reach
        # (with a clearance: a vertex's least gap is the largest of its edges' thresholds,
        # and the heights an edge blocks reach the clearance further)
        clr = self._clr
        bound = 2.0 * np.hypot(1.0, c1)[:, None, None] * sag
        if clr > 0:
            bound = bound + clr * np.hypot(1.0, c1)[:, None, None]
        near = np.minimum(gap[:, :-1], gap[:, 1:]) < bound + slack
        # inside an interval only the edges with a near end that reach the face's heights
        near_edge = (
            (near | near[:, :, nxt])
            & (iz_hi[None] >= (lo_f - clr)[:, None, None])
            & (iz_lo[None] <= (hi_f + clr)[:, None, None])
        )
        # a refined angle can only remove heights of U0 that its edge's heights reach; an
        # interval and edge whose reach misses U0 adds nothing (U0 less its spans is U0)
        fi, iq, k = np.nonzero(near_edge)
        hit = np.zeros(fi.size, dtype=bool)
        for f, u0 in enumerate(clear0):
            if u0.empty:
                continue
            mine = np.flatnonzero(fi == f)
            u_lo = np.array([a for a, _ in u0.spans])
            u_hi = np.array([b for _, b in u0.spans])
            lo_e, hi_e = iz_lo[iq[mine], k[mine]] - clr, iz_hi[iq[mine], k[mine]] + clr
            first = np.searchsorted(u_hi, lo_e)  # the first of U0's spans ending at or above
            hit[mine] = (first < u_lo.size) & (u_lo[np.minimum(first, u_lo.size - 1)] <= hi_e)
        return fi[hit], iq[hit], k[hit]


# a face: (index in the answer, lowest height, highest, c0, c1), its x = c0 + c1 z
_Face = tuple[int, float, float, float, float]


def _module_faces(
    part: Part, edges: Sequence[int], theta_d: float, epsilon: float, x_final: float
) -> list[_Face]:
    """The faces of flush modules on ``edges`` at θ_d (ε from their vertices, above the
    table) in the frame of the jaw whose final position is ``x_final``; an edge without
    such heights has none."""
    faces = []
    table = edges_at(part, theta_d)
    for q, edge in enumerate(edges):
        e = table[edge % part.n]
        lo, hi = e.heights(epsilon)
        lo = max(lo, 0.0)
        if hi <= lo:
            continue
        d = e.direction
        c1 = d[0] / d[1]
        faces.append((q, lo, hi, e.a[0] - e.a[1] * c1 - x_final, c1))  # x = c0 + c1 z
    return faces


def _edge_spans(
    face: NDArray[np.intp],
    za: NDArray[np.float64],
    zb: NDArray[np.float64],
    g0: NDArray[np.float64],
    g1: NDArray[np.float64],
    lo_f: NDArray[np.float64],
    hi_f: NDArray[np.float64],
    pad: NDArray[np.float64] | None = None,
) -> _Spans:
    """The heights along part edges (from height za to zb) where the gap, linear from g0
    to g1, is negative, each widened by ``pad`` at both ends when given; only the spans
    that meet their face's heights (lo_f, hi_f)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t_cross = np.clip(g0 / (g0 - g1), 0.0, 1.0)
    z1 = za + np.where(g0 < 0, 0.0, t_cross) * (zb - za)
    z2 = za + np.where(g1 < 0, 1.0, t_cross) * (zb - za)
    starts, ends = np.minimum(z1, z2), np.maximum(z1, z2)
    if pad is not None:
        starts, ends = starts - pad, ends + pad
    keep = (ends > lo_f[face]) & (starts < hi_f[face])
    return face[keep], starts[keep], ends[keep]


def _runs_all(
    count: int, face: NDArray[np.intp], starts: NDArray[np.float64], ends: NDArray[np.float64]
) -> list[_Runs]:
    """:func:`_runs` of each face f in range(count), of the spans with ``face == f``."""
    order = np.lexsort((starts, face))  # by face, then by start
    face, starts, ends = face[order], starts[order], ends[order]
    bounds = np.searchsorted(face, np.arange(count + 1))
    return [
        _runs(starts[bounds[f] : bounds[f + 1]], ends[bounds[f] : bounds[f + 1]])
        for f in range(count)
    ]


def _runs(starts: NDArray[np.float64], ends: NDArray[np.float64]) -> _Runs:
    """The union of the spans [starts, ends] (starts ascending) as disjoint runs, in order
    (spans that touch are one run); the runs' ends are the spans' own values."""
    if starts.size == 0:
        return starts, ends
    ends = np.maximum.accumulate(ends)
    new_run = np.concatenate([[True], starts[1:] > ends[:-1]])
    # a run ends just before the next begins: its highest end is the running maximum there
    last = np.concatenate([np.flatnonzero(new_run)[1:] - 1, [ends.size - 1]])
    return starts[new_run], ends[last]


def _clear(lo: float, hi: float, runs: _Runs) -> Intervals:
    """[lo, hi] less the union of the ``runs`` (see :func:`_runs`)."""
    return Intervals.of((lo, hi)).subtract(Intervals.from_spans(zip(*runs, strict=True)))


def _both(sets: list[list[Intervals]]) -> list[Intervals]:
    """Per edge, the heights in every one of ``sets`` (one list of Intervals per motion)."""
    if len(sets) == 1:
        return sets[0]
    out = []
    for per_edge in zip(*sets, strict=True):
        acc = per_edge[0]
        for more in per_edge[1:]:
            acc = acc.intersect(more)
        out.append(acc)
    return out


def vertex_tracks(
    part: Part,
    motion: JawMotion,
    side: int,
    refine: int = REFINE,
    vertices: NDArray[np.float64] | None = None,
) -> Tracks:
    """The part's vertices and the jaw's position on a grid ``refine`` times finer than the
    motion's samples: the left jaw exactly where it holds A′ on e_i all along
    (:func:`jawopt.design.motion.left_track`; interpolating it put the pushing module's
    own contact a hair inside the part, 1e-6 to 5e-4 of the size above z_A′, and refused
    every θ_d of the bundled isosceles triangle), the right jaw exactly while it holds the
    toppling tip on the part (:func:`jawopt.design.motion.right_track`) and interpolated
    linearly between samples after.

    ``vertices`` may pass the rotated vertices of an earlier call on a motion with the
    same angles (they depend on the angles only).

    Returns
    -------
    thetas : (P,) float; jaw : (P,) float; vertices : (P, n, 2) float
    """
    th = motion.thetas
    frac = np.linspace(0.0, 1.0, refine, endpoint=False)
    fine = (th[:-1, None] + frac[None, :] * np.diff(th)[:, None]).ravel()
    fine = np.concatenate([fine, th[-1:]])
    if vertices is None or len(vertices) != len(fine):
        vertices = rotated_vertices(part, fine)
    jaw = left_track(part, motion, fine) if side < 0 else right_track(part, motion, fine)
    return fine, jaw, vertices


def candidate_segments(
    part: Part,
    motion: JawMotion,
    theta_d: float,
    epsilon: float,
    *,
    x_final_left: float | None,
    x_final_right: float | None,
    min_height: float = 0.0,
    vertices: NDArray[np.float64] | None = None,
    clearance: float = 0.0,
) -> list[CandidateSegment]:
    """Every candidate segment of both jaws (of one, when the other's final position is
    None), ordered by jaw and height.  ``vertices``: see :func:`vertex_tracks`;
    ``clearance``: see :func:`usable_heights`."""
    out = []
    for side, x_final in ((-1, x_final_left), (1, x_final_right)):
        if x_final is not None:
            out += JawCandidates(
                part, motion, theta_d, epsilon, side, x_final, min_height, vertices, clearance
            ).refined()
    return sorted(out, key=lambda s: (s.jaw, s.z_lo, s.edge))


class JawCandidates:
    """One jaw's candidate segments in two steps: those clear at the motion's samples
    (:meth:`at_samples`, on construction: each contains the true ones, a bound a search
    can rank by), then the true ones (:meth:`refined`, on first call; see
    :class:`UsableHeights`).  Both ordered by height."""

    def __init__(
        self,
        part: Part,
        motion: JawMotion,
        theta_d: float,
        epsilon: float,
        side: int,
        x_final: float,
        min_height: float = 0.0,
        vertices: NDArray[np.float64] | None = None,
        clearance: float = 0.0,
        also: JawMotion | None = None,
    ) -> None:
        self._part, self._theta_d, self._side = part, theta_d, side
        self._min_height = min_height
        tracks = vertex_tracks(part, motion, side, vertices=vertices)
        self.vertices = tracks[2]  # the part's vertices over the refined angles
        self._edges = facing_edges(part, theta_d, side)
        # the heights usable over ``motion`` and, when given, over the motion ``also`` (the
        # same angles, the jaw elsewhere: another way the part may move), both
        self._heights = [
            UsableHeights(
                part,
                self._edges,
                side,
                m,
                x_final,
                theta_d,
                epsilon,
                tracks=vertex_tracks(part, m, side, vertices=self.vertices) if k else tracks,
                clearance=clearance,
            )
            for k, m in enumerate([motion] if also is None else [motion, also])
        ]
        self._samples = self._segments(_both([h.at_samples() for h in self._heights]))
        self._refined: list[CandidateSegment] | None = None

    def at_samples(self) -> list[CandidateSegment]:
        return list(self._samples)

    def refined(self) -> list[CandidateSegment]:
        if self._refined is None:
            self._refined = self._segments(_both([h.refined() for h in self._heights]))
        return list(self._refined)

    def _segments(self, usable: list[Intervals]) -> list[CandidateSegment]:
        part, jaw = self._part, ("L" if self._side < 0 else "R")
        out = []
        for k, heights in zip(self._edges, usable, strict=True):
            e = edges_at(part, self._theta_d)[k]
            sin = abs(e.b[1] - e.a[1]) / e.length  # contact length per unit of height
            for a, b in heights:
                if b - a > max(self._min_height, 1e-9 * part.scale):
                    out.append(CandidateSegment(jaw, k, float(a), float(b), float((b - a) / sin)))
        return sorted(out, key=lambda s: (s.z_lo, s.edge))
