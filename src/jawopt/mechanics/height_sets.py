"""The per-angle feasible sets of the toppling tip, batched (docs/model.md §4.2–4.4).

At each sampled (θ, z_A′) of a tip pair, the heights z_A of the toppling tip that are on
e_j (ε from its vertices), in the rolling set at every sampled jaw friction, and outside
the wedge and pinch sets — condition 5 of :mod:`jawopt.mechanics.feasible`, whose
driven-phase intersection and zoom (:func:`refine`) are built on these.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.geometry.transforms import rotate_many
from jawopt.mechanics.backends import BACKENDS, MechanicsBackend
from jawopt.mechanics.functions import TipPair
from jawopt.mechanics.heights import FeasibilityOptions
from jawopt.mechanics.intervals import Intervals
from jawopt.mechanics.reasons import Edge, Phase, Reason
from jawopt.part import Part

__all__ = ["edge_states", "feasible_sets", "refine", "tip_setups"]


def edge_states(
    part: Part, k: int, thetas: ArrayLike, epsilon: float
) -> tuple[NDArray[np.bool_], NDArray[np.float64], NDArray[np.float64]]:
    """Per angle: whether edge k faces the right jaw (n_x < 0 outward), and the lowest
    and highest heights of its part ε from its vertices (lo > hi when the edge is
    shorter than 2ε)."""
    th = np.atleast_1d(np.asarray(thetas, dtype=float))
    a0, b0 = part.vertices[k % part.n], part.vertices[(k + 1) % part.n]
    facing = -rotate_many(part.inward_normals[k % part.n], th)[:, 0] > 1e-9
    length = float(part.edge_lengths[k % part.n])
    if 2 * epsilon >= length:
        return facing, np.full(th.shape, np.inf), np.full(th.shape, -np.inf)
    u = (b0 - a0) / length
    ends = rotate_many(np.stack([a0 + epsilon * u, b0 - epsilon * u]), th)  # (T, 2, 2)
    z0, z1 = ends[:, 0, 1], ends[:, 1, 1]
    return facing, np.minimum(z0, z1), np.maximum(z0, z1)


# (per tip pair: the worst case; per sampled jaw friction, per tip pair: one for rolling)
TipSetups = tuple[list[TipPair], list[list[TipPair]]]
# one entry's feasible z_A set and, when it is empty, why
SetAndReason = tuple[Intervals, Reason | None]


def tip_setups(
    part: Part, tips: Sequence[tuple[int, int]], mu_s_max: float, mus: Sequence[float]
) -> TipSetups:
    """The tip set-ups the height sets use: per tip pair the worst case (largest jaw
    friction) for the wedge and pinch sets, and per sampled jaw friction and tip pair one
    for rolling."""
    return (
        [TipPair.trusted(part, i, j, mu_s_max, mus[-1]) for i, j in tips],
        [[TipPair.trusted(part, i, j, mu_s_max, mt) for i, j in tips] for mt in mus],
    )


def feasible_sets(
    part: Part,
    tips: Sequence[tuple[int, int]],
    epsilon: float,
    mu_s_max: float,
    mus: Sequence[float],
    options: FeasibilityOptions,
    thetas: ArrayLike,
    zs: ArrayLike,
    which: ArrayLike,
    groups: Sequence[int] | NDArray[np.intp] | None = None,
    setups: TipSetups | None = None,
    until: NDArray[np.float64] | None = None,
) -> list[SetAndReason]:
    """The feasible z_A set at each (θ, z_A′) of tip pair ``tips[which[k]]``, and the
    reason when it is empty.

    With ``groups`` (one label per entry, entries of a group in θ order) a group's
    entries after the first where its running intersection is empty are left out of
    the wedge and pinch sets, the costly part (their result is that of the edge and
    rolling checks alone, which the caller never reads past the empty one).  ``setups``
    passes :func:`tip_setups`, built once by the caller.  ``until`` (entries × sampled
    jaw frictions), when given: the angle from which each jaw friction's rolling set no
    longer binds an entry — its own driven phase has ended (its θ_f: the part leaves the
    toppling tip and falls there at that friction), although the jaws drive on to the
    largest θ_f; an entry past every sample's end keeps them all.

    Two stages: the edge and rolling checks of every entry (:func:`_edge_and_rolling`),
    then the wedge and pinch sets of those still alive (:func:`_wedge_and_pinch`).
    """
    backend = BACKENDS[options.backend]
    thetas = np.asarray(thetas, dtype=float)
    zs = np.asarray(zs, dtype=float)
    which = np.asarray(which, dtype=np.intp)
    worst, rolls = tip_setups(part, tips, mu_s_max, mus) if setups is None else setups
    j_of = np.asarray([j for _, j in tips], dtype=np.intp)[which]
    stage, todo = _edge_and_rolling(
        part, epsilon, backend, rolls, thetas, zs, which, j_of, groups, until
    )
    return _wedge_and_pinch(backend, worst, thetas, zs, which, j_of, stage, todo)


def _edge_and_rolling(
    part: Part,
    epsilon: float,
    backend: MechanicsBackend,
    rolls: list[list[TipPair]],
    thetas: NDArray[np.float64],
    zs: NDArray[np.float64],
    which: NDArray[np.intp],
    j_of: NDArray[np.intp],
    groups: Sequence[int] | NDArray[np.intp] | None,
    until: NDArray[np.float64] | None = None,
) -> tuple[list[SetAndReason], list[int]]:
    """The first stage of :func:`feasible_sets`: each entry's set after the edge and
    rolling checks (and the reason when it is empty), and the entries the wedge and pinch
    sets are still needed for (non-empty, and not past the end of their group)."""
    count = len(thetas)
    # every sampled jaw friction in one evaluation: the rows once per value
    flat = backend.rolling_rows(
        [row[q] for row in rolls for q in which],
        np.tile(thetas, len(rolls)),
        np.tile(zs, len(rolls)),
    )
    rolling = [flat[m * count : (m + 1) * count] for m in range(len(rolls))]
    stage: list[SetAndReason] = []
    running: dict[int, Intervals] = {}
    dead: set[int] = set()
    todo = []
    facing, e_lo, e_hi = np.zeros(count, dtype=bool), np.empty(count), np.empty(count)
    for j in np.unique(j_of):
        rows = np.flatnonzero(j_of == j)
        facing[rows], e_lo[rows], e_hi[rows] = edge_states(part, int(j), thetas[rows], epsilon)
    for k, th in enumerate(thetas):
        stage.append(
            _edge_and_rolling_entry(
                float(th),
                int(j_of[k]),
                bool(facing[k]),
                e_lo[k],
                e_hi[k],
                _binding(rolling, k, th, until),
                zs[k],
            )
        )
        g = -1 if groups is None else int(groups[k])
        if g in dead:
            continue
        if not stage[-1][0].empty:
            todo.append(k)
        if groups is not None:
            running[g] = running.get(g, Intervals.of((-math.inf, math.inf))).intersect(stage[-1][0])
            if running[g].empty:
                dead.add(g)
    return stage, todo


def _binding(
    rolling: list[list[Intervals]], k: int, th: float, until: NDArray[np.float64] | None
) -> list[Intervals]:
    """Entry k's rolling sets of the jaw frictions whose driven phase lasts past ``th``
    (all of them without ``until``; when none does, those whose phase lasts longest)."""
    sets = [r[k] for r in rolling]
    if until is None:
        return sets
    kept = [s for s, end in zip(sets, until[k], strict=True) if th < end]
    if kept:
        return kept
    last = max(until[k])
    return [s for s, end in zip(sets, until[k], strict=True) if end == last]


def _edge_and_rolling_entry(
    th: float,
    j: int,
    facing: bool,
    e_lo: float,
    e_hi: float,
    rolling: list[Intervals],
    z_ap: float,
) -> SetAndReason:
    """One entry of :func:`_edge_and_rolling`: the usable part of e_j (``facing`` the
    right jaw, heights ``e_lo`` to ``e_hi``) in every rolling set, or why it is empty."""
    deg = math.degrees(th)
    if not facing:
        words = f" stops facing the right jaw at θ = {deg:.2f}°"
        return Intervals(), Reason.of_edge(Phase.TOPPLING, "stops-facing", j, words, theta=th)
    if not e_hi >= max(e_lo, 0.0):
        words = f" has no height ε from its vertices at θ = {deg:.2f}°"
        return Intervals(), Reason.of_edge(Phase.TOPPLING, "off-edge", j, words, theta=th)
    f = Intervals.of((max(float(e_lo), 0.0), float(e_hi)))
    for sets in rolling:
        f = f.intersect(sets)
    if not f.empty:
        return f, None
    why = Reason.of(
        Phase.TOPPLING,
        "no-rolling",
        "rolling is impossible on ",
        Edge(j),
        f" at θ = {deg:.2f}° (z_A′ = {z_ap:.4g}): H is above the edge",
        edges=(j,),
        theta=th,
        heights=(float(z_ap), float(z_ap)),
    )
    return f, why


def _wedge_and_pinch(
    backend: MechanicsBackend,
    worst: list[TipPair],
    thetas: NDArray[np.float64],
    zs: NDArray[np.float64],
    which: NDArray[np.intp],
    j_of: NDArray[np.intp],
    stage: list[SetAndReason],
    todo: list[int],
) -> list[SetAndReason]:
    """The second stage of :func:`feasible_sets`: the entries ``todo`` of the first
    ``stage`` less their wedge sets, then less their pinch sets where something is left
    (each decided only on the hull of what is left), with the reasons."""
    wedges: dict[int, Intervals] = {}
    pinches: dict[int, Intervals] = {}
    if todo:  # decided only where rolling is possible: the hull of each angle's set
        bounds = ([stage[k][0].lo for k in todo], [stage[k][0].hi for k in todo])
        tw = [worst[q] for q in which[todo]]
        wedges = dict(
            zip(todo, backend.wedge_rows(tw, thetas[todo], zs[todo], bounds), strict=True)
        )
        rest = [k for k in todo if not stage[k][0].subtract(wedges[k]).empty]
        if rest:
            left = [stage[k][0].subtract(wedges[k]) for k in rest]
            bounds = ([f.lo for f in left], [f.hi for f in left])
            tp = [worst[q] for q in which[rest]]
            pinches = dict(
                zip(rest, backend.pinch_rows(tp, thetas[rest], zs[rest], bounds), strict=True)
            )
    out: list[SetAndReason] = []
    for k, (f, why) in enumerate(stage):
        if f.empty or k not in wedges:
            out.append((f, why))
            continue
        th, j = float(thetas[k]), int(j_of[k])
        deg = math.degrees(th)
        f = f.subtract(wedges[k])
        if f.empty:
            words = f"the tips wedge the part at every rolling height at θ = {deg:.2f}°"
            out.append((f, Reason.of(Phase.TOPPLING, "wedge", words, edges=(j,), theta=th)))
            continue
        f = f.subtract(pinches.get(k, Intervals()))
        words = f"the part could lift off the table at θ = {deg:.2f}°"
        lift = Reason.of(Phase.TOPPLING, "lift-off", words, edges=(j,), theta=th)
        out.append((f, lift if f.empty else None))
    return out


def refine(
    zoom: Mapping[int, tuple[NDArray[np.float64], Sequence[Intervals], Intervals]],
    z_aps: Sequence[float],
    qs: Sequence[int],
    feasible_many: Callable[
        [NDArray[np.float64], NDArray[np.float64], NDArray[np.intp]], list[SetAndReason]
    ],
    points: int = 12,
    rounds: int = 2,
) -> dict[int, Intervals]:
    """Zoom in on the angles that bind the ends of each height's running set.

    For each end, the sample where it binds (an interior maximum of the lower end, minimum
    of the upper end) is bracketed by its neighbours; ``points`` angles across the bracket
    are evaluated, the bracket shrinks around the best of them, and so on for ``rounds``
    rounds (2° steps become 2°·2/13² ≈ 0.02°).  Every evaluated angle's set is intersected
    into the result.  All heights and both ends advance together, one batched call per
    round; each bracket depends only on its own end's samples.
    """
    running = {n: r for n, (_, _, r) in zoom.items()}
    brackets = []  # (height index, sign, a, b)
    for n, (grid, per_theta, _) in zoom.items():
        if len(grid) <= 2:
            continue
        los = np.array([f.lo for f in per_theta])
        his = np.array([f.hi for f in per_theta])
        for values, sign in ((los, 1.0), (his, -1.0)):
            k = int(np.argmax(sign * values))
            if 0 < k < len(grid) - 1:
                brackets.append((n, sign, float(grid[k - 1]), float(grid[k + 1])))
    for _ in range(rounds):
        brackets = [br for br in brackets if not running[br[0]].empty]
        if not brackets:
            break
        ts = [np.linspace(a, b, points + 2)[1:-1] for _, _, a, b in brackets]
        zs = [np.full(points, z_aps[n]) for n, _, _, _ in brackets]
        which = np.repeat([qs[n] for n, _, _, _ in brackets], points)
        sets = [f for f, _ in feasible_many(np.concatenate(ts), np.concatenate(zs), which)]
        nxt = []
        for q, (n, sign, _, _) in enumerate(brackets):
            mine = sets[q * points : (q + 1) * points]
            for f in mine:
                running[n] = running[n].intersect(f)
            score = [sign * (f.lo if sign > 0 else f.hi) if not f.empty else math.inf for f in mine]
            best = int(np.argmax(score))
            step = ts[q][1] - ts[q][0]
            nxt.append((n, sign, ts[q][best] - step, ts[q][best] + step))
        brackets = nxt
    return running
