"""Candidate segments: the heights at which a flush module is usable (MODEL.md §5).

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

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from jawopt.design.motion import JawMotion
from jawopt.design.slices import part_slices, rotated_vertices
from jawopt.mechanics.contacts import edge_at
from jawopt.mechanics.intervals import Intervals
from jawopt.part import Part

__all__ = [
    "CandidateSegment",
    "candidate_segments",
    "facing_edges",
    "usable_heights",
    "vertex_tracks",
]

_FACE_TOL = 1e-9  # relative to the part's scale: the face may touch the part (flush)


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

    def endpoints(self, part: Part, theta_d: float) -> NDArray[np.float64]:
        """The segment's two end points on the edge at θ_d, (2, 2)."""
        e = edge_at(part, self.edge, theta_d)
        return np.stack([e.point_at_height(self.z_lo), e.point_at_height(self.z_hi)])


def facing_edges(part: Part, theta: float, side: int, margin: float = 1e-6) -> list[int]:
    """Edges whose outward normal points toward the jaw on ``side`` (−1 left, +1 right) at θ,
    and that are not horizontal."""
    out = []
    for k in range(part.n):
        e = edge_at(part, k, theta)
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
    samples: int = 160,
) -> Intervals:
    """Heights of ``edge`` (at θ_d) where a flush module on the ``side`` jaw never penetrates.

    ``x_final`` is the jaw's position (its tip's x in the pivot frame) in the final grasp;
    the jaw's positions over the motion are ``motion.x_left`` / ``x_right``.  Heights are
    tested on a grid of ``samples`` and each change refined by bisection to 1e-9 of the
    part's size.  The grid catches edges crossing a face; vertices, where the overshoot is
    largest, are followed on a finer angle grid by :func:`_vertex_sweeps`.
    """
    e = edge_at(part, edge, theta_d)
    lo, hi = e.heights(epsilon)
    lo = max(lo, 0.0)
    if hi <= lo:
        return Intervals()
    jaw_x = motion.x_left if side < 0 else motion.x_right
    tol = _FACE_TOL * part.scale

    verts = rotated_vertices(part, motion.thetas)

    def ok(z: NDArray[np.float64]) -> NDArray[np.bool_]:
        face = e.point_at_height(z)[..., 0] - x_final  # (Z,) in the jaw frame
        x_min, x_max = part_slices(part, motion.thetas, z, verts)  # (T, Z)
        at = face[None, :] + jaw_x[:, None]
        if side < 0:
            return np.all(at <= x_min + tol, axis=0)
        return np.all(at >= x_max - tol, axis=0)

    # between two vertex heights the part's slice is linear in z, so the overshoot past a
    # flush face is largest at a vertex; those are handled exactly by _vertex_sweeps below
    zs = np.linspace(lo, hi, samples)
    flags = ok(zs)
    change = np.flatnonzero(flags[1:] != flags[:-1])
    a, b = zs[change].copy(), zs[change + 1].copy()
    left_flag = flags[change]
    while a.size and np.max(b - a) > 1e-9 * part.scale:  # all transitions bisected at once
        m = 0.5 * (a + b)
        same = ok(m) == left_flag
        a, b = np.where(same, m, a), np.where(same, b, m)
    spans, start = [], (zs[0] if flags[0] else None)
    for k, c in enumerate(change):
        if flags[c + 1]:
            start = b[k]
        else:
            spans.append((start, a[k]))
            start = None
    if start is not None:
        spans.append((start, zs[-1]))
    usable = Intervals.from_spans(spans)
    return usable.subtract(_vertex_sweeps(part, e, side, motion, x_final, lo, hi))


def vertex_tracks(part: Part, motion: JawMotion, side: int, refine: int = 16):
    """The part's vertices and the jaw's position on a grid ``refine`` times finer than the
    motion's samples (the jaw interpolated linearly between samples).

    Returns
    -------
    thetas : (P,) float; jaw : (P,) float; vertices : (P, n, 2) float
    """
    th = motion.thetas
    jaw_x = motion.x_left if side < 0 else motion.x_right
    frac = np.linspace(0.0, 1.0, refine, endpoint=False)
    fine = (th[:-1, None] + frac[None, :] * np.diff(th)[:, None]).ravel()
    fine = np.concatenate([fine, th[-1:]])
    return fine, np.interp(fine, th, jaw_x), rotated_vertices(part, fine)


def _vertex_sweeps(
    part: Part, e, side: int, motion: JawMotion, x_final: float, lo: float, hi: float
) -> Intervals:
    """Heights swept by a part vertex that crosses the face between two sampled angles.

    Every vertex is followed on a grid 16 times finer than the motion's samples; the
    heights (within the edge's) at which it is inside the face's half-plane are excluded,
    one interval per run of consecutive inside positions.
    """
    tol = _FACE_TOL * part.scale
    d = e.direction
    _, jaw, verts = vertex_tracks(part, motion, side)
    face = e.a[0] + (verts[..., 1] - e.a[1]) * d[0] / d[1] - x_final + jaw[:, None]
    inside = (
        (side * (face - verts[..., 0]) < -tol)
        & (verts[..., 1] >= lo - tol)
        & (verts[..., 1] <= hi + tol)
    )
    out = []
    for v in range(part.n):
        flags = inside[:, v]
        if not flags.any():
            continue
        z = verts[:, v, 1]
        edges = np.flatnonzero(np.diff(np.concatenate([[0], flags.astype(int), [0]])))
        for a, b in zip(edges[::2], edges[1::2], strict=True):
            lo_run, hi_run = z[max(a - 1, 0) : b + 1].min(), z[max(a - 1, 0) : b + 1].max()
            out.append((float(lo_run) - tol, float(hi_run) + tol))
    return Intervals.from_spans(out)


def candidate_segments(
    part: Part,
    motion: JawMotion,
    theta_d: float,
    epsilon: float,
    *,
    x_final_left: float,
    x_final_right: float,
    min_height: float = 0.0,
) -> list[CandidateSegment]:
    """Every candidate segment of both jaws, ordered by jaw and height."""
    out = []
    for side, jaw, x_final in ((-1, "L", x_final_left), (1, "R", x_final_right)):
        for k in facing_edges(part, theta_d, side):
            e = edge_at(part, k, theta_d)
            sin = abs(e.b[1] - e.a[1]) / e.length  # contact length per unit of height
            for a, b in usable_heights(part, k, side, motion, x_final, theta_d, epsilon):
                if b - a > max(min_height, 1e-9 * part.scale):
                    out.append(CandidateSegment(jaw, k, float(a), float(b), float((b - a) / sin)))
    return sorted(out, key=lambda s: (s.jaw, s.z_lo, s.edge))
