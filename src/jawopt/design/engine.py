"""The jaw design engine's front end: :func:`design_jaws`, :class:`Design`, :class:`DesignResult`.

For every tip-edge pair with feasible tip heights (:mod:`jawopt.mechanics.feasible`):

1. take the pair's tip choices (:func:`jawopt.design.search.tip_choices`);
2. sample the jaws' motion (:func:`jawopt.design.motion.jaw_motion`);
3. fix each jaw's final position: the left jaw is flush on e_i at θ_d (A′ is the lowest
   corner of that module); the right jaw is flush on e_j with A as the top corner of its
   module when A is still on e_j at θ_d, and otherwise carries a *dedicated tip module*
   (:class:`jawopt.design.segments.TipModule`) whose corner is A and which stands
   ``clearance`` off the part in the final grasp;
4. list the candidate segments of both jaws and the k heaviest profiles of each jaw that
   contain the tip modules (:mod:`jawopt.design.graph`);
5. pair the profiles best-first by total contact length and keep those whose contacts (the
   two ends of every flush face) are in form closure (:mod:`jawopt.design.grasp`).

Steps 1–4 and the order in which tip choices are tried are :mod:`jawopt.design.search`.
Designs from all pairs are ranked: certified for the instance's friction ranges first,
then within the tip margin, then by contact length — ranking designs within 3 % of the
best length left by their margins (tolerance and closure margin) — then closure margin,
then the toppling-tip tolerance (docs/model.md §7). Each returned design is finished with
its certified table range (the lean and the landing, docs/model.md §3.3) and pushing margin.
"""

from __future__ import annotations

import collections
import dataclasses
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from jawopt.closure import METHODS, ClosureResult
from jawopt.design.grasp import Candidate, may_lean
from jawopt.design.motion import JawMotion, stop_angle
from jawopt.design.options import DesignOptions, ResolvedOptions, _whole
from jawopt.design.schedule import DEFAULT_SCHEDULE, ClosingSchedule
from jawopt.design.search import PairSearch, SearchContext
from jawopt.design.segments import Module
from jawopt.design.slices import part_right_extent, rotated_vertices
from jawopt.errors import InvalidArgumentError, UnknownMethodError
from jawopt.geometry.transforms import rotate_many
from jawopt.instance import Instance
from jawopt.mechanics import kernels
from jawopt.mechanics.analysis import ToppleReport, analyse_toppling
from jawopt.mechanics.feasible import mu_t_values
from jawopt.mechanics.functions import TipPair
from jawopt.mechanics.memo import AnalysisMemo
from jawopt.mechanics.phases import lean_friction, rear_share
from jawopt.mechanics.reasons import Phase, Reason
from jawopt.part import Part

__all__ = ["Design", "DesignOptions", "DesignResult", "design_jaws"]

_DEFAULTS = DesignOptions()


@dataclass(frozen=True)
class Design:
    """One jaw design, in the canonical (counter-clockwise) frame of the instance.

    Attributes
    ----------
    objective : float, total contact length of the flush faces
    closure : ClosureResult of the final grasp
    pair : (int, int), the user's edge numbers of e_i (pushing tip) and e_j (toppling tip)
    z_ap, z_a : float, tip heights; z_a_tolerance : (lo, hi), the feasible z_A span at z_A′
    left, right : tuple of Module, the modules bottom to top: flush CandidateSegments
        (edges in the user's numbering) and, on the right jaw, maybe a TipModule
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
    lean_friction : float, the least table friction μ_s at which the part, after the fall,
        rests at θ_d leaning on the left jaw's faces while the jaws dwell (a ladder
        condition, :func:`jawopt.mechanics.phases.lean_friction`, at μ_t,min); computed
        whenever θ_d > θ_t (a slippery table can let the part fall there even when it does
        not fall at μ_s,max); 0 when θ_d ≤ θ_t or the lean holds without table friction
    certified : bool, whether the design is certified for the instance's whole friction
        ranges (every condition is checked where it binds in them; the lean with the
        safety factor ``lean_safety`` and the landing with ``landing_friction``)
    table_range : (float, float) or None, the table friction range μ_s the design is
        certified for: the instance's, or from the larger of ``lean_safety`` ×
        ``lean_friction`` and the landing's need up when that is higher; None when no
        table friction in the instance's range
    tip_shift_tolerance : float, for a dedicated tip module: how far it may be made higher
        or lower and its face still clear the part in the final grasp (inf for a flush
        tip, and until the design is finished; ``tolerance`` is capped by it, the ranking
        is not) — and for a landing also how far the toppling tip may be off its height
        with the drive still leaving the part past θ_t (:func:`landing_tip_tolerance`,
        applied before the ranking)
    table_friction_needed : float, the least table friction the design is certified
        from (its lean and landing with their safety factors, or the instance's μ_s,min):
        the low end of ``table_range``, and stated also when it lies above μ_s,max
        (``table_range`` None), so that a caller can say which table it would need
    push_rear_share : float, the pushing margin the design has: the least, over the jaw
        friction samples at μ_s,max, of the largest share of the part's weight the rear
        support v_1 can carry while the part is pushed along the table at z_A′
        (:func:`jawopt.mechanics.phases.rear_share`); at least the analysis option
        ``push_rear_share``
    tip_setback : float, for a dedicated tip module: how far right of A its face's lower
        corner sits (the face runs from A down to (A_x + setback, A_z − height)), chosen so
        that the module clears the part over the whole motion and in the final grasp
    push_friction : float or None, the table friction the final push was checked at: the
        largest in the instance's range at which the part leaves the toppling tip before
        θ_d (μ_s,max when it falls there; ``HeightSample.push_friction``); None when it
        reaches θ_d on both tips at every table friction of the range — the right jaw
        then still touches it, nothing pushes it along the table alone, and it never
        leans on the left jaw
    lands : bool, whether θ_d is the next stable pose: the part ends resting on its next
        face (θ_max, docs/model.md §3.5); with the pushing tip on the landing edge the jaws
        open after the fall to lower it there (``motion.slide_off``)
    table_fixture : bool, whether the final grasp counts the table under the landed face
        as contacts (``DesignOptions.table_fixture``): it holds the part on the table, it
        cannot lift it
    left_tip_setback : float, for a dedicated pushing-tip module (a landing): how far left
        of A′ its face's upper corner sits (the face runs from A′ up to (A′_x − setback,
        A′_z + height)); 0 otherwise
    """

    objective: float
    closure: ClosureResult
    pair: tuple[int, int]
    z_ap: float
    z_a: float
    z_a_tolerance: tuple[float, float]
    left: tuple[Module, ...]
    right: tuple[Module, ...]
    tip_module: str
    x_final: tuple[float, float]
    theta_end: float
    theta_f: float
    tip_setback: float
    plates: tuple[float, float]
    contacts: tuple[np.ndarray, np.ndarray] = field(repr=False)
    motion: JawMotion = field(repr=False)
    notes: tuple[str, ...] = ()
    lean_friction: float = 0.0
    certified: bool = True
    table_range: tuple[float, float] | None = None
    push_rear_share: float = 0.0
    table_friction_needed: float = 0.0
    tip_shift_tolerance: float = math.inf
    push_friction: float | None = None
    lands: bool = False
    table_fixture: bool = False
    left_tip_setback: float = 0.0

    @property
    def span_tolerance(self) -> float:
        """A's distance to the nearer end of its feasible span (``z_a_tolerance``)."""
        return min(self.z_a - self.z_a_tolerance[0], self.z_a_tolerance[1] - self.z_a)

    @property
    def tolerance(self) -> float:
        """How far A may be off its height: its distance to the nearer end of its feasible
        span, and for a dedicated tip module no more than the module can be moved and
        still clear the part in the final grasp (``tip_shift_tolerance``)."""
        return min(self.span_tolerance, self.tip_shift_tolerance)

    @property
    def falls(self) -> bool:
        """Whether the part falls from θ_end onto the left jaw (θ_end < θ_d) and so has to
        rest there leaning while the jaws dwell."""
        return self.theta_end < self.motion.thetas[-1] - 1e-12


@dataclass(frozen=True)
class DesignResult:
    """Ranked designs, or the diagnosis when there are none.

    Attributes
    ----------
    designs : tuple of Design, best first
    report : ToppleReport, the toppling analysis behind them
    reasons : dict (i, j) -> Reason, why each tip pair gave no design, keyed by the user's
        edge numbers as :attr:`Design.pair` is (the Reason names canonical edges inside;
        :meth:`why_not` puts it in words in the user's numbering)
    closure_method : str
    vertex_clearance : float, how far the tips and module faces stay from the part's
        vertices: the instance's ε, or ``min_clearance`` when that is larger
    module_clearance : float, the least distance kept between every module and the part
        over the motion, apart from the intended contacts (the option resolved)
    """

    designs: tuple[Design, ...]
    report: ToppleReport
    reasons: dict[tuple[int, int], Reason]
    closure_method: str
    vertex_clearance: float = 0.0
    module_clearance: float = 0.0

    @property
    def found(self) -> bool:
        return bool(self.designs)

    @property
    def least_table_friction(self) -> float | None:
        """The least table friction any of the designs is certified from (None without
        designs): "designs exist for μ_s ≥ this"; above the instance's μ_s,max no design
        is certified in its range."""
        return min((d.table_friction_needed for d in self.designs), default=None)

    def why_not(self) -> list[tuple[int, int, str]]:
        """(e_i, e_j, why) for each tip pair without a design: the edges in the user's
        numbering, the reason in words."""
        return [(i, j, self.report.words(r)) for (i, j), r in self.reasons.items()]

    def diagnosis(self) -> str:
        """Why there is no design, in words ("" when there are designs)."""
        if self.designs:
            return ""
        return self.report.diagnosis() or "; ".join(
            f"e_{i}/e_{j}: {why}" for i, j, why in self.why_not()
        )


RETRY = 4  # more candidates per tip choice for the second search (see design_jaws)


def _search(
    instance: Instance,
    report: ToppleReport,
    resolved: ResolvedOptions,
    want: int,
    top: int,
    closure: str,
    schedule: ClosingSchedule,
) -> tuple[list[Design], dict[tuple[int, int], Reason], dict[tuple[int, int], Reason]]:
    """The search of :func:`design_jaws` keeping ``want`` candidates per tip choice: the
    ``top`` best finished designs, the reasons of the pairs without one, and the pairs with
    a candidate dropped while finished."""
    ctx = SearchContext.create(instance, report, resolved, want, closure, schedule)
    reasons: dict[tuple[int, int], Reason] = {}
    # first every feasible pair at its spans' centres, then the full toppling-tip
    # grid for the pairs with the best designs so far (the search budget: see DesignOptions)
    first: dict[int, list[Candidate]] = {}
    for n, pair in enumerate(report.pairs):
        key = (report.label(pair.i), report.label(pair.j))
        if not pair.feasible:
            reasons[key] = _given(pair.reason)
            continue
        found, why = PairSearch(ctx, pair).designs(grid=1)
        first[n] = found
        if not found:
            reasons[key] = _given(why)

    def best(n: int) -> tuple[float, bool]:
        # the best first-pass design; among pairs without one, those whose heights stay on
        # e_j (the hand-over is the fallback) first, the rest in the pairs' order
        on_one_edge = any(not s.handover and not s.z_a.empty for s in report.pairs[n].samples)
        return -max((c.design.objective for c in first[n]), default=-1.0), not on_one_edge

    for n in sorted(first, key=best)[: ctx.options.grid_pairs]:
        if ctx.options.tip_grid > 1:  # a second search of the pair, on the full grid
            found, _ = PairSearch(ctx, report.pairs[n]).designs()
            first[n] += found
    candidates = _landing_capped([c for found in first.values() for c in found], ctx)
    designs: list[Design] = []
    ranked = _ranked(candidates, ctx)
    lost: dict[tuple[int, int], Reason] = {}  # pairs with a candidate that failed to finish
    left = collections.Counter(c.design.pair for c in ranked)  # candidates not yet finished
    for c in ranked:
        left[c.design.pair] -= 1
        d = _finished(c, ctx)
        if isinstance(d, Reason):
            lost.setdefault(c.design.pair, d)
            continue
        designs.append(d)
        if len(designs) == top:
            break
    # a pair whose every candidate was finished and failed says why (one ranked out with
    # candidates left unfinished gets no reason, as any pair ranked out)
    for key, why in lost.items():
        if left[key] == 0 and not any(d.pair == key for d in designs) and key not in reasons:
            reasons[key] = why
    return designs, reasons, lost


def design_jaws(
    instance: Instance,
    *,
    top: int = 5,
    closure: str = "lp",
    options: DesignOptions = _DEFAULTS,
    memo: AnalysisMemo | None = None,
    schedule: ClosingSchedule = DEFAULT_SCHEDULE,
) -> DesignResult:
    """Design jaws for an instance: the ``top`` best designs, or a diagnosis.

    Parameters
    ----------
    instance : Instance, the problem (see :func:`jawopt.load_instance`)
    top : int, how many designs to return, best first
    closure : str, the form-closure backend, a key of :data:`jawopt.closure.METHODS`
    options : DesignOptions, manufacturing limits and search sizes
    memo : AnalysisMemo or None, answers of the toppling analysis to reuse and extend: a
        caller that designs the same part again (other options, θ_d, closure) keeps one
        across calls; by default each call starts afresh
    schedule : ClosingSchedule, how the gripper closes (:mod:`jawopt.design.schedule`):
        the jaws' motion that the modules must clear follows it, and so do the design's
        scene and simulation

    Examples
    --------
    >>> import jawopt
    >>> inst = jawopt.load_instance("instances/square.json")  # doctest: +SKIP
    >>> jawopt.design_jaws(inst, top=1).designs[0].pair  # doctest: +SKIP
    (3, 1)
    """
    _check_arguments(instance, top, closure, options)
    kernels.note_design()  # repeated work switches the compiled kernels on
    resolved = options.resolve(instance.part.scale)
    given = instance
    if resolved.min_clearance > instance.epsilon:  # tips and faces off every vertex
        instance = instance.replace(epsilon=resolved.min_clearance)
    report = analyse_toppling(instance, options.feasibility, memo=memo)
    # a design dropped while it is finished (its tip module crossed, its jaws crossed)
    # leaves the search's other candidates of its tip choice unasked for: with fewer
    # designs than asked for, search once more keeping RETRY more per tip choice (with
    # top=1 a generated triangle's landing found none, with top=5 two)
    for want in (top, top + RETRY):
        designs, reasons, lost = _search(instance, report, resolved, want, top, closure, schedule)
        if len(designs) >= top or not lost:
            break
    if instance is not given:
        note = (
            f"the tips and module faces keep {instance.epsilon:.3g} off every vertex of the "
            f"part (min_clearance, by default 1 % of its size; the instance's ε is "
            f"{given.epsilon:g})"
        )
        designs = [dataclasses.replace(d, notes=(note, *d.notes)) for d in designs]
    return DesignResult(
        tuple(designs), report, reasons, closure, instance.epsilon, resolved.module_clearance
    )


def _given(reason: Reason | None) -> Reason:
    if reason is None:  # every failing path states its reason
        raise AssertionError("a tip pair without a design has no reason")
    return reason


def _check_arguments(instance: Any, top: Any, closure: Any, options: Any) -> None:
    if not isinstance(instance, Instance):
        raise InvalidArgumentError(
            f"instance: expected a jawopt Instance, got {type(instance).__name__}; load one "
            "with jawopt.load_instance(path) or build it with jawopt.Instance(...)",
            field="instance",
        )
    if not _whole(top) or top < 1:
        raise InvalidArgumentError(
            f"top: expected a whole number of designs >= 1, got {top!r}", field="top"
        )
    if not isinstance(closure, str) or closure not in METHODS:
        raise UnknownMethodError(
            f"closure: expected one of {sorted(METHODS)}, got {closure!r}", field="closure"
        )
    if not isinstance(options, DesignOptions):
        raise InvalidArgumentError(
            f"options: expected a DesignOptions, got {type(options).__name__}", field="options"
        )


TIE = 0.03  # contact lengths within this share of each other count as a tie (ranking)


def _ranked(candidates: list[Candidate], ctx: SearchContext) -> list[Candidate]:
    """One candidate per distinct arrangement (tips and modules; the most tolerant kept),
    ranked: designs certified for the instance's friction ranges first (their lean after
    the fall holds down to μ_s,min with the safety factor), then those within the tip
    margin; within each class by contact length, except that designs within ``TIE`` (3 %)
    of the best length left are ranked by their margins (:func:`_margin_score`), then
    by length."""
    best: dict[tuple[Any, ...], Candidate] = {}
    for c in candidates:
        d = c.design
        key = (
            d.pair,
            round(d.z_ap, 9),
            round(d.z_a, 9),
            tuple((s.edge, round(s.z_lo, 9), round(s.z_hi, 9)) for s in d.left + d.right),
        )
        if key not in best or d.tolerance > best[key].design.tolerance:
            best[key] = c
    margin, scale = ctx.options.tip_margin, ctx.part.scale

    def cls(c: Candidate) -> tuple[bool, bool]:
        return (not c.certified, c.design.tolerance < margin * (1 - 1e-9))

    def length_order(c: Candidate) -> tuple[Any, ...]:
        d = c.design
        return (-round(d.objective, 9), -d.closure.margin, -d.tolerance)

    out: list[Candidate] = []
    for group in sorted({cls(c) for c in best.values()}):
        left = sorted((c for c in best.values() if cls(c) == group), key=length_order)
        while left:
            top = round(left[0].design.objective, 9)

            def within(c: Candidate, top: float = top) -> bool:
                return round(c.design.objective, 9) >= (1 - TIE) * top

            tied = list(itertools.takewhile(within, left))
            out += sorted(tied, key=lambda c: (-_margin_score(c, scale), length_order(c)))
            left = left[len(tied) :]
    return out


def _margin_score(c: Candidate, scale: float) -> float:
    """How much margin a design has, for ranking designs of tied contact length: its
    toppling tip's tolerance as a share of 5 % of the part's size plus its form-closure
    margin, each capped at 1, in steps of 0.1 (a smaller difference is no reason to give
    up contact length)."""
    d = c.design
    tol = min(d.tolerance / (0.05 * scale), 1.0)
    closure = min(max(d.closure.margin, 0.0), 1.0)
    return math.floor(10 * (tol + closure) + 1e-9) / 10


def landing_friction(ctx: SearchContext, d: Design) -> float:
    """The least table friction at which the part lands at θ_d without overshooting it
    when it falls onto the left jaw (0 when it cannot lean there, θ_d ≤ θ_t):
    ``landing_friction`` × the drop of its centre of mass from θ_t (its highest, where a
    slippery table lets the fall begin) to θ_d, as a share of the part's size
    (docs/model.md §3.3; an empirical factor from the rigid-body simulation)."""
    theta_t, theta_d = ctx.report.theta_t, ctx.theta_d
    if not may_lean(d, theta_t, theta_d) or ctx.options.landing_friction == 0:
        return 0.0
    com = rotate_many(np.asarray(ctx.part.com, dtype=float)[None], [theta_t, theta_d])[:, 0]
    drop = max(0.0, float(com[0, 1] - com[1, 1])) / ctx.part.scale
    return ctx.options.landing_friction * drop


def tip_shift_tolerance(
    part: Part,
    theta_d: float,
    x_tip: float,
    z_lo: float,
    z_a: float,
    setback: float,
    span: tuple[float, float],
) -> float:
    """How far a dedicated tip module (corner A at (x_tip, z_a), face down to (x_tip +
    setback, z_lo)) may be moved up or down, at most to its feasible span's ends, with its
    face still clear of the part in the final grasp at θ_d: at every height of the moved
    module the face must lie right of the part's right extent. Bisection on each side
    (heights: 41 across the module and the part's vertices within it)."""
    h = z_a - z_lo
    if h <= 0:
        return math.inf
    verts = rotated_vertices(part, [theta_d])[0]

    def clear(shift: float) -> bool:
        lo, hi = z_lo + shift, z_a + shift
        zs = np.concatenate(
            [np.linspace(lo, hi, 41), verts[:, 1][(verts[:, 1] > lo) & (verts[:, 1] < hi)]]
        )
        zs = zs[zs >= 0.0]
        if zs.size == 0:
            return True
        x_part = part_right_extent(part, [theta_d], zs)[0]
        face = x_tip + setback * (hi - zs) / h
        return bool(np.all(face >= x_part - 1e-9 * part.scale))

    def side(most: float, sign: float) -> float:
        if most <= 0 or clear(sign * most):
            return max(most, 0.0)
        lo, hi = 0.0, most
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if clear(sign * mid) else (lo, mid)
        return lo

    return min(side(z_a - span[0], -1.0), side(span[1] - z_a, 1.0))


def landing_tip_tolerance(part: Part, motion: JawMotion, theta_t: float, limit: float) -> float:
    """How far a landing's toppling tip may be made off its height (at most ``limit``) with
    the drive still leaving the part past θ_t by half the drive's overtravel: the gripper
    closes to the design's separation, and a tip made higher (on an edge leaning toward the
    part) reaches it with the part turned less (:func:`~jawopt.design.motion.stop_angle`);
    short of θ_t the part falls back onto its first face. Bisection to 1e-6 of ``limit``."""
    need = theta_t + 0.5 * (motion.theta_stop - theta_t)

    def ok(t: float) -> bool:
        return min(stop_angle(part, motion, t), stop_angle(part, motion, -t)) >= need

    if limit <= 0 or ok(limit):
        return max(limit, 0.0)
    lo, hi = 0.0, limit
    while hi - lo > 1e-6 * limit:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def _landing_capped(candidates: list[Candidate], ctx: SearchContext) -> list[Candidate]:
    """The candidates, a landing's with its toppling-tip tolerance capped by
    :func:`landing_tip_tolerance` (``Design.tip_shift_tolerance``) before they are ranked,
    so that the ranking's tolerance classes see it; once per motion and span."""
    out, known = [], {}
    for c in candidates:
        d = c.design
        m = d.motion
        if m.slide_off is None or m.left_contact is None or m.right_contact is None:
            out.append(c)
            continue
        span = d.span_tolerance
        key = (id(m), span)
        if key not in known:
            known[key] = landing_tip_tolerance(ctx.part, m, ctx.report.theta_t, span)
        cap = min(d.tip_shift_tolerance, known[key])
        out.append(c._replace(design=dataclasses.replace(d, tip_shift_tolerance=cap)))
    return out


def _jaws_cross(
    x_final: tuple[float, float], plates: tuple[float, float], gap: float
) -> tuple[str, str] | None:
    """Why the jaws would collide in the final grasp, and which tip ("right" or "left"), or
    None: a finger hangs from the gripper above, so its plate stands at every height of
    the other jaw's modules, and the right jaw's tip A must stay ``gap`` right of the left
    jaw's plate, A′ as far left of the right one. The rest of each jaw is A or behind it,
    or a face on the part (which the plates keep ``gap`` clear of), so the tips decide.

    Not checked: one jaw's modules against the other's (the flush ones lie on opposite
    sides of the part; a tip module above or below the part could meet the other jaw's
    modules only at their heights), nor during the motion."""
    left_plate, right_plate = x_final[0] + plates[0], x_final[1] + plates[1]
    if x_final[1] < left_plate + gap:
        past = left_plate - x_final[1]
        where = f"{past:.3g} past" if past > 0 else f"{-past:.3g} short of"
        return (
            f"the toppling tip ends {where} the left jaw's plate in the final grasp, closer "
            f"than the plate clearance {gap:.3g} (the jaws would collide)",
            "right",
        )
    if x_final[0] > right_plate - gap:
        past = x_final[0] - right_plate
        where = f"{past:.3g} past" if past > 0 else f"{-past:.3g} short of"
        return (
            f"the pushing tip ends {where} the right jaw's plate in the final grasp, closer "
            f"than the plate clearance {gap:.3g} (the jaws would collide)",
            "left",
        )
    return None


def _finished(c: Candidate, ctx: SearchContext) -> Design | Reason:
    """A returned design with its tip setback, plates and lean friction, and notes when
    its toppling-tip tolerance is below the tip margin or when its lean after the fall
    needs more table friction than the instance's range starts at — or why it cannot be
    made: no dedicated toppling-tip module clears the part (the part passes the tip's
    height right of A, :func:`~jawopt.design.grasp.tip_setback`)."""
    d = c.design
    tip_setback, plates, left_setback = c.finish()
    canonical = {ctx.report.label(k): k for k in range(ctx.part.n)}
    edges = (canonical[d.pair[0]], canonical[d.pair[1]])
    if not math.isfinite(tip_setback):
        return Reason.of(
            Phase.JAWS,
            "tip-module-crossed",
            "the part passes the toppling tip's height beside it (a vertex rising through "
            "it as the part falls): no dedicated tip module clears the part",
            edges=edges,
            heights=(d.z_a, d.z_a),
        )
    crossed = _jaws_cross(d.x_final, plates, ctx.options.plate_clearance)
    if crossed is not None:
        z = d.z_a if crossed[1] == "right" else d.z_ap
        return Reason.of(Phase.JAWS, "jaws-cross", crossed[0], edges=edges, heights=(z, z))
    notes = list(d.notes)
    f, theta_d = ctx.instance.friction, ctx.theta_d
    lean, certified = 0.0, c.certified
    needs: list[tuple[float, str]] = []  # (least table friction, why), the certified range's
    if may_lean(d, ctx.report.theta_t, theta_d):  # it may rest leaning on the left jaw
        lean = lean_friction(ctx.part, theta_d, *c.left_faces, mu_t=f.mu_t_min)
        safe = ctx.options.lean_safety
        # the one cone test that ranked it decides certification; the bisection says how far
        if not c.certified:
            needs.append(
                (
                    safe * lean,
                    f"the part rests leaning on the left jaw at θ_d "
                    f"({'after the fall' if d.falls else 'where it falls on a slippery table'}) "
                    f"only for μ_s ≥ {lean:.3g} ({math.degrees(math.atan(lean)):.2g}°, a ladder "
                    f"condition), ×{safe:g} for the impact (lean_safety)"
                    if math.isfinite(lean)
                    else "the part cannot rest leaning on the left jaw at θ_d at any table "
                    "friction",
                )
            )
        land = landing_friction(ctx, d)
        if land > f.mu_s_min:
            certified = False
            needs.append(
                (
                    land,
                    f"the centre of mass drops by {land / ctx.options.landing_friction:.1%} of "
                    "the part's size from θ_t to θ_d, and the landing needs μ_s ≥ "
                    f"{ctx.options.landing_friction:g} × that (landing_friction, an empirical "
                    "factor from the simulation)",
                )
            )
    low = max([f.mu_s_min, *(m for m, _ in needs)])
    if needs:
        where = (
            f"certified for table friction μ_s ∈ [{low:.3g}, {f.mu_s_max:.3g}] only"
            if low <= f.mu_s_max
            else f"certified for no table friction in the instance's range (it needs μ_s ≥ "
            f"{low:.3g})"
        )
        notes.append(
            f"{where}: "
            + "; ".join(why for _, why in needs)
            + f". On a more slippery table the part can slide on past θ_d (the instance's "
            f"table friction starts at {f.mu_s_min:.3g})"
        )
    if d.push_friction is None:
        notes.append(
            "no final push: at every table friction of the instance's range the part reaches "
            "θ_d on both tips (it never leaves the toppling tip before θ_d), so the right jaw "
            "still touches it when the jaws close to the grasp"
        )
    elif d.push_friction < f.mu_s_max:
        notes.append(
            f"the part leaves the toppling tip before θ_d only on a table with μ_s < "
            f"{d.push_friction:.3g}; the final push, where the left jaw pushes it along the "
            "table alone, is checked there (above it the right jaw still touches the part "
            "at θ_d)"
        )
    mus = mu_t_values(f.mu_t_min, f.mu_t_max, ctx.options.feasibility.mu_t_step)
    push_share = min(
        rear_share(TipPair(ctx.part, *edges, ms, m), d.z_ap)
        for ms in sorted({f.mu_s_min, f.mu_s_max})
        for m in mus
    )
    shift = math.inf
    tip = next((m for m in d.right if m.is_tip), None)
    if tip is not None:
        shift = tip_shift_tolerance(
            ctx.part, theta_d, d.x_final[1], tip.z_lo, tip.z_hi, tip_setback, d.z_a_tolerance
        )
        if shift < d.tolerance:
            notes.append(
                f"the toppling tip's tolerance is {shift:.3g} (its feasible span allows "
                f"{d.tolerance:.3g}): a dedicated tip module made further off its height "
                "runs into the part in the final grasp"
            )
    if d.motion.slide_off is not None:  # a landing: the drive must leave the part past θ_t
        span = d.span_tolerance
        land = d.tip_shift_tolerance  # capped before the ranking (_landing_capped)
        if d.motion.left_contact is None or d.motion.right_contact is None:
            notes.append(
                "the toppling tip's tolerance is not checked against the drive's stop: this "
                "schedule does not keep both tips on the part over the drive"
            )
        elif land < min(span, shift):
            notes.append(
                f"the toppling tip's tolerance is {land:.3g} (its feasible span allows "
                f"{span:.3g}): made further off its height, the drive leaves the part "
                "less than half its overtravel past θ_t, where it could fall back onto its "
                "first face"
            )
        shift = min(shift, land)
        d = dataclasses.replace(d, tip_shift_tolerance=shift)
    margin = ctx.options.tip_margin
    tolerance = min(d.tolerance, shift)  # the design's, as returned (Design.tolerance)
    if tolerance < margin * (1 - 1e-9):
        notes.append(
            f"marginal: the toppling tip's tolerance ({tolerance:.3g}) is below the tip "
            f"margin ({margin:.3g}); "
            + (
                "no feasible span of this pair is twice as wide"
                if d.tolerance <= shift
                else "its dedicated tip module limits it (above)"
            )
        )
    return dataclasses.replace(
        d,
        tip_setback=tip_setback,
        plates=plates,
        lean_friction=lean,
        certified=certified,
        table_range=(low, f.mu_s_max) if low <= f.mu_s_max else None,
        push_rear_share=push_share,
        table_friction_needed=low,
        tip_shift_tolerance=shift,
        notes=tuple(notes),
        left_tip_setback=left_setback,
    )
