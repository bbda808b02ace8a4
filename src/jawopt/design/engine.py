"""The jaw design engine: tips, candidate segments, profiles, form closure (MODEL.md §5, §7).

For every tip-edge pair with feasible tip heights (:mod:`jawopt.mechanics.feasible`):

1. take the pair's best tip heights (the widest toppling-tip margin);
2. sample the jaws' motion (:func:`jawopt.design.motion.jaw_motion`);
3. fix each jaw's final position: the left jaw is flush on e_i at θ_d (A′ is the lowest
   corner of that module); the right jaw is flush on e_j with A as the top corner of its
   module when A is still on e_j at θ_d, and otherwise carries a *dedicated tip module*
   whose corner is A and which stands ``clearance`` off the part in the final grasp;
4. list the candidate segments of both jaws and the k heaviest profiles of each jaw that
   contain the tip modules (:mod:`jawopt.design.graph`);
5. pair the profiles best-first by total contact length and keep those whose contacts (the
   two ends of every flush face) are in form closure.

Designs from all pairs are ranked by contact length, then closure margin, then the
toppling-tip tolerance.
"""

from __future__ import annotations

import dataclasses
import functools
import heapq
import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from jawopt.closure import (
    METHODS,
    ClosureResult,
    ClosureStatus,
    form_closure,
    form_closure_wrench,
    lp_not_closed_by,
    wrench_matrix,
)
from jawopt.design.graph import Profile, best_profiles
from jawopt.design.motion import JawMotion, jaw_motion
from jawopt.design.segments import (
    REFINE,
    CandidateSegment,
    JawCandidates,
    vertex_tracks,
)
from jawopt.design.slices import part_right_extent, rotated_vertices
from jawopt.errors import InvalidArgumentError, UnknownMethodError
from jawopt.instance import Instance
from jawopt.mechanics.analysis import ToppleReport, analyse_toppling
from jawopt.mechanics.contacts import edge_at, edges_at
from jawopt.mechanics.feasible import DEFAULT_OPTIONS, FeasibilityOptions, PairFeasibility
from jawopt.mechanics.phases import final_push

__all__ = [
    "Design",
    "DesignOptions",
    "DesignResult",
    "design_jaws",
    "grasp_contacts",
    "tip_choices",
]


def _real(v) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _whole(v) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


@dataclass(frozen=True)
class DesignOptions:
    """Manufacturing limits and search sizes (lengths in the instance's units).

    Attributes
    ----------
    min_module_height : float or None, shortest module (default 1 % of the part's size)
    min_gap : float, least vertical gap between two modules on one jaw
    max_modules : int, most modules per jaw
    clearance : float or None, gap between a dedicated tip module and the part in the final
        grasp (default 2 % of the part's size)
    tip_module_height : float or None, height of a dedicated tip module (default 5 %)
    plate_clearance : float or None, least gap between a bare jaw plate and the part at any
        time (default 2 % of the part's size)
    profiles_per_jaw : int, how many best profiles of each jaw are paired
    tip_margin : float or None, least distance from the toppling tip to the ends of its
        feasible interval that designs are built for (default 1 % of the part's size); see
        :func:`tip_choices`
    tip_grid : int, toppling-tip heights searched per feasible span (:func:`tip_choices`)
        on the two pushing-tip samples with the longest left profiles, for the
        ``grid_pairs`` tip pairs whose designs at the spans' ends and centres are best
    feasibility : FeasibilityOptions, the toppling analysis' sampling
    """

    min_module_height: float | None = None
    min_gap: float = 0.0
    max_modules: int = 6
    clearance: float | None = None
    tip_module_height: float | None = None
    plate_clearance: float | None = None
    profiles_per_jaw: int = 12
    tip_margin: float | None = None
    tip_grid: int = 8
    grid_pairs: int = 3
    feasibility: FeasibilityOptions = DEFAULT_OPTIONS

    def __post_init__(self) -> None:
        for name in (
            "min_module_height",
            "min_gap",
            "clearance",
            "tip_module_height",
            "plate_clearance",
            "tip_margin",
        ):
            v = getattr(self, name)
            if v is None:
                continue
            if not (_real(v) and math.isfinite(v) and v >= 0):
                raise InvalidArgumentError(f"{name}: expected a length >= 0, got {v!r}")
        for name in ("max_modules", "profiles_per_jaw", "tip_grid", "grid_pairs"):
            v = getattr(self, name)
            least = 0 if name == "grid_pairs" else 1
            if not _whole(v) or v < least:
                raise InvalidArgumentError(f"{name}: expected a whole number >= {least}, got {v!r}")


@dataclass(frozen=True)
class Design:
    """One jaw design, in the canonical (counter-clockwise) frame of the instance.

    Attributes
    ----------
    objective : float, total contact length of the flush faces
    closure : ClosureResult of the final grasp
    pair : (int, int), the user's edge numbers of e_i (pushing tip) and e_j (toppling tip)
    z_ap, z_a : float, tip heights; z_a_tolerance : (lo, hi), the feasible z_A span at z_A′
    left, right : tuple of CandidateSegment, the flush modules bottom to top (edges in the
        user's numbering); a dedicated tip module appears with edge −1 and length 0
    tip_module : str, "flush on e_j" or "dedicated"
    x_final : (float, float), jaw tip positions in the pivot frame in the final grasp
    theta_end, theta_f : float, radians
    notes : tuple of str, cautions about this design in words (for example a tip on a vertex)
    contacts : ((m, 2) float, (m, 2) float), the final grasp's contact points and inward
        normals (the two ends of every flush face, canonical frame at θ_d) that ``closure``
        was computed from
    plates : (float, float), x of the left and right jaw plates in each jaw's frame (the
        tip at 0): every module runs from its plate to its face, and the bare plates stay
        ``plate_clearance`` clear of the part over the whole motion and in the final grasp
    tip_setback : float, for a dedicated tip module: how far right of A its face's lower
        corner sits (the face runs from A down to (A_x + setback, A_z − height)), chosen so
        that the module clears the part over the whole motion and in the final grasp
    """

    objective: float
    closure: ClosureResult
    pair: tuple[int, int]
    z_ap: float
    z_a: float
    z_a_tolerance: tuple[float, float]
    left: tuple[CandidateSegment, ...]
    right: tuple[CandidateSegment, ...]
    tip_module: str
    x_final: tuple[float, float]
    theta_end: float
    theta_f: float
    tip_setback: float
    plates: tuple[float, float]
    contacts: tuple[np.ndarray, np.ndarray] = field(repr=False)
    motion: JawMotion = field(repr=False)
    notes: tuple[str, ...] = ()

    @property
    def tolerance(self) -> float:
        """How far A may move along the jaw and stay feasible: its distance to the nearer
        end of its feasible span."""
        return min(self.z_a - self.z_a_tolerance[0], self.z_a_tolerance[1] - self.z_a)


@dataclass(frozen=True)
class DesignResult:
    """Ranked designs, or the diagnosis when there are none.

    Attributes
    ----------
    designs : tuple of Design, best first
    report : ToppleReport, the toppling analysis behind them
    reasons : dict (i, j) -> str, why each pair gave no design
    closure_method : str
    """

    designs: tuple[Design, ...]
    report: ToppleReport
    reasons: dict[tuple[int, int], str]
    closure_method: str

    @property
    def found(self) -> bool:
        return bool(self.designs)

    def diagnosis(self) -> str:
        if self.designs:
            return ""
        return self.report.diagnosis() or "; ".join(
            f"e_{i}/e_{j}: {why}" for (i, j), why in self.reasons.items()
        )


def design_jaws(
    instance: Instance,
    *,
    top: int = 5,
    closure_method: str = "lp",
    options: DesignOptions = DesignOptions(),
) -> DesignResult:
    """Design jaws for an instance: the ``top`` best designs, or a diagnosis."""
    if not isinstance(instance, Instance):
        raise InvalidArgumentError(
            f"instance: expected a jawopt Instance, got {type(instance).__name__}; load one "
            "with jawopt.load_instance(path) or build it with jawopt.Instance(...)"
        )
    if not _whole(top) or top < 1:
        raise InvalidArgumentError(f"top: expected a whole number of designs >= 1, got {top!r}")
    if not isinstance(closure_method, str) or closure_method not in METHODS:
        raise UnknownMethodError(
            f"closure_method: expected one of {sorted(METHODS)}, got {closure_method!r}"
        )
    if not isinstance(options, DesignOptions):
        raise InvalidArgumentError(
            f"options: expected a DesignOptions, got {type(options).__name__}"
        )
    report = analyse_toppling(instance, options.feasibility)
    designs: list[Design] = []
    reasons: dict[tuple[int, int], str] = {}
    # first every feasible pair at its spans' ends and centres, then the full toppling-tip
    # grid for the pairs with the best designs so far (the search budget: see DesignOptions)
    first: dict[int, list[Design]] = {}
    caches: dict[int, dict] = {}
    memo = _Memo(report.part, report.theta_d, instance.friction, closure_method)
    for n, pair in enumerate(report.pairs):
        key = (report.label(pair.i), report.label(pair.j))
        if not pair.feasible:
            reasons[key] = report.relabel(pair.reason)
            continue
        caches[n] = {}  # the left jaw per z_A′ sample, shared by both passes
        found, why = _pair_designs(
            instance, report, pair, top, memo, options, grid=1, cache=caches[n]
        )
        first[n] = found
        if not found:
            reasons[key] = report.relabel(why)
    ranked = sorted(first, key=lambda n: -max((d.objective for d in first[n]), default=-1.0))
    for n in ranked[: options.grid_pairs]:
        if options.tip_grid > 1:
            found, _ = _pair_designs(instance, report, report.pairs[n], top, memo, options)
            first[n] += found
    designs = [d for found in first.values() for d in found]
    margin = options.tip_margin if options.tip_margin is not None else 0.01 * report.part.scale
    designs = sorted(
        _dedupe(designs),
        key=lambda d: (
            d.tolerance < margin * (1 - 1e-9),  # designs within the tip margin first
            -round(d.objective, 9),
            -d.closure.margin,
            -d.tolerance,
        ),
    )[:top]
    designs = [memo.finished(d) for d in designs]  # their plates, for the returned ones
    designs = [
        d
        if d.tolerance >= margin * (1 - 1e-9)
        else dataclasses.replace(
            d,
            notes=(
                *d.notes,
                f"marginal: the toppling tip's tolerance ({d.tolerance:.3g}) is below the tip "
                f"margin ({margin:.3g}); no feasible span of this pair is twice as wide",
            ),
        )
        for d in designs
    ]
    return DesignResult(tuple(designs), report, reasons, closure_method)


def _dedupe(designs: list[Design]) -> list[Design]:
    """One design per distinct arrangement (tips and modules); the most tolerant kept."""
    best: dict[tuple, Design] = {}
    for d in designs:
        key = (
            d.pair,
            round(d.z_ap, 9),
            round(d.z_a, 9),
            tuple((s.edge, round(s.z_lo, 9), round(s.z_hi, 9)) for s in d.left + d.right),
        )
        if key not in best or d.tolerance > best[key].tolerance:
            best[key] = d
    return list(best.values())


def _label(report: ToppleReport, s: CandidateSegment) -> CandidateSegment:
    if s.edge < 0:
        return s
    return CandidateSegment(s.jaw, report.label(s.edge), s.z_lo, s.z_hi, s.length)


def tip_choices(pair: PairFeasibility, margin: float, grid: int = 8):
    """The tip heights a pair's designs are built from.

    A may sit anywhere at least ``margin`` inside a feasible z_A span; the contact length
    is not monotone in z_A (the right jaw's path over the motion moves with it), so every
    feasible z_A′ sample's spans at least 2·margin wide are searched on ``grid`` heights
    from lo + margin to hi − margin, plus the centre.  When no span is that wide, only the
    widest span's centre is tried (its designs rank after those within the margin).

    Returns a list of (sample, z_A, span).
    """
    spans = [(s, span) for s in pair.samples for span in s.z_a]
    if not spans:
        return []
    wide = [(s, sp) for s, sp in spans if sp[1] - sp[0] >= 2 * margin]
    if not wide:
        s, sp = max(spans, key=lambda t: (round(t[1][1] - t[1][0], 12), -t[0].z_ap))
        return [(s, 0.5 * (sp[0] + sp[1]), sp)]
    out, seen = [], set()
    for s, (lo, hi) in wide:
        zs = [*np.linspace(lo + margin, hi - margin, max(grid, 1)), 0.5 * (lo + hi)]
        for z in zs:
            key = (s.z_ap, round(float(z), 12))
            if key not in seen:
                seen.add(key)
                out.append((s, float(z), (lo, hi)))
    return out


def _pair_designs(
    instance, report, pair: PairFeasibility, top, memo, options, grid=None, cache=None
):
    """Designs of one tip pair: tip choices are set up (jaw motion, candidate segments,
    the k best profiles of each jaw) and finished (profiles paired, form closure) in order
    of their bound — the sum of their two best profiles — until the next bound cannot
    beat the ``top``-th design found.  A choice is set up only when an upper bound of its
    bound says it may matter (see :func:`_tip_bound`, :func:`_best_samples`); the designs
    and reasons are those of setting every choice up first (tested).  ``cache`` keeps
    the left jaw per z_A′ sample (see :func:`_tip_setup`) across calls for the same pair."""
    scale = report.part.scale
    margin = options.tip_margin if options.tip_margin is not None else 0.01 * scale
    cache = {} if cache is None else cache
    choices = tip_choices(pair, margin, options.tip_grid if grid is None else grid)
    # the left jaw depends on z_A′ alone: rank the samples by their best left profile and
    # search the toppling tip's grid on the two best, the spans' centres elsewhere
    searched = _best_samples(instance, report, pair, choices, options, memo, cache)
    widest = max(choices, key=lambda c: (round(c[2][1] - c[2][0], 12), -c[0].z_ap))
    if grid == 1 and widest[0].z_ap not in cache:  # with its sample's first choice's motion
        first = next(c for c in choices if c[0].z_ap == widest[0].z_ap)
        _set_left(instance, report, pair, *first[:2], options, memo, cache)
    todo = []
    for sample, z_a, span in choices:
        centre = math.isclose(z_a, 0.5 * (span[0] + span[1]))
        if grid == 1:  # the first pass: the centres on the two best samples, and the widest
            if not centre or (sample.z_ap not in searched and (sample, z_a, span) != widest):
                continue
        elif sample.z_ap not in searched or centre:
            continue  # the grid pass: the first pass tried the centres
        todo.append((sample, z_a, span))
    # Tip choices are finished best bound first until the next bound cannot beat the
    # top-th design.  A choice is set up (its right jaw's candidate segments refined
    # between the motion's samples, its profiles found) only when it reaches the front
    # with an upper bound of its own — the left jaw's best passing profile plus every
    # right candidate segment clear at the motion's samples — so the order, the designs
    # and the reasons are those of setting every choice up first.
    heap, prepared = [], {}
    for n, (sample, z_a, _) in enumerate(todo):
        bound, prepared[n] = _tip_bound(instance, report, pair, sample, z_a, options, cache, memo)
        heap.append((-bound, n, None))
    heapq.heapify(heap)
    designs: list[Design] = []
    failed: dict[int, str] = {}
    finish_why = ""
    while heap:
        neg_bound, n, st = heapq.heappop(heap)
        if len(designs) >= top:
            kth = sorted((d.objective for d in designs), reverse=True)[top - 1]
            if -neg_bound < kth * (1 - 1e-9):
                break
        if st is None:
            setup, reason = _tip_setup(
                instance, report, pair, *todo[n], options, memo, cache, prepared.pop(n)
            )
            if setup is None:
                failed[n] = reason
            else:
                heapq.heappush(heap, (-setup.bound, n, setup))
            continue
        found, reason = _tip_finish(st, top, memo)
        designs += found
        finish_why = finish_why or reason
    # with no design every choice was set up: the reason is the first choice's that failed
    # to set up, else the first finished choice's
    why = failed[min(failed)] if failed else finish_why
    return designs, ("" if designs else why)


def _best_samples(instance, report, pair, choices, options, memo, cache) -> set[float]:
    """The two z_A′ samples with the longest best left profile (failures last; ties to the
    first in ``choices``), setting the left jaw up (into ``cache``) only for the samples
    that could be among them: each sample's bound — the total length of its left
    candidate segments clear at the motion's samples — is an upper bound on its best
    profile (the pushing module is a part of one such segment), so the samples are set up
    best bound first until no bound left can beat the second."""
    first: dict[float, tuple] = {}  # z_A′ -> (sample, z_A) of its first choice
    for sample, z_a, _ in choices:
        first.setdefault(sample.z_ap, (sample, z_a))
    order = {z: n for n, z in enumerate(first)}
    prepared = {
        z: _left_bound(instance, report, pair, *first[z], options, memo)
        for z in first
        if z not in cache
    }

    def key(z):
        profiles = cache[z][0]
        return (-(profiles[0].length if profiles is not None else -math.inf), order[z])

    while True:
        known = sorted((z for z in first if z in cache), key=key)
        second = key(known[1]) if len(known) >= 2 else None
        open_ = [
            (-prepared[z][0], order[z], z)
            for z in first
            if z not in cache and (second is None or (-prepared[z][0], order[z]) < second)
        ]
        if not open_:
            return set(known[:2])
        z = min(open_)[2]
        _set_left(instance, report, pair, *first[z], options, memo, cache, prepared[z][1])


def _left_bound(instance, report, pair, sample, z_a: float, options, memo):
    """(An upper bound on the sample's best left profile, (motion, left jaw)): the total
    length of the left candidate segments clear at the motion's samples, with slack for
    rounding and the pushing module's 1e-9 tolerance of height."""
    part, theta_d, scale = report.part, report.theta_d, report.part.scale
    motion = memo.motion(pair, sample, z_a)
    left_jaw = memo.left_jaw(motion, instance.epsilon, _min_height(options, scale))
    return _segments_bound(left_jaw, part, pair.i, theta_d), (motion, left_jaw)


def _segments_bound(jaw: JawCandidates, part, edge: int, theta_d: float) -> float:
    """An upper bound on any profile of ``jaw`` whose required module is part of a
    candidate segment on ``edge``: the total length of the segments clear at the motion's
    samples, with slack for rounding and the required module's 1e-9 tolerance of height
    (1e-9 of the scale, along an edge of slope ``sin``)."""
    sin = abs(edge_at(part, edge, theta_d).direction[1])
    total = math.fsum(s.length for s in jaw.at_samples()) * (1 + 1e-9)
    return total + 1e-6 * part.scale + 2e-9 * part.scale / sin


def _set_left(instance, report, pair, sample, z_a, options, memo, cache, prepared=None):
    """Set the left jaw of a sample up into ``cache`` (see :func:`_left_setup`), with the
    motion of the tip choice (sample, z_A) — or ``prepared``, (motion, left jaw or None),
    as :func:`_left_bound` or a tip choice's frame computed them."""
    if prepared is None:
        motion = memo.motion(pair, sample, z_a)
        left_jaw = None
    else:
        motion, left_jaw = prepared
    cache[sample.z_ap] = _left_setup(
        instance,
        report,
        pair,
        motion,
        float(motion.x_left[-1]),
        sample.z_ap,
        _min_height(options, report.part.scale),
        options,
        memo,
        left_jaw,
    )


@dataclass(frozen=True)
class _TipSetup:
    """One tip choice, set up: everything a design needs but the pairing of profiles."""

    report: ToppleReport
    pair: PairFeasibility
    sample: object
    z_a: float
    span: tuple[float, float]
    motion: JawMotion
    x_final: tuple[float, float]
    tip_kind: str
    tip_z_lo: float
    left_profiles: _PassingProfiles
    right_profiles: list[Profile]
    plate_gap: float
    vertices: np.ndarray  # the part's vertices over the motion's refined angles

    @property
    def bound(self) -> float:
        return self.left_profiles[0].length + self.right_profiles[0].length


def _tip_setup(
    instance,
    report,
    pair: PairFeasibility,
    sample,
    z_a,
    span,
    options,
    memo,
    cache=None,
    prepared=None,
):
    """Set one tip choice up (see :class:`_TipSetup`), or (None, why it fails).

    ``cache`` (a dict, one per pair) keeps what depends on the pushing tip alone — the
    left jaw's profiles and their final push, the part's vertices over the motion's
    angles — for the other toppling-tip heights of the same sample.  ``prepared``: what
    :func:`_tip_bound` computed for this choice (its frame and right jaw), when it did.
    """
    cache = {} if cache is None else cache
    part, theta_d, eps = report.part, report.theta_d, instance.epsilon
    scale = part.scale
    z_ap = sample.z_ap
    tip_h = options.tip_module_height if options.tip_module_height is not None else 0.05 * scale
    plate_gap = options.plate_clearance if options.plate_clearance is not None else 0.02 * scale
    min_h = _min_height(options, scale)
    frame, right_jaw = prepared or (
        _tip_frame(instance, report, pair, sample, z_a, options, memo),
        None,
    )
    if isinstance(frame, str):
        return None, frame
    motion, x_left, x_right, flush_tip = frame
    ej = edge_at(part, pair.j, theta_d)
    if z_ap not in cache:
        _set_left(instance, report, pair, sample, z_a, options, memo, cache, (motion, None))
    left_profiles, why, vertices = cache[z_ap]
    if left_profiles is None:
        return None, why
    if right_jaw is None:
        right_jaw = JawCandidates(part, motion, theta_d, eps, +1, x_right, min_h, vertices)
    rights = right_jaw.refined()
    tip_kind = "flush on e_j"
    t_mod = None
    if flush_tip:
        t_mod = next(
            (s for s in rights if s.edge == pair.j and s.z_lo <= z_a <= s.z_hi + 1e-9 * scale), None
        )
        if t_mod is not None:
            sin_j = abs(ej.direction[1])
            t_mod = CandidateSegment("R", pair.j, t_mod.z_lo, z_a, (z_a - t_mod.z_lo) / sin_j)
    if t_mod is None:
        tip_kind = "dedicated"
        t_mod = CandidateSegment("R", -1, max(z_a - tip_h, 0.0), z_a, 0.0)
    right_profiles = best_profiles(
        rights,
        required=[t_mod],
        min_gap=options.min_gap,
        max_modules=options.max_modules,
        k=options.profiles_per_jaw,
    )
    if not right_profiles:
        return None, "no jaw profile fits the manufacturing limits"
    setup = _TipSetup(
        report,
        pair,
        sample,
        z_a,
        span,
        motion,
        (x_left, x_right),
        tip_kind,
        t_mod.z_lo,
        left_profiles,
        right_profiles,
        plate_gap,
        vertices,
    )
    return setup, ""


def _tip_frame(instance, report, pair: PairFeasibility, sample, z_a: float, options, memo):
    """The jaw motion of one tip choice and both jaws' final positions, (motion, x_left,
    x_right, whether the toppling tip is flush on e_j) — or why the choice fails."""
    part, theta_d = report.part, report.theta_d
    scale = part.scale
    motion = memo.motion(pair, sample, z_a)
    x_left = float(motion.x_left[-1])
    clearance = options.clearance if options.clearance is not None else 0.02 * scale
    lo_j, hi_j = edge_at(part, pair.j, theta_d).heights(instance.epsilon)
    flush_tip = sample.theta_f >= theta_d - 1e-12 and lo_j <= z_a <= hi_j
    if flush_tip:
        return motion, x_left, float(motion.x_right[-1]), True
    x_max = float(part_right_extent(part, [theta_d], [z_a])[0, 0])
    x_right = x_max + clearance if math.isfinite(x_max) else float(motion.x_right[-1]) - scale
    if x_right > motion.x_right[-1] + 1e-12:
        return (
            "the toppling tip ends inside the clearance of the part in the final "
            "grasp (the right jaw would have to back away)"
        )
    return motion, x_left, x_right, False


def _tip_bound(instance, report, pair: PairFeasibility, sample, z_a: float, options, cache, memo):
    """An upper bound on a tip choice's bound (:attr:`_TipSetup.bound`), cheap: the left
    jaw's best passing profile (known: ``cache`` holds the left jaw per z_A′) plus the
    total length of the right jaw's candidate segments clear at the motion's samples;
    and what it computed, (frame, right jaw), for :func:`_tip_setup` to go on from.

    A right profile is a chain of non-overlapping candidate segments (the flush tip's
    module a part of one, a dedicated one of length 0), each inside one clear at the
    samples on the same edge, so its length is at most their total (slack for rounding
    and the 1e-9 tolerance of the tip's height).  +inf when the choice fails before that
    (it is then set up at once, and fails there).
    """
    part, scale = report.part, report.part.scale
    left = cache.get(sample.z_ap)
    frame = _tip_frame(instance, report, pair, sample, z_a, options, memo)
    if left is None or left[0] is None or isinstance(frame, str):
        return math.inf, None
    motion, _, x_right, _ = frame
    right_jaw = JawCandidates(
        part,
        motion,
        report.theta_d,
        instance.epsilon,
        +1,
        x_right,
        _min_height(options, scale),
        left[2],
    )
    right = _segments_bound(right_jaw, part, pair.j, report.theta_d)
    return left[0][0].length + right, (frame, right_jaw)


def _min_height(options, scale: float) -> float:
    return options.min_module_height if options.min_module_height is not None else 0.01 * scale


def _left_setup(instance, report, pair, motion, x_left, z_ap, min_h, options, memo, left_jaw=None):
    """The left jaw's k best profiles that carry the pushing module and pass the final
    push, or (None, why); with the part's vertices over the motion's angles.
    ``left_jaw``: the left :class:`JawCandidates` of this motion, when already built."""
    part, theta_d, scale = report.part, report.theta_d, report.part.scale
    if left_jaw is None:
        left_jaw = memo.left_jaw(motion, instance.epsilon, min_h, x_left)
    vertices = left_jaw.vertices

    def pushing_module(segments):
        return next(
            (s for s in segments if s.edge == pair.i and s.z_lo - 1e-9 * scale <= z_ap <= s.z_hi),
            None,
        )

    # each true segment lies inside one clear at the motion's samples: when none of those
    # carries the pushing module, no true one does (and nothing needs refining)
    a_mod = pushing_module(left_jaw.at_samples())
    if a_mod is not None:
        lefts = left_jaw.refined()
        a_mod = pushing_module(lefts)
    if a_mod is None:
        return None, f"the pushing module cannot be flush on e_{pair.i} at z_A′", vertices
    sin_i = abs(edge_at(part, pair.i, theta_d).direction[1])
    a_mod = CandidateSegment("L", pair.i, z_ap, a_mod.z_hi, (a_mod.z_hi - z_ap) / sin_i)
    profiles = best_profiles(
        lefts,
        required=[a_mod],
        min_gap=options.min_gap,
        max_modules=options.max_modules,
        k=options.profiles_per_jaw,
    )
    if not profiles:
        return None, "no jaw profile fits the manufacturing limits", vertices
    passing = _PassingProfiles(profiles, memo.final_push)
    if not passing.has(0):
        return None, memo.final_push(profiles[0]), vertices
    return passing, "", vertices


class _PassingProfiles:
    """The left jaw's profiles that pass the final push, in their order, each push decided
    only when that far down the list is asked for: the pairing of profiles stops after a
    few, and most of the k best are never paired (on 16 generated 10-gons 112 left
    profiles were paired; deciding every push took 514 pushes, this 296).  Indexing is
    that of the filtered list, so the pairing explores the same pairs in the same order."""

    def __init__(self, profiles: list[Profile], final_push):
        self._profiles, self._final_push = profiles, final_push
        self._passing: list[Profile] = []
        self._next = 0

    def has(self, k: int) -> bool:
        """Whether a k-th passing profile (from 0) exists, deciding pushes up to it."""
        while len(self._passing) <= k and self._next < len(self._profiles):
            lp = self._profiles[self._next]
            self._next += 1
            if not self._final_push(lp):
                self._passing.append(lp)
        return len(self._passing) > k

    def __getitem__(self, k: int) -> Profile:
        if not self.has(k):
            raise IndexError(f"no passing profile {k}")
        return self._passing[k]


_AXES = np.vstack([np.eye(3), -np.eye(3)])  # wrench-space coordinate axes


class _Memo:
    """Answers shared by one design_jaws call: the same left profile recurs for many
    tip heights (each about four times on generated 10-gons), so its final push is
    computed once, keyed by the profile's segments exactly (the answer is that of
    computing again); so are each profile's contacts, which pairs share.  Pairs of
    profiles hardly recur exactly (their segments' ends move by ~1e-12 with the motion),
    so form closure is not memoised."""

    def __init__(self, part, theta_d: float, friction, closure_method: str):
        self.part, self.theta_d, self.friction = part, theta_d, friction
        self.closure_method = closure_method
        self._pushes: dict[tuple, str] = {}
        self._faces: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
        self._columns: dict[tuple, np.ndarray] = {}
        self._vertices: dict[bytes, np.ndarray] = {}
        self._motions: dict[tuple, JawMotion] = {}
        self._deferred: dict[int, tuple[Design, object]] = {}
        # the axes and the last directions the LP refuted with (unit rows)
        self._directions = _AXES

    def defer(self, design: Design, finish) -> None:
        """Keep how to finish ``design`` — ``finish()`` gives its tip setback and plates —
        for when it is among the designs returned (:meth:`finished`): most designs found
        are ranked out (on 16 generated 10-gons ~27 a call for at most 5 returned)."""
        self._deferred[id(design)] = (design, finish)

    def finished(self, design: Design) -> Design:
        """``design`` with its tip setback and plates (see :meth:`defer`; the memo keeps
        each deferred design, so its id stays its own)."""
        _, finish = self._deferred[id(design)]
        tip_setback, plates = finish()
        return dataclasses.replace(design, tip_setback=tip_setback, plates=plates)

    def motion(self, pair: PairFeasibility, sample, z_a: float) -> JawMotion:
        """:func:`jaw_motion` of a tip choice (a z_A′ sample's left jaw and its first tip
        choice ask for the same one; 708 asks on 16 generated 10-gons, 475 distinct)."""
        key = (pair.i, pair.j, sample.z_ap, z_a, sample.theta_end)
        if key not in self._motions:
            self._motions[key] = jaw_motion(
                self.part, pair.i, pair.j, sample.z_ap, z_a, sample.theta_end, self.theta_d
            )
        return self._motions[key]

    def vertices(self, motion: JawMotion) -> np.ndarray | None:
        """The part's vertices over the refined angles of a motion with these angles
        (:func:`vertex_tracks`; they depend on the angles alone), when known: the left
        jaws of a pair's z_A′ samples and tip choices mostly share their angles (on 16
        generated 10-gons 199 jaws had 35 distinct grids)."""
        return self._vertices.get(motion.thetas.tobytes())

    def left_jaw(self, motion: JawMotion, epsilon: float, min_h: float, x_left=None):
        """The left :class:`JawCandidates` of a motion (its final position ``x_left``, by
        default the motion's last), on the vertex tracks kept for its angles."""
        x_left = float(motion.x_left[-1]) if x_left is None else x_left
        jaw = JawCandidates(
            self.part, motion, self.theta_d, epsilon, -1, x_left, min_h, self.vertices(motion)
        )
        self._vertices.setdefault(motion.thetas.tobytes(), jaw.vertices)
        return jaw

    def faces(self, profile: Profile) -> tuple[np.ndarray, np.ndarray]:
        """The contacts of one jaw's flush faces (:func:`grasp_contacts` of that jaw alone):
        a profile is paired with many of the other jaw's."""
        key = profile.segments
        if key not in self._faces:
            self._faces[key] = grasp_contacts(self.part, self.theta_d, profile, Profile((), 0.0))
        return self._faces[key]

    def closure(self, left: Profile, right: Profile) -> ClosureResult:
        """Form closure of a pair of profiles: :func:`_closure` of their contacts, from each
        jaw's wrench columns (a contact's column depends on that contact alone).

        With the LP backend a pair that is not closed is refuted without an LP when a
        coordinate axis or one of the last directions the LP returned separates its
        wrenches from the origin with room (:func:`lp_not_closed_by`: the LP's verdict and
        reason; on 16 generated 10-gons 129 of 130 refusals per design)."""
        wl, wr = self._wrenches(left), self._wrenches(right)
        if wl.shape[1] + wr.shape[1] == 0:
            return _closure(self.part, self.contacts(left, right), self.closure_method)
        w = np.hstack([wl, wr])
        if self.closure_method == "lp":
            refuted = lp_not_closed_by(w, self._directions)
            if refuted is not None:
                return refuted
        result = form_closure_wrench(w, method=self.closure_method)
        if result.status is ClosureStatus.NOT_CLOSED and result.direction is not None:
            last = self._directions[len(_AXES) :][-7:]
            self._directions = np.vstack([_AXES, last, np.asarray(result.direction)])
        return result

    def _wrenches(self, profile: Profile) -> np.ndarray:
        key = profile.segments
        if key not in self._columns:
            points, normals = self.faces(profile)
            self._columns[key] = (
                wrench_matrix(points, normals, center=(0.0, 0.0), length=self.part.scale)
                if len(points)
                else np.zeros((3, 0))
            )
        return self._columns[key]

    def contacts(self, left: Profile, right: Profile) -> tuple[np.ndarray, np.ndarray]:
        """:func:`grasp_contacts` of a pair of profiles, from each jaw's faces."""
        (pl, nl), (pr, nr) = self.faces(left), self.faces(right)
        return np.concatenate([pl, pr]), np.concatenate([nl, nr])

    def final_push(self, left: Profile) -> str:
        """Why the left jaw's flush faces cannot make the final push ("" when they can)."""
        key = left.segments
        if key not in self._pushes:
            fr = self.friction
            self._pushes[key] = final_push(
                self.part,
                self.theta_d,
                *self.faces(left),
                mu_s_max=fr.mu_s_max,
                mu_t_min=fr.mu_t_min,
                mu_t_max=fr.mu_t_max,
            )
        return self._pushes[key]


def _tip_finish(st: _TipSetup, top: int, memo: _Memo):
    """Pair one tip choice's profiles best-first; keep those in form closure."""
    report, pair, sample, z_a, span, motion = (
        st.report,
        st.pair,
        st.sample,
        st.z_a,
        st.span,
        st.motion,
    )
    part, theta_d = report.part, report.theta_d
    z_ap, (x_left, x_right) = sample.z_ap, st.x_final
    tip_kind, plate_gap = st.tip_kind, st.plate_gap
    notes: tuple[str, ...] = ()
    if z_ap <= 1e-9 * part.scale:
        notes = (
            "the pushing tip sits on the pivot vertex (z_A′ = 0, allowed by ε = 0): the "
            "rigid-body simulation finds such vertex-on-vertex pushes fragile; a clearance "
            "ε > 0 keeps the tip on the edge",
        )
    # What the returned designs need to finish (see _Memo.defer): the part's vertices at
    # the motion's samples (a small copy: the tip set-up is not kept alive for it), and
    # the dedicated tip's setback, computed once, on tracks computed again — not the
    # memo's: the memo keeps these closures, and a closure that refers to the memo makes
    # a cycle that outlives the call (18 MiB more peak RSS over 60 10-gons, measured).
    tip_z_lo, plate_vertices, setback = st.tip_z_lo, [], []

    def tip_setback() -> float:
        if not setback:
            setback.append(
                _tip_setback(part, motion, x_right, theta_d, tip_z_lo, z_a)
                if tip_kind == "dedicated"
                else 0.0
            )
        return setback[0]

    def finish(lp, rp) -> tuple[float, tuple[float, float]]:
        plates = _plates(
            part,
            motion,
            (x_left, x_right),
            theta_d,
            lp,
            rp,
            tip_setback(),
            plate_gap,
            vertices=plate_vertices[0],
        )
        return tip_setback(), plates

    left_profiles, right_profiles = st.left_profiles, st.right_profiles
    out = []
    tried = 0
    heap = [(-(left_profiles[0].length + right_profiles[0].length), 0, 0)]
    seen = {(0, 0)}
    last_closure = None
    while heap and len(out) < top and tried < 400:
        _, a, b = heapq.heappop(heap)
        tried += 1
        lp, rp = left_profiles[a], right_profiles[b]
        closure = memo.closure(lp, rp)
        last_closure = closure
        if closure.is_closed:
            if not plate_vertices:
                plate_vertices.append(st.vertices[::REFINE].copy())
            contacts = memo.contacts(lp, rp)
            out.append(
                Design(
                    objective=lp.length + rp.length,
                    closure=closure,
                    pair=(report.label(pair.i), report.label(pair.j)),
                    z_ap=z_ap,
                    z_a=z_a,
                    z_a_tolerance=span,
                    left=tuple(_label(report, s) for s in lp.segments),
                    right=tuple(_label(report, s) for s in rp.segments),
                    tip_module=tip_kind,
                    x_final=(x_left, x_right),
                    theta_end=sample.theta_end,
                    theta_f=sample.theta_f,
                    tip_setback=math.nan,  # both filled in by memo.finished (see there)
                    contacts=contacts,
                    plates=(math.nan, math.nan),
                    motion=motion,
                    notes=notes,
                )
            )
            memo.defer(out[-1], functools.partial(finish, lp, rp))
        for na, nb in ((a + 1, b), (a, b + 1)):
            if left_profiles.has(na) and nb < len(right_profiles) and (na, nb) not in seen:
                seen.add((na, nb))
                heapq.heappush(
                    heap, (-(left_profiles[na].length + right_profiles[nb].length), na, nb)
                )
    if not out:
        why = last_closure.reason if last_closure is not None else "no profile pair"
        return [], f"no module arrangement is in form closure ({why})"
    return out, ""


def _tip_setback(
    part,
    motion: JawMotion,
    x_final: float,
    theta_d: float,
    z_lo: float,
    z_a: float,
    vertices=None,
) -> float:
    """The least setback s >= 0 of a dedicated tip module's lower face corner that keeps the
    module (face from A down to (s, z_lo) in the jaw frame) outside the part over the motion
    and in the final grasp.

    The requirement x <= X(θ) + s (z_A − z)/(z_A − z_lo) is checked for the part's slices on
    a height grid at every sampled angle and for every vertex followed on a 16× finer grid
    of angles (a vertex can poke into the module between samples); ``vertices`` may pass
    the part's vertices on that grid (see :func:`vertex_tracks`).
    """
    if z_a - z_lo <= 0:
        return 0.0
    h = z_a - z_lo
    zs = np.linspace(z_lo, z_a, 41)[:-1]
    thetas = np.concatenate([motion.thetas, [theta_d]])
    jaw = np.concatenate([motion.x_right, [x_final]])
    _, jaw_fine, verts = vertex_tracks(part, motion, +1, vertices=vertices)
    final = rotated_vertices(part, [theta_d])
    # vertex_tracks' grid holds the motion's own angles every REFINE-th
    at_samples = np.concatenate([verts[::REFINE], final])
    x_max = part_right_extent(part, thetas, zs, vertices=at_samples)  # (T, Z)
    need = [((x_max - jaw[:, None]) * h / (z_a - zs)[None, :]).ravel()]
    for vv, jj in ((verts, jaw_fine[:, None]), (final, np.array([[x_final]]))):
        z = vv[..., 1]
        mask = (z >= z_lo) & (z < z_a)
        need.append(
            np.where(mask, (vv[..., 0] - jj) * h / np.where(mask, z_a - z, 1.0), -np.inf).ravel()
        )
    need = np.concatenate(need)
    need = need[np.isfinite(need)]
    return float(max(0.0, need.max() if need.size else 0.0) * (1 + 1e-6) + 1e-9 * part.scale)


def _plates(
    part,
    motion: JawMotion,
    x_final,
    theta_d,
    left: Profile,
    right: Profile,
    tip_setback: float,
    gap: float,
    vertices=None,
) -> tuple[float, float]:
    """Plate positions (jaw frames): behind every module face and ``gap`` clear of the part.

    A bare plate is a vertical line at X(θ) + plate; it must stay clear of the part's
    extreme vertex at every sampled angle and in the final grasp.  ``vertices`` may pass
    the part's vertices at the motion's angles.
    """
    verts = rotated_vertices(part, motion.thetas) if vertices is None else vertices
    final = rotated_vertices(part, [theta_d])[0]
    left_room = min(
        float(np.min(verts[..., 0].min(axis=1) - motion.x_left)),
        float(final[:, 0].min() - x_final[0]),
    )
    right_room = max(
        float(np.max(verts[..., 0].max(axis=1) - motion.x_right)),
        float(final[:, 0].max() - x_final[1]),
    )
    faces_l = [
        edges_at(part, theta_d)[s.edge].point_at_height(z)[0] - x_final[0]
        for s in left.segments
        if s.edge >= 0
        for z in (s.z_lo, s.z_hi)
    ]
    faces_r = [
        edges_at(part, theta_d)[s.edge].point_at_height(z)[0] - x_final[1]
        for s in right.segments
        if s.edge >= 0
        for z in (s.z_lo, s.z_hi)
    ]
    faces_r += [0.0, tip_setback]  # the toppling tip and its module's set-back corner
    plate_l = min([left_room - gap, *faces_l, 0.0])
    plate_r = max([right_room + gap, *faces_r])
    return (plate_l, plate_r)


def grasp_contacts(part, theta_d, left: Profile, right: Profile) -> tuple[np.ndarray, np.ndarray]:
    """The final grasp's contacts: both ends of every flush face, with the edge's inward
    normal (canonical edges, part at θ_d).  A dedicated tip module is no contact."""
    points, normals = [], []
    for s in (*left.segments, *right.segments):
        if s.edge < 0 or s.length <= 0:
            continue
        ends = s.endpoints(part, theta_d)
        n = edges_at(part, theta_d)[s.edge].normal
        points += [ends[0], ends[1]]
        normals += [n, n]
    return np.array(points).reshape(-1, 2), np.array(normals).reshape(-1, 2)


def _closure(part, contacts, method: str) -> ClosureResult:
    points, normals = contacts
    if len(points) == 0:
        points, normals = np.zeros((1, 2)), np.array([[1.0, 0.0]])
    return form_closure(points, normals, method=method, center=(0.0, 0.0), length=part.scale)
