"""The closing as a sequence of phases, each owning its conditions (docs/model.md §3, §4).

The toppling analysis walks a :class:`PhaseSequence`: first its *pair phases*, each of
which narrows a tip pair's candidate pushing-tip heights z_A′ or says why none is left,
then, for the z_A′ samples of the pairs still alive, its *height phases*, each of which
narrows every sample's state or decides it.  The first phase that fails a candidate is its
diagnosis, so the order is the order of the closing:

==================  =======================  ===============================================
phase               class                    decides
==================  =======================  ===============================================
set-up              :class:`Setup`           e_i faces the left jaw at 0 and θ_d, e_j the
                                             right jaw at 0; a z_A′ stays on e_i (ε) to θ_d
pushing             :class:`Pushing`         at θ = 0 the part slides: no premature rolling,
                                             no jam, for every sampled jaw friction
toppling (θ = 0)    :class:`ToppleStart`     a z_A exists at θ = 0 (cheap: most heights fail
                                             here, before the fall is worth scanning)
fall                :class:`Fall`            θ_f (the driven phase's end) and that the fall
                                             from θ_f does not come to rest before θ_d
toppling            :class:`Toppling`        a z_A works at every sampled θ of [0, θ_end):
                                             rolls, does not wedge, does not lift off
==================  =======================  ===============================================

The design search then decides the jaws' phases (:class:`~jawopt.mechanics.reasons.Phase`
``JAWS``, ``FINAL_PUSH``, ``GRASP``) per tip choice, profile and profile pair
(:mod:`jawopt.design.search`, :mod:`jawopt.design.grasp`).

A new phase (say, a landing on the next face in place of the fall) is one new class with
a ``phase`` and a ``narrow`` method, and a sequence that lists it; nothing else changes.
The phases of one batch run in lockstep: each stage is one batched evaluation over every
candidate still alive, and a candidate that fails is evaluated no further.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol

import numpy as np
from numpy.typing import NDArray

from jawopt.geometry.transforms import rotation_matrix
from jawopt.mechanics.backends import BACKENDS
from jawopt.mechanics.contacts import edge_at, right_chain
from jawopt.mechanics.functions import TipPair
from jawopt.mechanics.height_sets import edge_states, feasible_sets, refine, tip_setups
from jawopt.mechanics.heights import FeasibilityOptions, HeightSample, PairFeasibility
from jawopt.mechanics.intervals import Intervals
from jawopt.mechanics.landing import is_landing, landing_edge, slide_off_angles
from jawopt.mechanics.memo import AnalysisMemo
from jawopt.mechanics.phases import RestWindows, rest_windows_many
from jawopt.mechanics.reasons import Edge, Phase, Reason
from jawopt.part import Part

__all__ = [
    "AnalysisProblem",
    "DEFAULT_SEQUENCE",
    "Fall",
    "HeightPhase",
    "HeightState",
    "PairPhase",
    "PairState",
    "PhaseSequence",
    "Pushing",
    "Setup",
    "ToppleStart",
    "Toppling",
]

_THETA_F_GAP = 1e-6  # radians
# the grid's angles per batched call, in order (the last block takes the rest)
_GRID_BLOCKS = (4, 8, 10**9)
# the hand-over's blocks: its sets cannot skip the wedge and pinch sets of angles past a
# height's end (no groups: a group's running set is per edge), so it walks in smaller steps
_HANDOVER_BLOCKS = (2, 4, 8, 16, 32, 10**9)


@dataclass(frozen=True)
class AnalysisProblem:
    """What every phase of one analysis sees: the placed part, the rotation, the
    clearance, the friction samples, the sampling options and the memo."""

    part: Part
    tips: tuple[tuple[int, int], ...]
    theta_d: float
    epsilon: float
    mu_s_max: float
    mus: tuple[float, ...]
    theta_t: float
    options: FeasibilityOptions
    memo: AnalysisMemo
    mu_s_min: float = 0.0  # the table friction's lower bound (the fall's corners)
    feasible_many: Callable[..., list[tuple[Intervals, Reason | None]]] = field(
        init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        # the per-angle feasible sets of the tips, with their set-ups built once
        setups = tip_setups(self.part, self.tips, self.mu_s_max, self.mus)
        many = functools.partial(
            feasible_sets,
            self.part,
            self.tips,
            self.epsilon,
            self.mu_s_max,
            self.mus,
            self.options,
            setups=setups,
        )
        object.__setattr__(self, "feasible_many", many)

    @functools.cached_property
    def landing(self) -> bool:
        """Whether θ_d is the next stable pose (θ_max: the part lands on edge n − 1) and
        the landing mode is on (``FeasibilityOptions.landing``)."""
        return self.options.landing and is_landing(self.part, self.theta_d)

    def lands_off(self, q: int) -> bool:
        """Whether pair ``q``'s pushing tip rides the landing edge: it must slide off the
        edge's far vertex before the part lands (docs/model.md §3.5)."""
        return self.landing and self.tips[q][0] == landing_edge(self.part)

    def slide_off_start(self, q: int, z_ap: float) -> float:
        """For a pushing tip that slides off the landing edge, the angle where its edge
        contact ends (ε from the far vertex;
        :func:`~jawopt.mechanics.landing.slide_off_angles`): it must ride the edge past
        θ_t."""
        return slide_off_angles(self.part, z_ap, self.epsilon)[0]

    @functools.cached_property
    def handover_many(self) -> Handover:
        """The feasible sets of a toppling tip that hands over along the right chain
        (:class:`Handover`), built when first asked for."""
        return Handover(self)


class Handover:
    """The toppling tip's feasible heights when it may hand over from e_j to the next
    edges of the right chain (docs/model.md §3.2, "Hand-over").

    A tip at a fixed height z on the horizontally moving right jaw touches the part at its
    rightmost point at that height; as the part turns, that point moves along e_j to a
    vertex and on to the next edge.  At each angle the set is the union, over the edges
    facing the right jaw then, of their feasible sets (each the tip-on-edge conditions at
    that edge, ε from its vertices, as for e_j), with the 2ε band around a vertex between
    two such edges added when both edges' sets reach it (the transit: the conditions hold
    on either side of the vertex).  At θ = 0 only e_j counts (a height on another edge
    there is that edge's own pair).  The lifting support edge is part of the chain (a tip
    that slides past the lower vertex of e_j ends up under it, pushing it up), but its
    rolling set does not grow with μ_s as the other edges' do (docs/model.md §4.3), so
    there it is intersected over μ_s,min, the middle of the table range and μ_s,max (the
    wedge and pinch sets only grow with friction: μ_s,max as everywhere).

    Called like ``AnalysisProblem.feasible_many``: (thetas, zs, which, groups, until) ->
    one (Intervals, Reason or None) per entry, ``which`` indexing ``pb.tips``.
    """

    def __init__(self, pb: AnalysisProblem) -> None:
        part = pb.part
        self.pb = pb
        support = {
            k
            for k in range(part.n)
            if abs(part.vertices[k][1]) <= 1e-9 * part.scale
            and abs(part.vertices[(k + 1) % part.n][1]) <= 1e-9 * part.scale
        }
        lefts = sorted({i for i, _ in pb.tips})
        self.support = support
        self.tips = tuple((i, k) for i in lefts for k in range(part.n) if k != i)
        self.index = {t: q for q, t in enumerate(self.tips)}

        def at(mu_s: float) -> Callable[..., Any]:
            return functools.partial(
                feasible_sets,
                part,
                self.tips,
                pb.epsilon,
                mu_s,
                pb.mus,
                pb.options,
                setups=tip_setups(part, self.tips, mu_s, pb.mus),
            )

        self.many = at(pb.mu_s_max)
        lows = sorted({pb.mu_s_min, 0.5 * (pb.mu_s_min + pb.mu_s_max)} - {pb.mu_s_max})
        self.low_many = [at(mu) for mu in lows] if support else []
        self._start: dict[int, Intervals] = {}

    def start_range(self, q: int) -> Intervals:
        """The heights on e_j, ε from its vertices, at θ = 0 (pair ``q`` of ``pb.tips``)."""
        if q not in self._start:
            _, lo, hi = edge_states(self.pb.part, self.pb.tips[q][1], [0.0], self.pb.epsilon)
            self._start[q] = (
                Intervals.of((float(lo[0]), float(hi[0]))) if hi[0] >= lo[0] else Intervals()
            )
        return self._start[q]

    def chain(self, i: int, j: int, theta: float, z: NDArray[np.float64]) -> list[int]:
        """The edges the tip of pair (e_i, e_j) may touch at θ (``z``: the part's vertex
        heights there): e_j alone at θ = 0, then e_j and every other edge facing the right
        jaw but e_i whose heights at θ meet e_j's at θ = 0 (a height must lie on e_j at the
        start, so no other edge can hold it)."""
        if theta <= 0.0:
            return [j]
        part = self.pb.part
        z0 = part.vertices[[j, (j + 1) % part.n], 1]
        lo, hi = float(z0.min()), float(z0.max())
        return [
            k
            for k in right_chain(part, theta)
            if (i, k) in self.index
            and (
                k == j
                or (min(z[k], z[(k + 1) % part.n]) <= hi and max(z[k], z[(k + 1) % part.n]) >= lo)
            )
        ]

    def __call__(
        self,
        thetas: Any,
        zs: Any,
        which: Any,
        groups: Any = None,
        until: NDArray[np.float64] | None = None,
    ) -> list[tuple[Intervals, Reason | None]]:
        pb = self.pb
        part, eps = pb.part, pb.epsilon
        thetas = np.asarray(thetas, dtype=float)
        # the part's vertex heights at each entry's angle (the chain and the vertex bands)
        heights = [(part.vertices @ rotation_matrix(float(th)).T)[:, 1] for th in thetas]
        owner, ext_q, chains = [], [], []  # per expanded entry: its entry, its tip pair
        for e, (th, q) in enumerate(zip(thetas, which, strict=True)):
            i, j = pb.tips[int(q)]
            ks = self.chain(i, j, float(th), heights[e])
            chains.append(ks)
            owner += [e] * len(ks)
            ext_q += [self.index[(i, k)] for k in ks]
        out: list[tuple[Intervals, Reason | None]] = []
        if not owner:
            return [(Intervals(), None) for _ in thetas]
        rows = np.asarray(owner)
        ext_t, ext_z = thetas[rows], np.asarray(zs, dtype=float)[rows]
        ext_w = np.asarray(ext_q, dtype=np.intp)
        ext_until = None if until is None else np.asarray(until)[rows]
        flat = self.many(ext_t, ext_z, ext_w, None, until=ext_until)
        on_support = [n for n, q in enumerate(ext_q) if self.tips[q][1] in self.support]
        if on_support and self.low_many:
            flat = list(flat)
            sel = np.asarray(on_support)
            for low in self.low_many:
                more = low(
                    ext_t[sel],
                    ext_z[sel],
                    ext_w[sel],
                    None,
                    until=None if ext_until is None else ext_until[sel],
                )
                for n, (f, why) in zip(on_support, more, strict=True):
                    f0, why0 = flat[n]
                    both = f0.intersect(f)
                    flat[n] = (both, None if not both.empty else (why0 or why))
        per: dict[int, list[tuple[int, Intervals, Reason | None]]] = {}
        for e, q, (f, why) in zip(owner, ext_q, flat, strict=True):
            per.setdefault(e, []).append((self.tips[q][1], f, why))
        tol = 1e-9 * part.scale
        for e in range(len(thetas)):
            got = per.get(e, [])
            union = Intervals()
            for _, f, _ in got:
                union = union.union(f)
            ks = set(chains[e])
            if len(ks) > 1:
                z = heights[e]
                shared = [float(z[(k + 1) % part.n]) for k in ks if (k + 1) % part.n in ks]
                bands = [(vz - eps, vz + eps) for vz in shared]
                for lo, hi in bands:
                    if union.contains(lo, tol) and union.contains(hi, tol):
                        union = union.union(Intervals.of((lo, hi)))
            # only the heights that start on e_j matter (the θ = 0 set lies in e_j's ε
            # range there): the set is kept to them, so that the zoom on the angles that
            # bind its ends (refine) looks at the heights a tip of the pair can have
            union = union.intersect(self.start_range(int(which[e])))
            if union.empty:
                j = pb.tips[int(which[e])][1]
                whys = [why for k, _, why in got if k == j and why is not None]
                whys += [why for _, _, why in got if why is not None]
                out.append((union, whys[0] if whys else None))
            else:
                out.append((union, None))
        return out


@dataclass
class PairState:
    """One tip pair as the pair phases narrow it (``result`` once decided)."""

    q: int  # index into AnalysisProblem.tips
    i: int
    j: int
    candidates: Intervals = field(default_factory=Intervals)
    exclusions: tuple[Reason, ...] = ()
    z_aps: list[float] = field(default_factory=list)
    result: PairFeasibility | None = None

    def fail(self, reason: Reason, candidates: Intervals | None = None) -> None:
        """Decide the pair: no height works, for ``reason``."""
        cands = Intervals() if candidates is None else candidates
        self.result = PairFeasibility(
            self.i, self.j, cands, reason=reason, exclusions=self.exclusions
        )


@dataclass
class HeightState:
    """One (tip pair, pushing-tip height) as the height phases narrow it."""

    q: int  # index into AnalysisProblem.tips
    z_ap: float
    theta_f: float | None = None  # the driven phase's end, once a phase has found it
    theta_end: float | None = None
    # θ_f at μ_s,max for each sampled jaw friction (pb.mus), where each one's driven
    # phase ends (Fall finds them; the largest of all corners is theta_f)
    theta_f_mu: tuple[float, ...] | None = None
    per_theta: list[Intervals] = field(default_factory=list)  # the sets at the grid's angles
    running: Intervals = field(default_factory=lambda: Intervals.of((-math.inf, math.inf)))
    result: HeightSample | None = None
    handover: bool = False  # the toppling tip may hand over along the right chain
    # the table friction the final push is checked at (Fall finds it; None: no push)
    push_friction: float | None = None
    push_between: bool = False  # it falls at μ_s,min only: Fall.finish bisects

    def decide(self, z_a: Intervals, reason: Reason | None) -> None:
        if self.theta_f is None or self.theta_end is None:
            raise AssertionError("a height was decided before its driven phase's end was set")
        self.result = HeightSample(
            self.z_ap,
            z_a,
            self.theta_f,
            self.theta_end,
            reason,
            self.handover,
            self.push_friction,
        )


class PairPhase(Protocol):
    """A phase decided per tip pair: narrows ``states`` (every one still undecided) in
    place — their candidate z_A′ set, exclusions and samples — or decides them."""

    phase: ClassVar[Phase]

    def narrow(self, pb: AnalysisProblem, states: list[PairState]) -> None: ...


class HeightPhase(Protocol):
    """A phase decided per (tip pair, z_A′): narrows ``states`` (every one still
    undecided) in place, or decides them."""

    phase: ClassVar[Phase]

    def narrow(self, pb: AnalysisProblem, states: list[HeightState]) -> None: ...


def _facing(part: Part, k: int, theta: float, side: int) -> bool:
    n = edge_at(part, k, theta).normal
    return bool(side * n[0] > 1e-9)


def _edge_height_range(part: Part, k: int, thetas: NDArray[np.float64], eps: float) -> Intervals:
    """Heights (above the table) that stay on edge k, ε from its vertices, at every θ."""
    _, lo, hi = edge_states(part, k, thetas, eps)
    lo_, hi_ = max(float(lo.max()), 0.0), float(hi.min())
    return Intervals.of((lo_, hi_)) if hi_ >= lo_ else Intervals()


@dataclass(frozen=True)
class Setup:
    """Condition 1–2: e_i faces the left jaw at θ = 0 and at θ_d, e_j faces the right jaw
    at θ = 0, and some z_A′ stays on e_i, ε from its vertices, while the part turns to θ_d
    (a fixed height on the jaw: the intersection of the edge's height ranges)."""

    phase: ClassVar[Phase] = Phase.SETUP

    def narrow(self, pb: AnalysisProblem, states: list[PairState]) -> None:
        # what e_i alone decides, once per e_i; e_j facing the right jaw is checked after
        # e_i's facing and before its heights, as the conditions are numbered
        facing: dict[int, Reason | None] = {}
        heights: dict[int, Reason | Intervals] = {}
        rights: dict[int, bool] = {}
        for st in states:
            if st.i not in facing:
                facing[st.i] = self._left_facing(pb, st.i)
            if st.j not in rights:
                rights[st.j] = _facing(pb.part, st.j, 0.0, -1)
            why: Reason | Intervals | None = facing[st.i]
            if why is None and not rights[st.j]:
                words = " does not face the right jaw at θ = 0"
                why = Reason.of_edge(Phase.SETUP, "not-facing", st.j, words, theta=0.0)
            if why is None:
                if st.i not in heights:
                    heights[st.i] = self._on_edge(pb, st.i)
                why = heights[st.i]
            if isinstance(why, Reason):
                st.fail(why)
            else:
                st.candidates = why

    @staticmethod
    def _landing(pb: AnalysisProblem, i: int) -> tuple[bool, bool]:
        """Whether e_i is the edge the part lands on at θ_d = θ_max, and whether its tip
        slides off it (the landing mode on): a tip on the landing edge slides off it before
        θ_max (docs/model.md §3.5), so it must stay on the edge through θ_t, past which the
        Fall phase follows it."""
        on_landing_edge = is_landing(pb.part, pb.theta_d) and i == landing_edge(pb.part)
        return on_landing_edge, on_landing_edge and pb.options.landing

    @staticmethod
    def _left_facing(pb: AnalysisProblem, i: int) -> Reason | None:
        """Why e_i cannot push: it does not face the left jaw at θ = 0 or at θ_d."""
        part, theta_d = pb.part, pb.theta_d
        on_landing_edge, slides_off = Setup._landing(pb, i)
        if not _facing(part, i, 0.0, +1):
            words = " does not face the left jaw at θ = 0"
            return Reason.of_edge(Phase.SETUP, "not-facing", i, words, theta=0.0)
        if not slides_off and not _facing(part, i, theta_d, +1):
            words = (
                f" no longer faces the left jaw at θ_d = {math.degrees(theta_d):.2f}° "
                "(θ_d ≥ θ_max of the pushing edge"
                + (
                    "; the experimental landing mode, --landing, lets the tip slide off it)"
                    if on_landing_edge
                    else ")"
                )
            )
            return Reason.of_edge(Phase.SETUP, "stops-facing", i, words, theta=theta_d)
        return None

    @staticmethod
    def _on_edge(pb: AnalysisProblem, i: int) -> Reason | Intervals:
        """The heights that stay on e_i, ε from its vertices, while the part turns."""
        part, theta_d = pb.part, pb.theta_d
        _, slides_off = Setup._landing(pb, i)
        up_to = min(pb.theta_t, theta_d) if slides_off else theta_d
        n_theta = max(2, math.ceil(up_to / (pb.options.theta_step / 4)) + 1)
        on_edge = _edge_height_range(part, i, np.linspace(0.0, up_to, n_theta), pb.epsilon)
        if slides_off:  # above the table: the tip slides off the corner, not along the table
            on_edge = on_edge.intersect(Intervals.of((1e-6 * part.scale, math.inf)))
        if on_edge.empty:
            return Reason.of(
                Phase.SETUP,
                "off-edge",
                "no height of ",
                Edge(i),
                f" stays on the edge (ε = {pb.epsilon:g} from its vertices) "
                f"while the part turns to {'θ_t' if slides_off else 'θ_d'} = "
                f"{math.degrees(up_to):.2f}°",
                edges=(i,),
                theta=theta_d,
            )
        return on_edge


@dataclass(frozen=True)
class Pushing:
    """Condition 3: pushing at θ = 0 is safe — the part slides with the pushing margin,
    neither rolls early nor jams — for every sampled jaw friction at both ends of the
    table's range (the margin is smallest at μ_s,min for a low A′, the push limit at
    μ_s,max); then the z_A′ samples are spread over what is left (:func:`spread`)."""

    phase: ClassVar[Phase] = Phase.PUSHING

    def narrow(self, pb: AnalysisProblem, states: list[PairState]) -> None:
        # what pushing decides depends on e_i alone (its candidates came from Setup, per
        # e_i too): worked out once per e_i and shared by its pairs
        known: dict[tuple[int, Intervals], PairState] = {}
        for st in states:
            key = (st.i, st.candidates)
            if key not in known:
                self._narrow_one(pb, st)
                known[key] = st
                continue
            done = known[key]
            st.exclusions, st.z_aps = done.exclusions, list(done.z_aps)
            if done.result is not None:
                reason = done.result.reason
                assert reason is not None
                st.fail(reason, done.result.z_ap_candidates)
            else:
                st.candidates = done.candidates

    def _narrow_one(self, pb: AnalysisProblem, st: PairState) -> None:
        i, j, on_edge = st.i, st.j, st.candidates
        safe = on_edge
        exclusions = []
        tables = sorted({pb.mu_s_min, pb.mu_s_max})
        for mu_s, mu_t in ((ms, mt) for ms in tables for mt in pb.mus):
            s, fails = _pushing(pb, i, j, mu_s, mu_t)
            for name, where in fails.items():
                cut = safe.intersect(where)
                words = name
                if name == "no sliding" and pb.options.push_rear_share > 0:
                    words = (
                        "no sliding with the rear support carrying "
                        f"{pb.options.push_rear_share:.3g} of the weight"
                    )
                if not cut.empty:
                    exclusions.append(
                        Reason.of(
                            Phase.PUSHING,
                            name,
                            f"pushing: {words} at μ_s = {mu_s:.4g}, μ_t = {mu_t:.4g} "
                            f"for z_A′ in {cut}",
                            edges=(i,),
                            theta=0.0,
                            heights=(cut.lo, cut.hi),
                            friction=mu_t,
                        )
                    )
            safe = safe.intersect(s)
        st.exclusions = tuple(exclusions)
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
            st.fail(why, on_edge)
            return
        st.candidates = safe
        st.z_aps = spread(safe, pb.options.z_ap_samples)


def _pushing(
    pb: AnalysisProblem, i: int, j: int, mu_s: float, mu_t: float
) -> tuple[Intervals, dict[str, Intervals]]:
    """The pushing-safe set of e_i and its failures (the backend's ``pushing_safe``) at
    one table and jaw friction, remembered per e_i: every pair sharing e_i asks the same."""
    part, backend, memo = pb.part, pb.options.backend, pb.memo
    share = pb.options.push_rear_share
    key = ("push", backend, *memo.part_key(part), i, float(mu_s), float(mu_t), float(share))
    if key not in memo:
        pair = TipPair(part, i, j, mu_s, mu_t, rear_share=share)
        memo.remember(key, BACKENDS[backend].pushing_safe(pair))
    safe, fails = memo[key]
    return safe, dict(fails)


def spread(safe: Intervals, count: int) -> list[float]:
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


@dataclass(frozen=True)
class ToppleStart:
    """Condition 5 at θ = 0 alone: a toppling-tip height exists where the push begins.
    Cheap, and most heights fail here, before the fall's rest windows are worth scanning;
    the set found is the first sample of :class:`Toppling`'s grid."""

    phase: ClassVar[Phase] = Phase.TOPPLING

    def narrow(self, pb: AnalysisProblem, states: list[HeightState]) -> None:
        firsts = pb.feasible_many(
            np.zeros(len(states)), [s.z_ap for s in states], [s.q for s in states]
        )
        for st, (f, why) in zip(states, firsts, strict=True):
            st.per_theta, st.running = [f], f
            if f.empty:
                st.theta_f, st.theta_end = pb.theta_t, 0.0
                st.decide(f, why)


@dataclass(frozen=True)
class Fall:
    """Condition 4: θ_f, where the driven phase ends (N_A reaches 0; the largest over the
    friction corners and the sampled jaw frictions), and that the fall does not stop
    early: at every friction sampled whose own θ_f lies short of θ_d, no rest on {P, A′}
    between its θ_f and θ_d.  It also finds the table friction at which the final push is
    checked (``HeightState.push_friction``, docs/model.md §3.4): the largest at which the
    part leaves the toppling tip before θ_d — μ_s,max when it does there, by bisection on
    μ_s between the table corners when it does only at μ_s,min (θ_f grows with μ_s where
    the rest windows nest; in :meth:`finish`, for the heights that come through every
    phase: the others have no final push), none when it never does.

    For a pushing tip that slides off the landing edge (a landing, docs/model.md §3.5) the
    driven phase ends at θ_t instead, and the tip must ride the edge past it; no rest window
    applies (the jaws then lower the part) and the push is checked at μ_s,max."""

    bisections: ClassVar[int] = 8  # steps: the friction to 1/256 of the table range

    phase: ClassVar[Phase] = Phase.FALL

    def narrow(self, pb: AnalysisProblem, states: list[HeightState]) -> None:
        part, tips, mu_s_max, mus = pb.part, pb.tips, pb.mu_s_max, pb.mus
        corners = sorted({(ms, mt) for ms in (pb.mu_s_min, mu_s_max) for mt in (mus[0], mus[-1])})
        # and each sampled jaw friction at μ_s,max: where its own driven phase ends
        # (Toppling's rolling sets bind each one up to there)
        own = [(mu_s_max, mt) for mt in mus] if len(mus) > 1 else []
        every = corners + [c for c in own if c not in corners]
        limit = min(self._limit(pb), math.pi)
        corner_pairs = {
            (q, ms, mt): TipPair(part, *tips[q], ms, mt)
            for q in {st.q for st in states}
            for ms, mt in every
        }
        scanned: list[int] = []
        for n, st in enumerate(states):
            if not pb.lands_off(st.q):
                scanned.append(n)
                continue
            # a landing: the drive ends at θ_t (and its overtravel). Past it the part leaves
            # the toppling tip or rests on {P, A′}, and the jaws then open and lower it onto
            # its face from wherever it rests (docs/model.md §3.5), so no rest window is
            # scanned; driving on while the part rests ahead would push A′ under the
            # landing edge and turn the part back (the simulation: 15 of 18 generated
            # triangles' designs did so when the drive went on to θ_f). A′ must stay on
            # the edge up to θ_t.
            st.theta_f = st.theta_end = pb.theta_t
            on = pb.slide_off_start(st.q, st.z_ap)
            if on <= pb.theta_t:
                st.decide(Intervals(), self._slides_off_early(pb, st, on))
            else:  # it lands at every table friction and is pushed: μ_s,max is the worst
                st.push_friction = mu_s_max
        jobs = [
            (corner_pairs[states[n].q, ms, mt], states[n].z_ap) for n in scanned for ms, mt in every
        ]
        got = _rest_windows(pb, jobs, limit)
        theta_d = pb.theta_d
        for m, n in enumerate(scanned):
            st = states[n]
            found = dict(zip(every, got[m * len(every) : (m + 1) * len(every)], strict=True))
            if own:
                st.theta_f_mu = tuple(found[c].theta_f for c in own)
            st.theta_f = max(w.theta_f for w in found.values())
            st.theta_end = min(st.theta_f, theta_d)
            # at every friction sampled whose θ_f lies short of θ_d the part falls from
            # there (while the jaws still drive, where θ_f < θ_end): the fall must not stop
            # at a rest window before θ_d
            falling = [w for w in found.values() if w.theta_f < theta_d]
            if falling:
                early = min(w.next_rest for w in falling)
                start = min(w.theta_f for w in falling)
                if early < theta_d:
                    why = Reason.of(
                        Phase.FALL,
                        "fall-stops",
                        f"the fall from θ_f = {math.degrees(start):.2f}° stops early: "
                        f"the part can rest on P and A′ at θ = {math.degrees(early):.2f}° < θ_d",
                        edges=tips[st.q],
                        theta=early,
                        heights=(st.z_ap, st.z_ap),
                    )
                    st.decide(Intervals(), why)
                    continue
            falls = {ms for (ms, _), w in found.items() if w.theta_f < theta_d}
            if mu_s_max in falls:
                st.push_friction = mu_s_max
            elif falls:
                st.push_friction, st.push_between = mu_s_max, True

    @staticmethod
    def _slides_off_early(pb: AnalysisProblem, st: HeightState, theta: float) -> Reason:
        i, j = pb.tips[st.q]
        return Reason.of(
            Phase.FALL,
            "slides-off-early",
            "the pushing tip leaves ",
            Edge(i),
            f" over its far vertex at θ = {math.degrees(theta):.2f}°, before the centre of "
            f"mass passes over P (θ_t = {math.degrees(pb.theta_t):.2f}°)",
            edges=(i, j),
            theta=max(theta, 0.0),
            heights=(st.z_ap, st.z_ap),
        )

    @staticmethod
    def _limit(pb: AnalysisProblem) -> float:
        """How far the rest windows are scanned: 1° past max(θ_d, θ_t) (part of the memo's
        key, so the corners' scans and the bisection's share it)."""
        return max(pb.theta_d, pb.theta_t) + math.radians(1)

    def finish(self, pb: AnalysisProblem, states: list[HeightState]) -> None:
        """``push_friction`` by bisection for the decided heights with toppling-tip
        heights whose part leaves the toppling tip before θ_d only at μ_s,min."""
        todo = [
            st
            for st in states
            if st.push_between and st.result is not None and not st.result.z_a.empty
        ]
        self._bisect(pb, todo, self._limit(pb))
        for st in todo:
            if st.result is not None:
                st.result = dataclasses.replace(st.result, push_friction=st.push_friction)

    def _bisect(self, pb: AnalysisProblem, states: list[HeightState], limit: float) -> None:
        """``push_friction`` of the heights whose part leaves the toppling tip before θ_d
        at μ_s,min but not at μ_s,max: the least table friction found at which it no longer
        does, within 1/2^bisections of the range (the conservative side of the bisection:
        the final push's conditions only get harder with friction)."""
        if not states:
            return
        mts = sorted({pb.mus[0], pb.mus[-1]})
        lo = [pb.mu_s_min] * len(states)
        hi = [pb.mu_s_max] * len(states)
        for _ in range(self.bisections):
            mids = [0.5 * (a + b) for a, b in zip(lo, hi, strict=True)]
            jobs = [
                (TipPair(pb.part, *pb.tips[st.q], mid, mt), st.z_ap)
                for st, mid in zip(states, mids, strict=True)
                for mt in mts
            ]
            windows = _rest_windows(pb, jobs, min(limit, math.pi))
            for n, mid in enumerate(mids):
                mine = windows[n * len(mts) : (n + 1) * len(mts)]
                if any(w.theta_f < pb.theta_d for w in mine):
                    lo[n] = mid
                else:
                    hi[n] = mid
        for st, h in zip(states, hi, strict=True):
            st.push_friction = h


def _rest_windows(
    pb: AnalysisProblem, jobs: list[tuple[TipPair, float]], theta_hi: float
) -> list[RestWindows]:
    """``rest_windows_many`` with the answers of earlier jobs (same part, e_i, friction,
    z_A′, limit and step) reused; the others are computed in one batched call per pushing
    edge (jobs asked twice, by pairs sharing e_i, once)."""
    options, memo = pb.options, pb.memo
    rest_fn = BACKENDS[options.backend].rest_possible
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
    todo: dict[int, dict[tuple[Any, ...], tuple[TipPair, float]]] = {}  # e_i -> {key: job}
    for k, job in zip(keys, jobs, strict=True):
        if k not in known:
            todo.setdefault(job[0].i, {}).setdefault(k, job)
    for group in todo.values():
        fresh = rest_windows_many(list(group.values()), theta_hi, options.rest_step, rest_fn)
        for k, w in zip(group, fresh, strict=True):
            known[k] = memo.remember(k, w)
    return [known[k] for k in keys]


@dataclass(frozen=True)
class Toppling:
    """Condition 5 over the driven phase: for each θ in the sampled [0, θ_end) (up to
    θ_f − 1e-6 rad, where N_A reaches 0, or to θ_d itself when θ_d < θ_f), z_A on e_j with
    ε clearance, in the rolling set for every sampled μ_t (at μ_s,max), outside the wedge
    set and outside the pinch set (at μ_s,max, μ_t,max); the grid is evaluated in blocks
    of angles and then zoomed on the angles that bind the set's ends (:func:`refine`)."""

    phase: ClassVar[Phase] = Phase.TOPPLING

    def narrow(self, pb: AnalysisProblem, states: list[HeightState]) -> None:
        # θ = 0, always the first sample, is ToppleStart's when it ran before
        done = {len(st.per_theta) for st in states}
        if len(done) != 1 or done - {0, 1}:
            raise AssertionError(f"the heights come with {sorted(done)} angles decided")
        start = done.pop()
        kept = [(st.per_theta[:start], st.running) for st in states]
        self._walk_grid(
            pb, states, start, self._per_friction_ends(pb, states, pb.feasible_many), _GRID_BLOCKS
        )
        if not pb.options.handover:
            return
        # no height stays on e_j alone: let the tip hand over along the right chain
        retry = [
            (st, first)
            for st, first in zip(states, kept, strict=True)
            if st.result is not None
            and st.result.z_a.empty
            and st.result.reason is not None
            and st.result.reason.what == "no-common-height"
            and self._may_leave_e_j(pb, st, first[0])
        ]
        if not retry:
            return
        single = {id(st): st.result for st, _ in retry}
        again = []
        for st, (per_theta, running) in retry:
            st.result, st.per_theta, st.running, st.handover = None, list(per_theta), running, True
            again.append(st)
        self._walk_grid(
            pb, again, start, self._per_friction_ends(pb, again, pb.handover_many), _HANDOVER_BLOCKS
        )
        for st in again:
            if st.result is None or st.result.z_a.empty:  # the first diagnosis stands
                st.handover = False
                st.result = single[id(st)]

    @staticmethod
    def _may_leave_e_j(pb: AnalysisProblem, st: HeightState, start: list[Intervals]) -> bool:
        """Whether a hand-over can change a height that failed on e_j: only if some height
        it started with (the set at θ = 0) leaves e_j's ε range before the angle where it
        failed.  While every starting height is still on e_j, a height of the hand-over's
        union is on e_j alone (another edge spans it only within ε of a vertex), so the
        union gives the single edge's answer there and the walk would fail at the same
        angle; skipping it changes no answer."""
        why = st.result.reason if st.result is not None else None
        if not start or why is None or why.theta is None:
            return True
        first = start[0]
        if first.empty:
            return False
        j = pb.tips[st.q][1]
        thetas = np.linspace(0.0, why.theta, max(2, math.ceil(why.theta / math.radians(0.25)) + 1))
        _, lo, hi = edge_states(pb.part, j, thetas, pb.epsilon)
        return bool(first.lo < lo.max() - 1e-12 or first.hi > hi.min() + 1e-12)

    def _walk_grid(
        self,
        pb: AnalysisProblem,
        states: list[HeightState],
        start: int,
        feasible_many: Callable[..., list[tuple[Intervals, Reason | None]]],
        blocks: tuple[int, ...],
    ) -> None:
        """The running intersection over the grid's angles from ``start`` on, in blocks
        of ``blocks`` angles, then the zoom on the binding angles; decides every state."""
        grids = {n: self._grid(pb, st) for n, st in enumerate(states)}
        alive = {n: st for n, st in enumerate(states)}
        for size in blocks:
            order = [n for n in alive if start < len(grids[n])]
            if not order:
                break
            parts = [grids[n][start : start + size] for n in order]
            thetas = np.concatenate(parts)
            zs = np.concatenate(
                [np.full(len(t), alive[n].z_ap) for n, t in zip(order, parts, strict=True)]
            )
            groups = np.concatenate([np.full(len(t), n) for n, t in zip(order, parts, strict=True)])
            which = np.asarray([states[n].q for n in groups], dtype=np.intp)
            flat = feasible_many(thetas, zs, which, groups)
            pos = 0
            for n, part_thetas in zip(order, parts, strict=True):
                st = alive[n]
                for th, (f, why) in zip(
                    part_thetas, flat[pos : pos + len(part_thetas)], strict=True
                ):
                    st.per_theta.append(f)
                    st.running = st.running.intersect(f)
                    if st.running.empty:
                        st.decide(st.running, why or self._no_common_height(pb, st, float(th)))
                        del alive[n]
                        break
                pos += len(part_thetas)
            start += size
        zoom = {n: (grids[n], st.per_theta, st.running) for n, st in alive.items()}
        refined = (
            refine(zoom, [st.z_ap for st in states], [st.q for st in states], feasible_many)
            if pb.options.refine
            else {n: r for n, (_, _, r) in zoom.items()}
        )
        for n, running in refined.items():
            st = alive[n]
            reason = (
                None
                if not running.empty
                else Reason.of(
                    Phase.TOPPLING,
                    "refined-away",
                    "refinement between samples closed the gap",
                    edges=pb.tips[st.q],
                )
            )
            st.decide(running, reason)

    @staticmethod
    def _per_friction_ends(
        pb: AnalysisProblem,
        states: list[HeightState],
        base: Callable[..., list[tuple[Intervals, Reason | None]]],
    ) -> Callable[..., list[tuple[Intervals, Reason | None]]]:
        """``pb.feasible_many`` in which each sampled jaw friction's rolling set binds up
        to that friction's own θ_f (``HeightState.theta_f_mu``): past it the part leaves
        the toppling tip and falls at that friction, while the jaws drive on to the
        largest θ_f (docs/model.md §3.2).  Unchanged with one jaw friction."""
        ends = {
            (st.q, st.z_ap): np.asarray(st.theta_f_mu) - 0.5 * _THETA_F_GAP
            for st in states
            if st.theta_f_mu is not None
        }
        if not ends:
            return base
        free = np.full(len(pb.mus), math.inf)

        def many(
            thetas: Any, zs: Any, which: Any, groups: Any = None
        ) -> list[tuple[Intervals, Reason | None]]:
            until = np.array(
                [ends.get((int(q), float(z)), free) for q, z in zip(which, zs, strict=True)]
            ).reshape(len(zs), len(pb.mus))
            return base(thetas, zs, which, groups, until=until)

        return many

    @staticmethod
    def _grid(pb: AnalysisProblem, st: HeightState) -> NDArray[np.float64]:
        """The driven phase's angles: [0, θ_f) — at θ_f itself N_A reaches 0 and the mode
        changes, so the last sample sits just short of it (θ_d itself when θ_d < θ_f) —
        every ``theta_step``, and θ_t."""
        th_f, th_end = st.theta_f, st.theta_end
        if th_f is None or th_end is None:
            raise AssertionError("Toppling needs a phase before it that finds θ_f (Fall)")
        top = th_end - _THETA_F_GAP if th_f <= pb.theta_d else th_end
        return np.unique(
            np.concatenate(
                [
                    np.linspace(0.0, top, max(2, math.ceil(top / pb.options.theta_step) + 1)),
                    [th for th in (pb.theta_t,) if 0 < th < top],
                ]
            )
        )

    @staticmethod
    def _no_common_height(pb: AnalysisProblem, st: HeightState, theta: float) -> Reason:
        i, j = pb.tips[st.q]
        return Reason.of(
            Phase.TOPPLING,
            "no-common-height",
            "no height of ",
            Edge(j),
            f" works at all angles up to θ = {math.degrees(theta):.2f}°",
            edges=(i, j),
            theta=theta,
            heights=(st.z_ap, st.z_ap),
        )


def _walk(phases: Sequence[Any], pb: AnalysisProblem, states: Sequence[Any]) -> None:
    """Each phase in turn narrows the states it has not decided yet."""
    for phase in phases:
        alive = [st for st in states if st.result is None]
        if not alive:
            return
        phase.narrow(pb, alive)


@dataclass(frozen=True)
class PhaseSequence:
    """The phases the analysis walks, in order (see the module docstring)."""

    pair_phases: tuple[PairPhase, ...]
    height_phases: tuple[HeightPhase, ...]

    def heights(self, pb: AnalysisProblem, items: list[tuple[int, float]]) -> list[HeightSample]:
        """The height phases for (index into ``pb.tips``, z_A′) ``items``, in lockstep."""
        states = [HeightState(q, z) for q, z in items]
        _walk(self.height_phases, pb, states)
        for phase in self.height_phases:  # what a phase finds for the heights that came through
            finish = getattr(phase, "finish", None)
            if finish is not None:
                finish(pb, states)
        missing = [st for st in states if st.result is None]
        if missing:
            raise AssertionError(f"the height phases left {len(missing)} heights undecided")
        return [st.result for st in states if st.result is not None]

    def pairs(self, pb: AnalysisProblem) -> list[PairFeasibility]:
        """Every tip pair of ``pb``: the pair phases, then the height phases for the
        z_A′ samples of the pairs still alive; a pair whose every sample fails gets its
        first sample's reason."""
        states = [PairState(q, i, j) for q, (i, j) in enumerate(pb.tips)]
        _walk(self.pair_phases, pb, states)
        pending = [st for st in states if st.result is None]
        items = [(st.q, z) for st in pending for z in st.z_aps]
        samples = self.heights(pb, items) if items else []
        pos = 0
        for st in pending:
            mine = tuple(samples[pos : pos + len(st.z_aps)])
            pos += len(st.z_aps)
            reason = None if any(not s.z_a.empty for s in mine) else mine[0].reason
            st.result = PairFeasibility(st.i, st.j, st.candidates, mine, reason, st.exclusions)
        return [st.result for st in states if st.result is not None]


DEFAULT_SEQUENCE = PhaseSequence(
    pair_phases=(Setup(), Pushing()),
    height_phases=(ToppleStart(), Fall(), Toppling()),
)
"""The paper's closing: set-up, pushing, toppling, fall (the jaws' phases follow)."""
