"""Where the jaws are, relative to the part, over the whole closing (docs/model.md §3, §5).

Positions are in the *pivot frame*: origin at P (which slides along the table), axes
aligned with the world.  Each jaw's position is the x of its tip (A′ on the left jaw, A
on the right jaw) in that frame.  The phases and what the jaws do in each are the closing
schedule's (:mod:`jawopt.design.schedule`); under the default one:

* Pushing and driven toppling (0 <= θ <= θ_end): both tips touch their edges, so
  X_L(θ) = x_A′(θ) and X_R(θ) = x_A(θ) — the points of e_i and e_j at the tips' heights.
* When a fall follows, the drive goes on past θ_f by the schedule's overtravel (1°, at most
  half the way to θ_d), the tips still on their edges' lines, to θ_stop.
* Fall (θ_stop < θ <= θ_d): both jaws dwell while P slides right by Δx_P(θ) = ∫ k_A′ dθ
  (K2 with the jaws at rest, A′ maintained).  L stays on A′; R, at rest in the world,
  moves left in the pivot frame by Δx_P.
* Final closing at θ_d: R closes from X_R(θ_d) to its flush position (see
  :mod:`jawopt.design.segments`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from jawopt.design.schedule import (
    DEFAULT_SCHEDULE,
    ClosingSchedule,
    MotionState,
    Track,
    TrackView,
)
from jawopt.geometry.transforms import rotate_many
from jawopt.part import Part

__all__ = ["JawMotion", "jaw_motion"]


@dataclass(frozen=True, eq=False)
class JawMotion:
    """The two jaws' tip positions in the pivot frame at sampled angles.

    Attributes
    ----------
    thetas : (T,) float, radians, from 0 to θ_d
    x_left : (T,) float, X_L(θ)
    x_right : (T,) float, X_R(θ)
    theta_end : float, end of the driven phase (min(θ_f, θ_d))
    slide : (T,) float, Δx_P(θ) (0 before θ_stop)
    schedule : ClosingSchedule, the schedule the motion follows
    spans : tuple of (lo, hi) per phase of the schedule, the samples ``lo:hi`` it covers
        (empty for a phase that turns the part through no angle)
    theta_stop : float, where the driven phase ends and the jaws stop: θ_end, or past it
        by the schedule's overtravel when a fall follows (:class:`~jawopt.design.schedule.Drive`)
    left_contact : (int, float) or None, (e_i, z_A′) when the left jaw's tip holds A′ on
        e_i at every angle of the motion (every phase of the schedule keeps it there), so
        that its position between two samples is known exactly (:func:`left_track`) and
        need not be interpolated
    right_contact : (int, float, bool, float) or None, (e_j, z_A, hand-over, θ_hi) when the
        right jaw's tip holds A — on e_j, or along the right chain with the hand-over — at
        every sample up to θ_hi (the drive), so that its position between two samples up
        to there is known exactly (:func:`right_track`)
    slide_off : float or None, θ_off for a pushing tip on the landing edge (the part's far
        vertex of that edge sinks past A′ there and the part drops onto its face): the left
        jaw holds A′ on the edge up to there, and stays where it was in the pivot frame
        after (the jaws have opened to lower the part, P at rest) — docs/model.md §3.5
    """

    thetas: NDArray[np.float64]
    x_left: NDArray[np.float64]
    x_right: NDArray[np.float64]
    theta_end: float
    slide: NDArray[np.float64]
    schedule: ClosingSchedule = DEFAULT_SCHEDULE
    spans: tuple[tuple[int, int], ...] = ()
    theta_stop: float = math.nan
    left_contact: tuple[int, float] | None = None
    right_contact: tuple[int, float, bool, float] | None = None
    slide_off: float | None = None


def jaw_motion(
    part: Part,
    i: int,
    j: int,
    z_ap: float,
    z_a: float,
    theta_end: float,
    theta_d: float,
    step: float = math.radians(0.1),
    *,
    schedule: ClosingSchedule = DEFAULT_SCHEDULE,
    handover: bool = False,
    slide_off: tuple[float, float, float] | None = None,
) -> JawMotion:
    """Sample the jaws' motion for tips at heights z_A′ on e_i and z_A on e_j.

    With ``handover`` the right tip follows the part's right side at its height — on e_j,
    then across a vertex on the next edge (:func:`chain_track`) — instead of e_j's line.

    Each phase of ``schedule`` that turns the part is sampled over its θ interval at about
    ``step`` and says where the jaws are (:meth:`SchedulePhase.track`).  The default step
    (0.1°), with samples at θ_d − step/2^k (k = 1..12) in the last such phase, where the
    part closes onto the flush faces, keeps what a module could hide between samples below
    1e-8 of the part's area (checked with shapely on a 4× finer grid); at a uniform 1° a
    vertex sweeping across a face just before θ_d hid 1e-6.

    ``slide_off`` = (θ_on, θ_off, clearance) for a pushing tip on the landing edge
    (:func:`~jawopt.mechanics.landing.slide_off_angles`): the drive stops by θ_on (its
    overtravel at most half the way there), the left jaw holds A′ on the edge up to θ_off
    and rests in the pivot frame after (:attr:`JawMotion.slide_off`) — where A′ was at
    θ_off, or further back, ``clearance`` clear of the part's side at z_A′ as it drops
    onto its face, when that side comes further left.
    """
    samples: dict[int, NDArray[np.float64]] = {}  # phase index -> its samples
    after: float | None = None
    stop: float | None = None  # where the first phase that turns the part ends
    for p, phase in enumerate(schedule.phases):
        # the first phase (the drive) stops short of where A′ leaves the landing edge
        upto = theta_d if slide_off is None or stop is not None else min(theta_d, slide_off[0])
        interval = phase.theta_interval(theta_end, upto, after)
        if interval is not None:
            lo, hi = interval
            grid = np.linspace(lo, hi, max(2, math.ceil((hi - lo) / step) + 1))
            samples[p] = grid[1:] if samples else grid  # lo ended the phase before
            after = hi
            stop = hi if stop is None else stop
    if not samples:
        raise ValueError("the schedule has no phase that turns the part")
    # the part closes onto the flush faces as θ -> θ_d: sample ever closer to θ_d so that a
    # vertex sweeping across a face just before the end is seen
    last = max(samples)
    near = theta_d - step * 2.0 ** -np.arange(1, 13)
    near = near[near > (samples[last][0] if len(samples) > 1 else samples[last][-1])]
    samples[last] = np.unique(np.concatenate([samples[last], near]))
    thetas = np.concatenate(list(samples.values()))
    # L on A′, wherever a phase needs it (past θ_off of a landing: at rest in the pivot frame)
    off = None if slide_off is None else float(slide_off[1])
    if slide_off is None:
        x_left, k_left = _tip_track(part, i, thetas, z_ap)
    else:
        x_left, k_left = _landed(part, i, thetas, z_ap, slide_off[1], slide_off[2])

    def right_on_edge(
        angles: NDArray[np.float64],
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        if handover:
            return chain_track(part, j, angles, z_a)
        return _tip_track(part, j, angles, z_a)

    tracks: list[Track] = []
    spans: list[tuple[int, int]] = []
    at, start = 0, None
    for p, phase in enumerate(schedule.phases):
        if p not in samples:
            spans.append((at, at))
            continue
        th = samples[p]
        end = at + len(th)
        track = phase.track(TrackView(th, x_left[at:end], k_left[at:end], start, right_on_edge))
        tracks.append(track)
        spans.append((at, end))
        start = MotionState(
            float(th[-1]),
            float(track.x_left[-1]),
            float(track.x_right[-1]),
            float(track.slide[-1]),
            float(k_left[end - 1]),
        )
        at = end
    left = np.concatenate([t.x_left for t in tracks])
    on_a = bool(np.allclose(left, x_left, rtol=0.0, atol=1e-12 * part.scale))
    right = np.concatenate([t.x_right for t in tracks])
    held = np.isclose(right, right_on_edge(thetas)[0], rtol=0.0, atol=1e-12 * part.scale)
    held_to = int(np.argmin(held)) if not held.all() else len(held)  # samples [0, held_to)
    return JawMotion(
        thetas,
        left,
        right,
        float(theta_end),
        np.concatenate([t.slide for t in tracks]),
        schedule,
        tuple(spans),
        float(theta_end if stop is None else stop),
        (i, float(z_ap)) if on_a else None,
        (j, float(z_a), handover, float(thetas[held_to - 1])) if held_to > 1 else None,
        off,
    )


def stop_angle(part: Part, motion: JawMotion, dz: float = 0.0) -> float:
    """Where the drive leaves the part when the toppling tip is ``dz`` higher than designed:
    the first angle at which the jaws' separation, A′ on e_i and the tip at z_A + dz on the
    part's right side (e_j, or the right chain with the hand-over), is down to the
    separation the drive stops at (the gripper closes to a separation, not to an angle).
    θ_stop itself at dz = 0; inf if the separation is never reached within 30° past θ_stop.
    For a motion whose jaws both hold their tips over the drive (``left_contact``,
    ``right_contact``)."""
    if motion.left_contact is None or motion.right_contact is None:
        raise ValueError("stop_angle needs a motion whose jaws hold both tips on the part")
    i, z_ap = motion.left_contact
    j, z_a, handover, _ = motion.right_contact
    k = int(np.searchsorted(motion.thetas, motion.theta_stop - 1e-12))
    s_stop = float(motion.x_right[k] - motion.x_left[k])
    step = math.radians(0.01)
    grid = np.arange(0.0, motion.theta_stop + math.radians(30) + step, step)
    track = chain_track if handover else _tip_track
    sep = track(part, j, grid, z_a + dz)[0] - _tip_track(part, i, grid, z_ap)[0]
    reached = np.flatnonzero(sep <= s_stop + 1e-12 * part.scale)
    return float(grid[reached[0]]) if reached.size else math.inf


def _landed(
    part: Part, i: int, thetas: NDArray[np.float64], z_ap: float, off: float, clearance: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """A′'s track on e_i up to θ_off, and past it the left jaw at rest in the pivot frame
    (k = 0: the left jaw no longer slides P): where A′ was at θ_off, or ``clearance`` clear
    of the part's side at z_A′ over the drop to θ_d when that comes further left."""
    from jawopt.design.slices import part_slices

    x_left, k_left = _tip_track(part, i, np.minimum(thetas, off), z_ap)
    past = thetas > off
    if not past.any():
        return x_left, k_left
    x_off = float(x_left[past][0])  # the angles past θ_off were taken at θ_off
    side = part_slices(part, thetas[past], [z_ap])[0][:, 0]
    rest = min(x_off, float(np.min(side)) - clearance)
    return np.where(past, rest, x_left), np.where(past, 0.0, k_left)


def chain_track(
    part: Part, j: int, thetas: NDArray[np.float64], z: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """x of the part's rightmost point at height z, and K2's k there, at each θ: where a
    tip at that height on the right jaw touches the part (on e_j, then on whichever edge
    of the right side spans the height).  Where no edge facing the right jaw spans it (the
    part turned away from the tip), e_j's line, as :func:`_tip_track`."""
    x, k, _ = _chain(part, j, thetas, z)
    return x, k


def chain_edges(part: Part, j: int, thetas: NDArray[np.float64], z: float) -> list[int]:
    """The edge a tip at height z on the right jaw touches at each θ (:func:`chain_track`;
    e_j where none spans the height)."""
    return [int(e) for e in _chain(part, j, thetas, z)[2]]


def _chain(
    part: Part, j: int, thetas: NDArray[np.float64], z: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.intp]]:
    th = np.asarray(thetas, dtype=float)
    x_j, k_j = _tip_track(part, j, th, z)
    verts = rotate_many(part.vertices, th)  # (T, n, 2)
    normals = rotate_many(part.inward_normals, th)  # (T, n, 2)
    a, b = verts, np.roll(verts, -1, axis=1)
    za, zb = a[..., 1], b[..., 1]
    lo, hi = np.minimum(za, zb), np.maximum(za, zb)
    facing = normals[..., 0] < -1e-9
    spans = facing & (lo <= z) & (z <= hi) & (hi - lo > 1e-12)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = a[..., 0] + (z - za) / (zb - za) * (b[..., 0] - a[..., 0])
        kk = z - x * normals[..., 1] / normals[..., 0]
    x = np.where(spans, x, -np.inf)
    best = np.argmax(x, axis=1)
    rows = np.arange(len(th))
    found = np.isfinite(x[rows, best])
    return (
        np.where(found, x[rows, best], x_j),
        np.where(found, kk[rows, best], k_j),
        np.where(found, best, j),
    )


def _tip_track(
    part: Part, k: int, thetas: NDArray[np.float64], z: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """x of the point of edge k at height z, and K2's k there, at each θ (vectorised)."""
    a0, b0 = part.vertices[k], part.vertices[(k + 1) % part.n]
    turned = rotate_many(np.stack([a0, b0, part.inward_normals[k]]), thetas)  # (T, 3, 2)
    (ax, az), (bx, bz), (nx, nz) = (turned[:, q].T for q in range(3))
    # an edge turned horizontal (at θ_max the landing's right edge can be) has no point at
    # a height: inf there, which no track uses
    with np.errstate(divide="ignore", invalid="ignore"):
        x = ax + (z - az) / (bz - az) * (bx - ax)
        return x, z - x * nz / nx


def left_track(part: Part, motion: JawMotion, thetas: NDArray[np.float64]) -> NDArray[np.float64]:
    """X_L at ``thetas``: exact where the left jaw holds A′ on e_i all along
    (``motion.left_contact``), otherwise interpolated linearly between the motion's samples."""
    if motion.left_contact is not None:
        i, z_ap = motion.left_contact
        thetas = np.asarray(thetas, dtype=float)
        if motion.slide_off is None:
            return _tip_track(part, i, thetas, z_ap)[0]
        # on e_i up to θ_off, at rest in the pivot frame past it (the motion's last)
        on = _tip_track(part, i, np.minimum(thetas, motion.slide_off), z_ap)[0]
        return np.where(thetas > motion.slide_off, motion.x_left[-1], on)
    return np.interp(thetas, motion.thetas, motion.x_left)


def right_track(part: Part, motion: JawMotion, thetas: NDArray[np.float64]) -> NDArray[np.float64]:
    """X_R at ``thetas``: exact up to where the right jaw holds the toppling tip on the part
    (``motion.right_contact``), interpolated linearly between the motion's samples after."""
    thetas = np.asarray(thetas, dtype=float)
    out = np.interp(thetas, motion.thetas, motion.x_right)
    if motion.right_contact is not None:
        j, z_a, handover, hi = motion.right_contact
        held = thetas <= hi
        if held.any():
            track = chain_track if handover else _tip_track
            out[held] = track(part, j, thetas[held], z_a)[0]
    return out
