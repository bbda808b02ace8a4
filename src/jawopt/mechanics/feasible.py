"""Feasible tip heights of a tip-edge pair over the whole motion (MODEL.md §4.2–4.4).

For the pushing tip A′ on left edge e_i and the toppling tip A on right edge e_j, and a
desired rotation θ_d, find the heights (z_A′, z_A) at which closing the gripper pushes the
part, topples it about P to θ_end = min(θ_f, θ_d), lets it fall on to θ_d, for every
friction value in the ranges.

The conditions, in order (the first that fails is the diagnosis):

1. e_i faces the left jaw at 0 and at θ_d, e_j faces the right jaw at 0;
2. A′ stays on e_i, at least ε from its vertices, for θ in [0, θ_d] (a fixed height on the
   jaw: the intersection of the edge's height ranges);
3. pushing at θ = 0 is safe (sliding, no premature rolling, no jamming) for every sampled
   jaw friction at μ_s,max;
4. for each sampled z_A′: the fall from θ_f to θ_d does not stop early (no rest on
   {P, A′} in (θ_f, θ_d) at any friction corner);
5. for each θ in the sampled [0, θ_end) (up to θ_f − 1e-6 rad, where N_A reaches 0, or to
   θ_d itself when θ_d < θ_f): z_A on e_j with ε clearance, in the rolling set
   for every sampled μ_t (at μ_s,max), outside the wedge set and outside the pinch set (at
   μ_s,max, μ_t,max).

Friction (MODEL.md §4.3): H is non-decreasing in μ_s (so μ_s,max), but not monotone in
μ_t, so the rolling set is intersected over ``mu_t_samples`` values spread over
[μ_t,min, μ_t,max]; the wedge and pinch sets only grow with the cones, so their worst case
is (μ_s,max, μ_t,max); premature rolling is worst at μ_t,min and jamming at μ_t,max, both
covered by the samples; θ_f is taken at the friction corner that maximises it and the next
rest window at the corner that minimises it.

Sampling (MODEL.md §4.4): θ on a grid of ``theta_step`` plus 0, θ_t and θ_end, with a
batched zoom (two rounds of 12 angles) around the angle that binds each end of the
feasible set; z_A′ on ``z_ap_samples`` heights spread over its candidate range.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from jawopt.errors import InvalidArgumentError
from jawopt.mechanics._checks import edge_index, finite, friction, height, non_negative
from jawopt.mechanics.backends import BACKENDS
from jawopt.mechanics.contacts import edge_at, theta_t
from jawopt.mechanics.functions import TipPair
from jawopt.mechanics.height_sets import edge_states, feasible_sets, refine, tip_setups
from jawopt.mechanics.intervals import Intervals
from jawopt.mechanics.memo import AnalysisMemo
from jawopt.mechanics.phases import rest_windows_many
from jawopt.mechanics.reasons import Edge, Phase, Reason
from jawopt.part import Part

__all__ = [
    "DEFAULT_OPTIONS",
    "FeasibilityOptions",
    "HeightSample",
    "PairFeasibility",
    "check_problem",
    "check_tips",
    "feasible_sets_at",
    "feasible_tip_heights",
    "feasible_tip_heights_many",
    "mu_t_values",
    "tip_heights_at",
]


@dataclass(frozen=True)
class FeasibilityOptions:
    """Sampling choices (documented in docs/mechanics.md).

    Attributes
    ----------
    theta_step : float, radians (default 2°)
    mu_t_step : float, spacing of the fixed grid of jaw-friction values (multiples of the
        step inside [μ_t,min, μ_t,max], plus both ends) at which the rolling set is
        intersected; a fixed grid makes widening the range add samples, never move them
    z_ap_samples : int, pushing-tip heights tried (spaced geometrically up from the bottom)
    rest_step : float, radians, scan step for the rest windows (default 0.25°)
    refine : bool, batched zoom on the angles that bind the ends of the feasible set
    backend : "closed-form" (default) or "lp"
        How each height set is computed: the closed forms of
        :mod:`jawopt.mechanics.functions` or the contact-mode LPs
        (:mod:`jawopt.mechanics.lp_sets`, the slow reference).
    """

    theta_step: float = math.radians(2.0)
    mu_t_step: float = 0.1
    z_ap_samples: int = 6
    rest_step: float = math.radians(0.25)
    refine: bool = True
    backend: str = "closed-form"

    def __post_init__(self) -> None:
        if self.backend not in BACKENDS:
            raise ValueError(f"backend: expected one of {sorted(BACKENDS)}, got {self.backend!r}")
        if not (0 < self.theta_step <= math.radians(15)):
            raise ValueError(f"theta_step: expected (0, 15°] in radians, got {self.theta_step}")
        if not self.mu_t_step > 0 or self.z_ap_samples < 1:
            raise ValueError(
                f"mu_t_step must be > 0 and z_ap_samples >= 1, got {self.mu_t_step}, "
                f"{self.z_ap_samples}"
            )


DEFAULT_OPTIONS = FeasibilityOptions()
_THETA_F_GAP = 1e-6  # radians


@dataclass(frozen=True)
class HeightSample:
    """Feasible toppling-tip heights for one pushing-tip height.

    Attributes
    ----------
    z_ap : float
    z_a : Intervals, feasible heights of A
    theta_f : float, end of the driven phase (max over the friction corners)
    theta_end : float, min(θ_f, θ_d)
    reason : Reason or None, why ``z_a`` is empty (None when it is not)
    """

    z_ap: float
    z_a: Intervals
    theta_f: float
    theta_end: float
    reason: Reason | None = None


@dataclass(frozen=True)
class PairFeasibility:
    """The feasible tip heights of one tip-edge pair (e_i, e_j).

    Attributes
    ----------
    i, j : int, canonical edge indices of the placed part
    z_ap_candidates : Intervals, z_A′ heights that pass conditions 1–3
    samples : tuple of HeightSample
    reason : Reason or None, the first condition that fails for every height (None when
        feasible)
    exclusions : tuple of Reason, what removed each excluded height range
    """

    i: int
    j: int
    z_ap_candidates: Intervals
    samples: tuple[HeightSample, ...] = ()
    reason: Reason | None = None
    exclusions: tuple[Reason, ...] = field(default=())

    @property
    def feasible(self) -> bool:
        return any(not s.z_a.empty for s in self.samples)

    @property
    def feasible_z_ap(self) -> Intervals:
        """The sampled z_A′ values with a non-empty z_A set (as degenerate intervals)."""
        return Intervals.from_spans((s.z_ap, s.z_ap) for s in self.samples if not s.z_a.empty)

    def best(self) -> tuple[float, float, float] | None:
        """(z_A′, z_A, tolerance): the sample and height with the widest z_A margin.

        The tolerance is the half-width of the widest feasible z_A span (its centre is the
        chosen z_A); ties go to the lower z_A′ (a longer pushing module).
        """
        best = None
        for s in self.samples:
            span = s.z_a.widest()
            if span is None:
                continue
            tolerance = 0.5 * (span[1] - span[0])
            key = (round(tolerance, 12), -s.z_ap)
            if best is None or key > best[0]:
                best = (key, (s.z_ap, 0.5 * (span[0] + span[1]), tolerance))
        return None if best is None else best[1]


def _facing(part: Part, k: int, theta: float, side: int) -> bool:
    n = edge_at(part, k, theta).normal
    return bool(side * n[0] > 1e-9)


def _edge_height_range(part: Part, k: int, thetas: np.ndarray, epsilon: float) -> Intervals:
    """Heights (above the table) that stay on edge k, ε from its vertices, at every θ."""
    _, lo, hi = edge_states(part, k, thetas, epsilon)
    lo, hi = max(float(lo.max()), 0.0), float(hi.min())
    return Intervals.of((lo, hi)) if hi >= lo else Intervals()


def check_problem(part, i, j, theta_d, epsilon, mu_s_max, mu_t_min, mu_t_max) -> None:
    """Raise :class:`~jawopt.errors.InvalidArgumentError` unless the arguments describe a
    toppling problem: :func:`check_tips` and a finite 0 < θ_d < π."""
    check_tips(part, i, j, epsilon, mu_s_max, mu_t_min, mu_t_max)
    theta_d = finite(theta_d, "theta_d", "a finite angle in radians")
    if not 0 < theta_d < math.pi:
        raise InvalidArgumentError(
            f"theta_d: expected a counter-clockwise rotation in radians, 0 < θ_d < π; got "
            f"{theta_d!r} (a clockwise rotation is solved on the mirrored part: use "
            "Instance.canonical)"
        )


def check_tips(part, i, j, epsilon, mu_s_max, mu_t_min, mu_t_max) -> None:
    """Raise :class:`~jawopt.errors.InvalidArgumentError` unless the arguments describe a
    tip pair: a placed Part, two different edge indices, non-negative finite ε and
    friction with μ_t,min <= μ_t,max (for the callers without a rotation)."""
    if not isinstance(part, Part):
        raise InvalidArgumentError(
            f"part: expected a jawopt Part (placed), got {type(part).__name__}; "
            "take Instance.canonical"
        )
    hint = "Tip edges come from left_chain / right_chain of the placed part."
    if edge_index(i, part.n, "i", hint) == edge_index(j, part.n, "j", hint):
        raise InvalidArgumentError(f"i, j: the two tips need different edges, got e_{i} for both")
    non_negative(epsilon, "epsilon")
    friction(mu_s_max, "mu_s_max")
    if friction(mu_t_min, "mu_t_min") > friction(mu_t_max, "mu_t_max"):
        raise InvalidArgumentError(
            f"mu_t_min, mu_t_max: expected mu_t_min <= mu_t_max, got {mu_t_min!r} > "
            f"{mu_t_max!r}; swap them"
        )


def mu_t_values(mu_t_min: float, mu_t_max: float, step: float) -> list[float]:
    """The jaw-friction samples: both ends and the multiples of ``step`` between them."""
    inner = np.arange(math.floor(mu_t_min / step) + 1, math.ceil(mu_t_max / step)) * step
    inner = inner[(inner > mu_t_min + 1e-12) & (inner < mu_t_max - 1e-12)]
    return sorted({float(mu_t_min), float(mu_t_max), *map(float, inner)})


def feasible_tip_heights(
    part: Part,
    i: int,
    j: int,
    theta_d: float,
    *,
    epsilon: float = 0.0,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    options: FeasibilityOptions = DEFAULT_OPTIONS,
    memo: AnalysisMemo | None = None,
) -> PairFeasibility:
    """Feasible (z_A′, z_A) for A′ on e_i and A on e_j (placed part, counter-clockwise θ_d).

    See the module docstring for the conditions and the sampling; ``memo`` keeps answers
    for later calls on the same part (:class:`~jawopt.mechanics.memo.AnalysisMemo`).
    """
    return feasible_tip_heights_many(
        part,
        [(i, j)],
        theta_d,
        epsilon=epsilon,
        mu_s_max=mu_s_max,
        mu_t_min=mu_t_min,
        mu_t_max=mu_t_max,
        options=options,
        memo=memo,
    )[0]


def feasible_tip_heights_many(
    part: Part,
    tips,
    theta_d: float,
    *,
    epsilon: float = 0.0,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    options: FeasibilityOptions = DEFAULT_OPTIONS,
    memo: AnalysisMemo | None = None,
) -> list[PairFeasibility]:
    """:func:`feasible_tip_heights` of several tip-edge pairs ``tips`` = [(i, j), ...] of
    one part, in lockstep: each stage of the height sampling (θ = 0, each block of the
    grid's angles, each zoom round) is one batched evaluation over every pair's heights
    still alive.  Each pair's answer
    is the one a call for it alone gives.  ``memo``: as for :func:`feasible_tip_heights`
    (a fresh one when None)."""
    memo = AnalysisMemo() if memo is None else memo
    tips = list(tips)
    for tip in tips:
        if not isinstance(tip, tuple | list) or len(tip) != 2:
            raise InvalidArgumentError(
                f"tips: expected (i, j) pairs of edge indices, got {tip!r:.60}"
            )
        check_problem(part, tip[0], tip[1], theta_d, epsilon, mu_s_max, mu_t_min, mu_t_max)
    tips = [(tip[0], tip[1]) for tip in tips]
    tt = theta_t(part)
    mus = mu_t_values(mu_t_min, mu_t_max, options.mu_t_step)
    out: dict[int, PairFeasibility] = {}
    pending = {}  # pair -> (candidate z_A′ set, exclusions, z_A′ samples)
    for q, (i, j) in enumerate(tips):
        first = _pushing_stage(part, i, j, theta_d, epsilon, mu_s_max, mus, options, memo)
        if isinstance(first, PairFeasibility):
            out[q] = first
        else:
            pending[q] = first
    items = [(q, z) for q, (_, _, zs) in pending.items() for z in zs]
    samples = (
        _height_samples(part, tips, items, theta_d, epsilon, mu_s_max, mus, tt, options, memo)
        if items
        else ()
    )
    pos = 0
    for q, (safe, exclusions, zs) in pending.items():
        mine = samples[pos : pos + len(zs)]
        pos += len(zs)
        reason = None if any(not s.z_a.empty for s in mine) else mine[0].reason
        out[q] = PairFeasibility(*tips[q], safe, mine, reason, exclusions)
    return [out[q] for q in range(len(tips))]


def _pushing_stage(part, i, j, theta_d, epsilon, mu_s_max, mus, options, memo):
    """Conditions 1–3 for one pair: its PairFeasibility when they fail, otherwise (the
    candidate z_A′ set, the exclusions in words, the z_A′ samples)."""
    if not _facing(part, i, 0.0, +1):
        why = Reason.of(
            Phase.SETUP,
            "not-facing",
            Edge(i),
            " does not face the left jaw at θ = 0",
            edges=(i,),
            theta=0.0,
        )
        return PairFeasibility(i, j, Intervals(), reason=why)
    if not _facing(part, i, theta_d, +1):
        why = Reason.of(
            Phase.SETUP,
            "stops-facing",
            Edge(i),
            f" no longer faces the left jaw at θ_d = {math.degrees(theta_d):.2f}° "
            "(θ_d ≥ θ_max of the pushing edge)",
            edges=(i,),
            theta=theta_d,
        )
        return PairFeasibility(i, j, Intervals(), reason=why)
    if not _facing(part, j, 0.0, -1):
        why = Reason.of(
            Phase.SETUP,
            "not-facing",
            Edge(j),
            " does not face the right jaw at θ = 0",
            edges=(j,),
            theta=0.0,
        )
        return PairFeasibility(i, j, Intervals(), reason=why)
    n_theta = max(2, math.ceil(theta_d / (options.theta_step / 4)) + 1)
    on_edge = _edge_height_range(part, i, np.linspace(0.0, theta_d, n_theta), epsilon)
    if on_edge.empty:
        why = Reason.of(
            Phase.SETUP,
            "off-edge",
            "no height of ",
            Edge(i),
            f" stays on the edge (ε = {epsilon:g} from its vertices) "
            f"while the part turns to θ_d = {math.degrees(theta_d):.2f}°",
            edges=(i,),
            theta=theta_d,
        )
        return PairFeasibility(i, j, Intervals(), reason=why)
    safe = on_edge
    exclusions = []
    for mu_t in mus:
        s, fails = _pushing(part, i, j, mu_s_max, mu_t, options.backend, memo)
        for name, where in fails.items():
            cut = safe.intersect(where)
            if not cut.empty:
                exclusions.append(
                    Reason.of(
                        Phase.PUSHING,
                        name,
                        f"pushing: {name} at μ_t = {mu_t:.4g} for z_A′ in {cut}",
                        edges=(i,),
                        theta=0.0,
                        heights=(cut.lo, cut.hi),
                        friction=mu_t,
                    )
                )
        safe = safe.intersect(s)
    if safe.empty:
        words = "; ".join(e.text() for e in exclusions)
        why = Reason.of(
            Phase.PUSHING,
            "pushing-fails",
            "pushing fails at every height of ",
            Edge(i),
            " that stays on the edge: " + words,
            edges=(i,),
            theta=0.0,
            heights=(on_edge.lo, on_edge.hi),
            details=tuple(exclusions),
        )
        return PairFeasibility(i, j, on_edge, reason=why, exclusions=tuple(exclusions))
    return safe, tuple(exclusions), _spread(safe, options.z_ap_samples)


def _pushing(
    part: Part, i: int, j: int, mu_s: float, mu_t: float, backend: str, memo: AnalysisMemo
):
    """The pushing-safe set of e_i and its failures (``pushing_safe_set``), per e_i."""
    key = ("push", backend, *memo.part_key(part), i, float(mu_s), float(mu_t))
    if key not in memo:
        memo.remember(key, BACKENDS[backend].pushing_safe(TipPair(part, i, j, mu_s, mu_t)))
    safe, fails = memo[key]
    return safe, dict(fails)


def _rest_windows(jobs, theta_hi: float, options, rest_fn, memo: AnalysisMemo):
    """``rest_windows_many`` with the answers of earlier jobs (same part, e_i, friction,
    z_A′, limit and step) reused; the others are computed in one batched call per pushing
    edge (jobs asked twice, by pairs sharing e_i, once)."""
    keys = [
        (
            "rest",
            options.backend,
            *memo.part_key(pair.part),
            pair.i,
            pair.mu_s,
            pair.mu_t,
            pair.v_l,
            pair.v_r,
            float(z),
            theta_hi,
            options.rest_step,
        )
        for pair, z in jobs
    ]
    known = {k: memo[k] for k in keys if k in memo}
    todo: dict[int, dict[tuple, tuple]] = {}  # e_i -> {key: job}, in the order first asked
    for k, job in zip(keys, jobs, strict=True):
        if k not in known:
            todo.setdefault(job[0].i, {}).setdefault(k, job)
    for group in todo.values():
        fresh = rest_windows_many(list(group.values()), theta_hi, options.rest_step, rest_fn)
        for k, w in zip(group, fresh, strict=True):
            known[k] = memo.remember(k, w)
    return [known[k] for k in keys]


def _spread(safe: Intervals, count: int) -> list[float]:
    """``count`` pushing-tip heights over the candidate set, denser near its bottom.

    Lower pushing tips give a lower rolling function and a longer pushing module, but the
    lowest height is a degenerate limit (H = J at z_A′ = 0), so the useful heights tend to
    sit just above the bottom: the samples are the bottom and the heights a fraction
    1/2^m of the way up (m = count − 2 … 0), mapped along the set's length.
    """
    total = safe.length
    if count == 1 or total == 0:
        return [safe.lo]
    fractions = [0.0] + [2.0**-m for m in range(count - 2, -1, -1)]
    out = []
    for f in fractions:
        t = f * total
        for a, b in safe:
            if t <= (b - a) + 1e-15:
                out.append(min(a + t, b))
                break
            t -= b - a
    return sorted(set(out))


def tip_heights_at(
    part: Part,
    i: int,
    j: int,
    theta_d: float,
    z_ap: float,
    *,
    epsilon: float = 0.0,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    options: FeasibilityOptions = DEFAULT_OPTIONS,
    memo: AnalysisMemo | None = None,
) -> HeightSample:
    """Feasible toppling-tip heights for one given pushing-tip height (conditions 4–5);
    ``memo`` as for :func:`feasible_tip_heights`."""
    check_problem(part, i, j, theta_d, epsilon, mu_s_max, mu_t_min, mu_t_max)
    z_ap = height(z_ap, part.scale, "z_ap")
    mus = mu_t_values(mu_t_min, mu_t_max, options.mu_t_step)
    return _height_samples(
        part,
        [(i, j)],
        [(0, z_ap)],
        theta_d,
        epsilon,
        mu_s_max,
        mus,
        theta_t(part),
        options,
        AnalysisMemo() if memo is None else memo,
    )[0]


def _height_samples(
    part, tips, items, theta_d, epsilon, mu_s_max, mus, tt, options, memo: AnalysisMemo
) -> tuple[HeightSample, ...]:
    """Conditions 4–5 for several (tip pair, pushing-tip height) ``items`` = [(index into
    ``tips``, z_A′), ...], evaluated in lockstep: every stage (θ = 0, each block of the
    grid's angles, each zoom round) is one batched call over all of them at once; a height
    whose running set is empty is evaluated no further (its answer is decided there)."""
    qs = [int(q) for q, _ in items]
    z_aps = [float(z) for _, z in items]
    corners = sorted({(ms, mt) for ms in (0.0, mu_s_max) for mt in (mus[0], mus[-1])})
    limit = max(theta_d, tt) + math.radians(1)
    rest_fn = BACKENDS[options.backend].rest_possible
    setups = tip_setups(part, tips, mu_s_max, mus)  # built once for every evaluation
    feasible_many = functools.partial(
        feasible_sets, part, tuple(tips), epsilon, mu_s_max, tuple(mus), options, setups=setups
    )

    results: dict[int, HeightSample] = {}
    # cheap first: most pairs fail at θ = 0, before the rest windows are worth scanning
    firsts = feasible_many(np.zeros(len(z_aps)), z_aps, qs)
    plans = {}  # index -> (θ_f, θ_end, grid)
    alive = [n for n in range(len(z_aps)) if not firsts[n][0].empty]
    for n in range(len(z_aps)):
        if n not in alive:
            results[n] = HeightSample(z_aps[n], firsts[n][0], tt, 0.0, firsts[n][1])
    corner_pairs = {
        (q, ms, mt): TipPair(part, *tips[q], ms, mt)
        for q in {qs[n] for n in alive}
        for ms, mt in corners
    }
    jobs = [(corner_pairs[qs[n], ms, mt], z_aps[n]) for n in alive for ms, mt in corners]
    all_windows = _rest_windows(jobs, min(limit, math.pi), options, rest_fn, memo)
    for q, n in enumerate(alive):
        z_ap = z_aps[n]
        windows = all_windows[q * len(corners) : (q + 1) * len(corners)]
        th_f = max(w.theta_f for w in windows)
        th_end = min(th_f, theta_d)
        if theta_d > th_f:
            early = min(w.next_rest for w in windows)
            if early < theta_d:
                results[n] = HeightSample(
                    z_ap,
                    Intervals(),
                    th_f,
                    th_end,
                    Reason.of(
                        Phase.FALL,
                        "fall-stops",
                        f"the fall from θ_f = {math.degrees(th_f):.2f}° stops early: the part "
                        f"can rest on P and A′ at θ = {math.degrees(early):.2f}° < θ_d",
                        edges=tips[qs[n]],
                        theta=early,
                        heights=(z_ap, z_ap),
                    ),
                )
                continue
        # the driven phase is [0, θ_f): at θ_f itself N_A reaches 0 and the mode changes, so
        # the last sample sits just short of it (θ_d itself when θ_d < θ_f)
        top = th_end - _THETA_F_GAP if th_f <= theta_d else th_end
        grid = np.unique(
            np.concatenate(
                [
                    np.linspace(0.0, top, max(2, math.ceil(top / options.theta_step) + 1)),
                    [th for th in (tt,) if 0 < th < top],
                ]
            )
        )
        plans[n] = (th_f, th_end, grid)

    # the grids of every height, in blocks of angles: each block is one batched call over
    # the heights still alive, so a height whose running set empties early is not
    # evaluated past it (θ = 0, always the first sample, is reused)
    zoom = {}  # index -> (grid, per-θ sets, running set)
    state = {n: ([firsts[n][0]], firsts[n][0]) for n in plans}  # per-θ sets, running set
    start = 1
    for size in _GRID_BLOCKS:
        order = [n for n in plans if n in state and start < len(plans[n][2])]
        if not order:
            break
        parts = [plans[n][2][start : start + size] for n in order]
        thetas = np.concatenate(parts)
        zs = np.concatenate([np.full(len(t), z_aps[n]) for n, t in zip(order, parts, strict=True)])
        groups = np.concatenate([np.full(len(t), n) for n, t in zip(order, parts, strict=True)])
        which = np.asarray([qs[n] for n in groups], dtype=np.intp)
        flat = feasible_many(thetas, zs, which, groups)
        pos = 0
        for n, part_thetas in zip(order, parts, strict=True):
            per_theta, running = state[n]
            for th, (f, why) in zip(part_thetas, flat[pos : pos + len(part_thetas)], strict=True):
                per_theta.append(f)
                running = running.intersect(f)
                if running.empty:
                    th_f, th_end, _ = plans[n]
                    results[n] = HeightSample(
                        z_aps[n],
                        running,
                        th_f,
                        th_end,
                        why
                        or Reason.of(
                            Phase.TOPPLING,
                            "no-common-height",
                            "no height of ",
                            Edge(tips[qs[n]][1]),
                            f" works at all angles up to θ = {math.degrees(th):.2f}°",
                            edges=tips[qs[n]],
                            theta=float(th),
                            heights=(z_aps[n], z_aps[n]),
                        ),
                    )
                    del state[n]
                    break
            else:
                state[n] = (per_theta, running)
            pos += len(part_thetas)
        start += size
    for n, (per_theta, running) in state.items():
        zoom[n] = (plans[n][2], per_theta, running)
    refined = (
        refine(zoom, z_aps, qs, feasible_many)
        if options.refine
        else {n: r for n, (_, _, r) in zoom.items()}
    )
    for n, running in refined.items():
        th_f, th_end, _ = plans[n]
        reason = (
            None
            if not running.empty
            else Reason.of(
                Phase.TOPPLING,
                "refined-away",
                "refinement between samples closed the gap",
                edges=tips[qs[n]],
            )
        )
        results[n] = HeightSample(z_aps[n], running, th_f, th_end, reason)
    return tuple(results[n] for n in range(len(z_aps)))


# the grid's angles per batched call, in order (the last block takes the rest)
_GRID_BLOCKS = (4, 8, 10**9)


def feasible_sets_at(
    part: Part,
    i: int,
    j: int,
    thetas,
    z_ap: float,
    *,
    epsilon: float = 0.0,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    options: FeasibilityOptions = DEFAULT_OPTIONS,
) -> list[Intervals]:
    """The feasible toppling-tip heights at each angle for one pushing-tip height — the
    per-angle sets the analysis intersects over the driven phase (condition 5): the usable
    part of e_j, in the rolling set at every sampled jaw friction, outside the wedge and
    pinch sets."""
    check_tips(part, i, j, epsilon, mu_s_max, mu_t_min, mu_t_max)
    z_ap = height(z_ap, part.scale, "z_ap")
    mus = tuple(mu_t_values(mu_t_min, mu_t_max, options.mu_t_step))
    thetas = np.atleast_1d(np.asarray(thetas, dtype=float))
    sets = feasible_sets(
        part,
        ((i, j),),
        epsilon,
        mu_s_max,
        mus,
        options,
        thetas,
        np.full(len(thetas), z_ap),
        np.zeros(len(thetas), dtype=np.intp),
    )
    return [f for f, _ in sets]
