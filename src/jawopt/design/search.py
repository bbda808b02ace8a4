"""The tip-choice search of one tip pair, and its bounds (docs/model.md §7).

A *tip choice* is a pushing-tip sample z_A′ of a feasible pair with a toppling-tip height
z_A inside one of its feasible spans.  For each choice the jaws' motion is sampled, both
jaws' candidate segments are listed and each jaw's k heaviest profiles carrying the tip
modules are found (:class:`TipSetup`); its profiles are then paired
(:func:`jawopt.design.grasp.pair_profiles`).  Choices are set up and paired best bound
first, and only while a bound can still beat the ``top``-th design found: the designs and
reasons are those of setting every choice up first (tested).

:class:`SearchContext` holds what one design_jaws call shares (the instance, the
analysis, the resolved options, the caches); :class:`PairSearch` one pair's search and
its left jaws, which depend on z_A′ alone.
"""

from __future__ import annotations

import dataclasses
import heapq
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from jawopt.design.graph import Profile, best_profiles
from jawopt.design.grasp import Candidate, GraspCache, left_plate_room, pair_profiles
from jawopt.design.motion import JawMotion, jaw_motion
from jawopt.design.options import ResolvedOptions
from jawopt.design.schedule import DEFAULT_SCHEDULE, ClosingSchedule
from jawopt.design.segments import (
    REFINE,
    CandidateSegment,
    JawCandidates,
    Module,
    TipModule,
    vertex_tracks,
)
from jawopt.design.slices import part_right_extent, part_slices
from jawopt.geometry.transforms import rotate_many
from jawopt.instance import Instance
from jawopt.mechanics.analysis import ToppleReport
from jawopt.mechanics.contacts import edge_at
from jawopt.mechanics.feasible import HeightSample, PairFeasibility
from jawopt.mechanics.landing import is_landing, landing_edge, slide_off_angles
from jawopt.mechanics.reasons import Edge, Phase, Reason
from jawopt.part import Part

__all__ = [
    "JawCache",
    "LeftJaw",
    "PairSearch",
    "PassingProfiles",
    "SearchContext",
    "TipChoice",
    "TipSetup",
    "tip_choices",
]

_NO_PROFILE = Reason.of(Phase.JAWS, "manufacturing", "no jaw profile fits the manufacturing limits")

TipChoice = tuple[HeightSample, float, tuple[float, float]]
"""(z_A′ sample, z_A, the feasible z_A span it lies in)."""


def tip_choices(pair: PairFeasibility, margin: float, grid: int = 8) -> list[TipChoice]:
    """The tip heights a pair's designs are built from.

    A may sit anywhere at least ``margin`` inside a feasible z_A span; the contact length
    is not monotone in z_A (the right jaw's path over the motion moves with it), so every
    feasible z_A′ sample's spans at least 2·margin wide are searched on ``grid`` heights
    from lo + margin to hi − margin, plus the centre.  When no span is that wide, only the
    widest span's centre is tried (its designs rank after those within the margin).
    """
    spans = [(s, span) for s in pair.samples for span in s.z_a]
    if not spans:
        return []
    wide = [(s, sp) for s, sp in spans if sp[1] - sp[0] >= 2 * margin]
    if not wide:
        s, sp = max(spans, key=lambda t: (round(t[1][1] - t[1][0], 12), -t[0].z_ap))
        return [(s, 0.5 * (sp[0] + sp[1]), sp)]
    out: list[TipChoice] = []
    seen = set()
    for s, (lo, hi) in wide:
        zs = [*np.linspace(lo + margin, hi - margin, max(grid, 1)), 0.5 * (lo + hi)]
        for z in zs:
            key = (s.z_ap, round(float(z), 12))
            if key not in seen:
                seen.add(key)
                out.append((s, float(z), (lo, hi)))
    return out


class JawCache:
    """The jaws' motions and the part's vertex tracks, kept for one design_jaws call."""

    def __init__(
        self,
        part: Part,
        theta_d: float,
        schedule: ClosingSchedule = DEFAULT_SCHEDULE,
        epsilon: float = 0.0,
        clearance: float = 0.0,
        landing: bool = False,
    ) -> None:
        self.part, self.theta_d, self.schedule = part, theta_d, schedule
        self.epsilon, self.clearance = epsilon, clearance
        # the landing mode (FeasibilityOptions.landing) at the next stable pose
        self.landing = landing and is_landing(part, theta_d)
        self._motions: dict[tuple[Any, ...], JawMotion] = {}
        self._vertices: dict[bytes, NDArray[np.float64]] = {}

    def motion(self, pair: PairFeasibility, sample: HeightSample, z_a: float) -> JawMotion:
        """:func:`jaw_motion` of a tip choice (a z_A′ sample's left jaw and its first tip
        choice ask for the same one; 708 asks on 16 generated 10-gons, 475 distinct)."""
        key = (pair.i, pair.j, sample.z_ap, z_a, sample.theta_end, sample.handover)
        if key not in self._motions:
            # a pushing tip on the landing edge slides off it, and the jaws open to lower
            # the part onto its face (docs/model.md §3.5)
            off = self.slide_off(pair.i, sample.z_ap)
            self._motions[key] = jaw_motion(
                self.part,
                pair.i,
                pair.j,
                sample.z_ap,
                z_a,
                sample.theta_end,
                self.theta_d,
                schedule=self.schedule if off is None else self.schedule.landing(),
                handover=sample.handover,
                slide_off=off,
            )
        return self._motions[key]

    def slide_off(self, i: int, z_ap: float) -> tuple[float, float, float] | None:
        """(θ_on, θ_off, clearance) when a pushing tip at z_A′ on e_i slides off the
        landing edge (the landing mode at θ_d = θ_max, e_i that edge), else None
        (:func:`jaw_motion`)."""
        if not (self.landing and i == landing_edge(self.part)):
            return None
        return (*slide_off_angles(self.part, z_ap, self.epsilon), self.clearance)

    def vertices(self, motion: JawMotion) -> NDArray[np.float64] | None:
        """The part's vertices over the refined angles of a motion with these angles
        (:func:`jawopt.design.segments.vertex_tracks`; they depend on the angles alone),
        when known: the left jaws of a pair's z_A′ samples and tip choices mostly share
        their angles (on 16 generated 10-gons 199 jaws had 35 distinct grids)."""
        return self._vertices.get(motion.thetas.tobytes())

    def left_jaw(
        self,
        motion: JawMotion,
        epsilon: float,
        min_h: float,
        clearance: float = 0.0,
        x_final: float | None = None,
    ) -> JawCandidates:
        """The left :class:`JawCandidates` of a motion (in its final position ``x_final``,
        by default the motion's last), on the vertex tracks kept for its angles."""
        x_left = float(motion.x_left[-1]) if x_final is None else x_final
        jaw = JawCandidates(
            self.part,
            motion,
            self.theta_d,
            epsilon,
            -1,
            x_left,
            min_h,
            self.vertices(motion),
            clearance,
        )
        self._vertices.setdefault(motion.thetas.tobytes(), jaw.vertices)
        return jaw


def _free_fall(part: Part, motion: JawMotion) -> JawMotion | None:
    """The motion with the right jaw where it can be, in the pivot frame, when the part
    leaves A′ on a slippery table and falls with its centre of mass keeping its x (P
    sliding under it), instead of A′ kept on e_i; None without a fall.

    Such a part can leave the toppling tip as soon as θ_end (θ_f), while the jaws still
    drive on to the motion's stop (the schedule's overtravel): from θ_end on, the right
    jaw is taken at the closest it comes, as if the whole closing left to the stop (the
    separation's drop from θ_end to θ_stop, the left jaw's share included) were its own,
    at rest in the world against the falling part's fixed COM."""
    after = motion.thetas > motion.theta_end + 1e-12
    if not after.any():
        return None
    start = int(np.flatnonzero(after)[0]) - 1
    stop = int(np.searchsorted(motion.thetas, motion.theta_stop + 1e-12)) - 1
    sep = motion.x_right - motion.x_left
    closing = max(0.0, float(sep[start] - sep[stop]))
    com_x = rotate_many(np.asarray(part.com, dtype=float), motion.thetas)[:, 0]
    x_right = motion.x_right.copy()
    x_right[after] = motion.x_right[start] - closing + (com_x[after] - com_x[start])
    held = motion.right_contact
    if held is not None:  # the right jaw holds the tip only up to θ_end here
        held = (*held[:3], min(held[3], float(motion.thetas[start])))
    return dataclasses.replace(motion, x_right=x_right, right_contact=held)


@dataclass(frozen=True)
class SearchContext:
    """What one design_jaws call shares across its tip pairs."""

    instance: Instance
    report: ToppleReport
    options: ResolvedOptions
    top: int
    jaws: JawCache
    grasps: GraspCache

    @classmethod
    def create(
        cls,
        instance: Instance,
        report: ToppleReport,
        options: ResolvedOptions,
        top: int,
        closure: str,
        schedule: ClosingSchedule = DEFAULT_SCHEDULE,
    ) -> SearchContext:
        part, theta_d = report.part, report.theta_d
        return cls(
            instance,
            report,
            options,
            top,
            JawCache(
                part,
                theta_d,
                schedule,
                instance.epsilon,
                options.clearance,
                options.feasibility.landing,
            ),
            GraspCache(
                part,
                theta_d,
                instance.friction,
                closure,
                options.lean_safety,
                options.table_fixture,
            ),
        )

    @property
    def part(self) -> Part:
        return self.report.part

    @property
    def theta_d(self) -> float:
        return self.report.theta_d


class PassingProfiles:
    """The left jaw's profiles that pass the final push, in their order, each push decided
    only when that far down the list is asked for: the pairing of profiles stops after a
    few, and most of the k best are never paired (on 16 generated 10-gons 112 left
    profiles were paired; deciding every push took 514 pushes, this 296).  Indexing is
    that of the filtered list, so the pairing explores the same pairs in the same order."""

    def __init__(
        self, profiles: Sequence[Profile], final_push: Callable[[Profile], Reason | None]
    ) -> None:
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


@dataclass(frozen=True)
class LeftJaw:
    """The left jaw of one z_A′ sample: its k best profiles that carry the pushing module
    and pass the final push (None, and ``why``, when there are none), and the part's
    vertices over the motion's refined angles."""

    profiles: PassingProfiles | None
    why: Reason | None
    vertices: NDArray[np.float64]

    @property
    def best_length(self) -> float:
        """The best passing profile's contact length (−inf when there is none)."""
        return self.profiles[0].length if self.profiles is not None else -math.inf


# a tip choice's frame: (motion, x_left, x_right, whether the toppling tip is flush on e_j)
_Frame = tuple[JawMotion, float, float, bool]


@dataclass(frozen=True)
class TipSetup:
    """One tip choice, set up: everything a design needs but the pairing of profiles."""

    report: ToppleReport
    pair: PairFeasibility
    sample: HeightSample
    z_a: float
    span: tuple[float, float]
    motion: JawMotion
    x_final: tuple[float, float]
    tip_kind: str
    tip_z_lo: float
    left_profiles: PassingProfiles
    right_profiles: list[Profile]
    plate_gap: float
    vertices: NDArray[np.float64]  # the part's vertices over the motion's refined angles
    module_clearance: float = 0.0  # the dedicated tip module's set-back face clears by it

    @property
    def bound(self) -> float:
        return self.left_profiles[0].length + self.right_profiles[0].length


@dataclass
class PairSearch:
    """The search of one feasible tip pair; ``lefts`` keeps the left jaw per z_A′ sample
    (:class:`LeftJaw`) across the passes over the pair."""

    ctx: SearchContext
    pair: PairFeasibility
    lefts: dict[float, LeftJaw] = field(default_factory=dict)
    # the left jaw's final position per motion (:meth:`_left_final`), by the motion's id:
    # the JawCache keeps every motion alive for the call, and the left jaw's bound, set-up
    # and each tip choice's frame ask for the same one
    _finals: dict[int, float | Reason | None] = field(default_factory=dict, repr=False)

    def designs(self, grid: int | None = None) -> tuple[list[Candidate], Reason | None]:
        """Designs of the pair: tip choices are set up and paired in order of their
        bound — the sum of their two best profiles — until the next bound cannot beat the
        ``top``-th design found.  A choice is set up only when an upper bound of its bound
        says it may matter (see :meth:`tip_bound`, :meth:`best_samples`).

        ``grid`` = 1 is the first pass: the spans' centres on the two best z_A′ samples,
        and the widest span; otherwise the toppling-tip grid of ``options.tip_grid``
        heights on those two samples, centres left out (the first pass tried them).
        Returns the candidates and, when there are none, why."""
        opts = self.ctx.options
        choices = tip_choices(self.pair, opts.tip_margin, opts.tip_grid if grid is None else grid)
        # the left jaw depends on z_A′ alone: rank the samples by their best left profile
        # and search the toppling tip's grid on the two best, the spans' centres elsewhere
        searched = self.best_samples(choices)
        widest = max(choices, key=lambda c: (round(c[2][1] - c[2][0], 12), -c[0].z_ap))
        if grid == 1 and widest[0].z_ap not in self.lefts:  # with its first choice's motion
            first = next(c for c in choices if c[0].z_ap == widest[0].z_ap)
            self.set_left(first[0], first[1])
        todo = []
        for sample, z_a, span in choices:
            centre = math.isclose(z_a, 0.5 * (span[0] + span[1]))
            if grid == 1:
                if not centre or (sample.z_ap not in searched and (sample, z_a, span) != widest):
                    continue
            elif sample.z_ap not in searched or centre:
                continue
            todo.append((sample, z_a, span))
        return self._best_first(todo)

    def _best_first(self, todo: list[TipChoice]) -> tuple[list[Candidate], Reason | None]:
        """Tip choices finished best bound first until the next bound cannot beat the
        top-th design.  A choice is set up (its right jaw's candidate segments refined
        between the motion's samples, its profiles found) only when it reaches the front
        with an upper bound of its own — the left jaw's best passing profile plus every
        right candidate segment clear at the motion's samples — so the order, the designs
        and the reasons are those of setting every choice up first."""
        top = self.ctx.top
        heap: list[tuple[float, int, TipSetup | None]] = []
        prepared = {}
        for n, (sample, z_a, _) in enumerate(todo):
            bound, prepared[n] = self.tip_bound(sample, z_a)
            heap.append((-bound, n, None))
        heapq.heapify(heap)
        found: list[Candidate] = []
        failed: dict[int, Reason] = {}
        finish_why: Reason | None = None
        while heap:
            neg_bound, n, st = heapq.heappop(heap)
            if len(found) >= top:
                kth = sorted((c.design.objective for c in found), reverse=True)[top - 1]
                if -neg_bound < kth * (1 - 1e-9):
                    break
            if st is None:
                setup, reason = self.tip_setup(*todo[n], prepared.pop(n))
                if setup is None:
                    # tip_setup says why exactly when it sets nothing up (a left jaw
                    # without profiles says why: see left_setup)
                    assert reason is not None
                    failed[n] = reason
                else:
                    heapq.heappush(heap, (-setup.bound, n, setup))
                continue
            more, reason = pair_profiles(st, top, self.ctx.grasps)
            found += more
            finish_why = finish_why or reason
        # with no design every choice was set up: the reason is the first choice's that
        # failed to set up, else the first finished choice's
        why = failed[min(failed)] if failed else finish_why
        return found, (None if found else why)

    def best_samples(self, choices: list[TipChoice]) -> set[float]:
        """The two z_A′ samples with the longest best left profile (failures last; ties to
        the first in ``choices``), setting the left jaw up only for the samples that could
        be among them: each sample's bound — the total length of its left candidate
        segments clear at the motion's samples — is an upper bound on its best profile
        (the pushing module is a part of one such segment), so the samples are set up best
        bound first until no bound left can beat the second."""
        first: dict[float, tuple[HeightSample, float]] = {}  # z_A′ -> its first choice
        for sample, z_a, _ in choices:
            first.setdefault(sample.z_ap, (sample, z_a))
        order = {z: n for n, z in enumerate(first)}
        prepared = {z: self.left_bound(*first[z]) for z in first if z not in self.lefts}

        def key(z: float) -> tuple[float, int]:
            return (-self.lefts[z].best_length, order[z])

        while True:
            known = sorted((z for z in first if z in self.lefts), key=key)
            second = key(known[1]) if len(known) >= 2 else None
            open_ = [
                (-prepared[z][0], order[z], z)
                for z in first
                if z not in self.lefts and (second is None or (-prepared[z][0], order[z]) < second)
            ]
            if not open_:
                return set(known[:2])
            z = min(open_)[2]
            self.set_left(*first[z], prepared[z][1])

    def left_bound(
        self, sample: HeightSample, z_a: float
    ) -> tuple[float, tuple[JawMotion, JawCandidates | None]]:
        """(An upper bound on the sample's best left profile, (motion, left jaw)): the
        total length of the left candidate segments clear at the motion's samples."""
        ctx = self.ctx
        motion = ctx.jaws.motion(self.pair, sample, z_a)
        x_final = self._left_final(motion, sample.z_ap)
        if isinstance(x_final, Reason):  # left_setup says why
            return math.inf, (motion, None)
        left_jaw = ctx.jaws.left_jaw(
            motion,
            ctx.instance.epsilon,
            ctx.options.min_module_height,
            ctx.options.module_clearance,
            x_final,
        )
        if motion.slide_off is not None:  # the required module is a tip module, no face
            bound = math.fsum(s.length for s in left_jaw.at_samples()) * (1 + 1e-9)
            return bound + 1e-6 * ctx.part.scale, (motion, left_jaw)
        return _segments_bound(left_jaw, ctx.part, self.pair.i, ctx.theta_d), (motion, left_jaw)

    def _left_final(self, motion: JawMotion, z_ap: float) -> float | Reason | None:
        """The left jaw's position in the final grasp: None for the motion's last (the
        pushing module closes onto e_i at θ_d); for a pushing tip that slides off the
        landing edge, its dedicated module standing the clearance off the landed part at
        z_A′ — or why the landing fails there: the part's side, dropping past the tip,
        would run into it, or the tip ends inside the clearance (docs/model.md §3.5)."""
        if motion.slide_off is None:
            return None
        if id(motion) not in self._finals:
            self._finals[id(motion)] = self._landed_final(motion, motion.slide_off, z_ap)
        return self._finals[id(motion)]

    def _landed_final(self, motion: JawMotion, off: float, z_ap: float) -> float | Reason:
        """:meth:`_left_final` of a landing's motion (θ_off ``off``), computed."""
        ctx = self.ctx
        part, scale = ctx.part, ctx.part.scale
        past = motion.thetas > off
        thetas = np.concatenate([motion.thetas[past], [ctx.theta_d]])
        x_min, _ = part_slices(part, thetas, [z_ap])
        jaw = np.concatenate([motion.x_left[past], [motion.x_left[-1]]])
        if np.any(x_min[:, 0] < jaw - 1e-9 * scale):
            k = int(np.flatnonzero(x_min[:, 0] < jaw - 1e-9 * scale)[0])
            return Reason.of(
                Phase.JAWS,
                "lands-on-tip",
                "the part's side runs into the pushing tip as the part drops onto its face "
                f"(θ = {math.degrees(float(thetas[k])):.2f}°)",
                edges=(self.pair.i,),
                theta=float(thetas[k]),
                heights=(z_ap, z_ap),
            )
        side = float(x_min[-1, 0])
        if not math.isfinite(side):  # A′ above the landed part: its leftmost point
            side = float(rotate_many(part.vertices, [ctx.theta_d])[0][:, 0].min())
        x_final = side - ctx.options.clearance
        if x_final < float(motion.x_left[-1]) - 1e-12 * scale:
            return Reason.of(
                Phase.JAWS,
                "tip-in-clearance",
                "the pushing tip ends inside the clearance of the landed part in the final "
                "grasp (the left jaw would have to back away)",
                edges=(self.pair.i,),
                theta=ctx.theta_d,
                heights=(z_ap, z_ap),
            )
        return x_final

    def set_left(
        self,
        sample: HeightSample,
        z_a: float,
        prepared: tuple[JawMotion, JawCandidates | None] | None = None,
    ) -> None:
        """Set the left jaw of a sample up into :attr:`lefts` (see :meth:`left_setup`),
        with the motion of the tip choice (sample, z_A) — or ``prepared``, (motion, left
        jaw or None), as :meth:`left_bound` or a tip choice's frame computed them."""
        if prepared is None:
            motion, left_jaw = self.ctx.jaws.motion(self.pair, sample, z_a), None
        else:
            motion, left_jaw = prepared
        self.lefts[sample.z_ap] = self.left_setup(
            motion, sample.z_ap, left_jaw, sample.push_friction
        )

    def left_setup(
        self,
        motion: JawMotion,
        z_ap: float,
        left_jaw: JawCandidates | None = None,
        push_friction: float | None = None,
    ) -> LeftJaw:
        """The left jaw's k best profiles that carry the pushing module and pass the final
        push (at the table friction ``push_friction``, the sample's: None when nothing
        pushes the part along the table alone), or why there are none; with the part's
        vertices over the motion's angles.  ``left_jaw``: the left :class:`JawCandidates`
        of this motion, when already built."""
        ctx, pair, opts = self.ctx, self.pair, self.ctx.options
        part, theta_d, scale = ctx.part, ctx.theta_d, ctx.part.scale
        if left_jaw is None:  # (one passed in was built at its valid final position)
            x_final = self._left_final(motion, z_ap)
            if isinstance(x_final, Reason):
                vertices = ctx.jaws.vertices(motion)
                if vertices is None:
                    vertices = vertex_tracks(part, motion, -1)[2]
                return LeftJaw(None, x_final, vertices)
            left_jaw = ctx.jaws.left_jaw(
                motion,
                ctx.instance.epsilon,
                opts.min_module_height,
                opts.module_clearance,
                x_final,
            )
        vertices = left_jaw.vertices
        if motion.slide_off is not None:  # a dedicated pushing-tip module: A′ its corner
            tip = TipModule("L", z_ap, z_ap + opts.tip_module_height)
            return self._left_profiles(left_jaw.refined(), tip, push_friction, vertices)

        def pushing_module(segments: list[CandidateSegment]) -> CandidateSegment | None:
            return next(
                (
                    s
                    for s in segments
                    if s.edge == pair.i and s.z_lo - 1e-9 * scale <= z_ap <= s.z_hi
                ),
                None,
            )

        # each true segment lies inside one clear at the motion's samples: when none of
        # those carries the pushing module, no true one does (and nothing needs refining)
        a_mod = pushing_module(left_jaw.at_samples())
        if a_mod is not None:
            lefts = left_jaw.refined()
            a_mod = pushing_module(lefts)
        if a_mod is None:
            why = Reason.of(
                Phase.JAWS,
                "no-pushing-module",
                "the pushing module cannot be flush on ",
                Edge(pair.i),
                " at z_A′",
                edges=(pair.i,),
                heights=(z_ap, z_ap),
            )
            return LeftJaw(None, why, vertices)
        sin_i = abs(edge_at(part, pair.i, theta_d).direction[1])
        a_mod = CandidateSegment("L", pair.i, z_ap, a_mod.z_hi, (a_mod.z_hi - z_ap) / sin_i)
        return self._left_profiles(lefts, a_mod, push_friction, vertices)

    def _left_profiles(
        self,
        lefts: list[CandidateSegment],
        a_mod: Module,
        push_friction: float | None,
        vertices: NDArray[np.float64],
    ) -> LeftJaw:
        """The left jaw's k best profiles carrying the pushing module ``a_mod`` that pass
        the final push (:meth:`left_setup`)."""
        ctx = self.ctx
        profiles = self._profiles(lefts, a_mod)
        if not profiles:
            return LeftJaw(None, _NO_PROFILE, vertices)

        def push(profile: Profile) -> Reason | None:
            return ctx.grasps.final_push(profile, push_friction)

        passing = PassingProfiles(profiles, push)
        if not passing.has(0):
            return LeftJaw(None, push(profiles[0]), vertices)
        return LeftJaw(passing, None, vertices)

    def _profiles(self, segments: list[CandidateSegment], required: Module) -> list[Profile]:
        """A jaw's k best profiles that carry its tip's module, within the manufacturing
        limits (:func:`jawopt.design.graph.best_profiles`)."""
        opts = self.ctx.options
        return best_profiles(
            segments,
            required=[required],
            min_gap=opts.min_gap,
            max_modules=opts.max_modules,
            k=opts.profiles_per_jaw,
        )

    def tip_frame(self, sample: HeightSample, z_a: float) -> _Frame | Reason:
        """The jaw motion of one tip choice and both jaws' final positions, (motion,
        x_left, x_right, whether the toppling tip is flush on e_j) — or why it fails."""
        ctx = self.ctx
        part, theta_d, scale = ctx.part, ctx.theta_d, ctx.part.scale
        motion = ctx.jaws.motion(self.pair, sample, z_a)
        # the left jaw ends where the motion leaves it — or, for a landing, where its
        # pushing tip stands the clearance off the landed part (the position its
        # candidate segments were cut for)
        left_final = self._left_final(motion, sample.z_ap)
        if isinstance(left_final, Reason):
            return left_final
        x_left = float(motion.x_left[-1]) if left_final is None else left_final
        lo_j, hi_j = edge_at(part, self.pair.j, theta_d).heights(ctx.instance.epsilon)
        flush_tip = sample.theta_f >= theta_d - 1e-12 and lo_j <= z_a <= hi_j
        if flush_tip:
            return motion, x_left, float(motion.x_right[-1]), True
        x_max = float(part_right_extent(part, [theta_d], [z_a])[0, 0])
        clearance = ctx.options.clearance
        if math.isfinite(x_max):
            x_right = x_max + clearance
        else:
            # the tip above (or below) the part at θ_d: the right jaw closes a part size
            # past where the motion left it, but its tip, its leftmost point, stays the
            # plate clearance right of where the left jaw's plate can be at the most
            # (the jaws must not cross: engine._jaws_cross; a part size alone crossed them
            # in 10 of 190 generated designs, 111 of 155 triangles of the existence map
            # and 17 of 19 landings)
            last = float(motion.x_right[-1])
            floor = self._left_plate_bound(motion, x_left) + ctx.options.plate_clearance
            if floor > last + 1e-12 * scale:
                return Reason.of(
                    Phase.JAWS,
                    "jaws-cross",
                    "the toppling tip, which misses the part at θ_d, ends where the motion "
                    "leaves it within the plate clearance of where the left jaw's plate "
                    "must be in the final grasp, or past it (the jaws would collide)",
                    edges=(self.pair.j,),
                    theta=theta_d,
                    heights=(z_a, z_a),
                )
            x_right = min(max(last - scale, floor), last)
        if x_right > motion.x_right[-1] + 1e-12:
            return Reason.of(
                Phase.JAWS,
                "tip-in-clearance",
                "the toppling tip ends inside the clearance of the part in the final "
                "grasp (the right jaw would have to back away)",
                edges=(self.pair.j,),
                theta=theta_d,
                heights=(z_a, z_a),
            )
        return motion, x_left, x_right, False

    def _left_plate_bound(self, motion: JawMotion, x_left: float) -> float:
        """The rightmost the left jaw's plate can be in the final grasp, whatever its
        modules (:func:`jawopt.design.grasp.plates`: the plate clearance left of the part
        over the motion and in the grasp, and behind the pushing tip; its modules' faces
        can only move it further left)."""
        ctx = self.ctx
        tracks = ctx.jaws.vertices(motion)  # the left jaw's, when set up: plates() gets them
        known = None if tracks is None else tracks[::REFINE]
        room = left_plate_room(ctx.part, motion, x_left, ctx.theta_d, known)
        return x_left + min(room - ctx.options.plate_clearance, 0.0)

    def tip_bound(
        self, sample: HeightSample, z_a: float
    ) -> tuple[float, tuple[_Frame, JawCandidates] | None]:
        """An upper bound on a tip choice's bound (:attr:`TipSetup.bound`), cheap: the left
        jaw's best passing profile (known: :attr:`lefts` holds the left jaw per z_A′) plus
        the total length of the right jaw's candidate segments clear at the motion's
        samples; and what it computed, (frame, right jaw), for :meth:`tip_setup`.

        A right profile is a chain of non-overlapping candidate segments (the flush tip's
        module a part of one, a dedicated one of length 0), each inside one clear at the
        samples on the same edge, so its length is at most their total (slack for rounding
        and the 1e-9 tolerance of the tip's height).  +inf when the choice fails before
        that (it is then set up at once, and fails there).
        """
        ctx = self.ctx
        left = self.lefts.get(sample.z_ap)
        frame = self.tip_frame(sample, z_a)
        if left is None or left.profiles is None or isinstance(frame, Reason):
            return math.inf, None
        motion, _, x_right, _ = frame
        right_jaw = self._right_jaw(motion, x_right, left.vertices)
        right = _segments_bound(right_jaw, ctx.part, self.pair.j, ctx.theta_d)
        return left.best_length + right, (frame, right_jaw)

    def tip_setup(
        self,
        sample: HeightSample,
        z_a: float,
        span: tuple[float, float],
        prepared: tuple[_Frame, JawCandidates] | None = None,
    ) -> tuple[TipSetup | None, Reason | None]:
        """Set one tip choice up (see :class:`TipSetup`), or (None, why it fails).

        What depends on the pushing tip alone — the left jaw's profiles and their final
        push, the part's vertices over the motion's angles — is kept in :attr:`lefts` for
        the other toppling-tip heights of the same sample.  ``prepared``: what
        :meth:`tip_bound` computed for this choice (its frame and right jaw), when it did.
        """
        ctx, pair, opts = self.ctx, self.pair, self.ctx.options
        frame, right_jaw = prepared or (self.tip_frame(sample, z_a), None)
        if isinstance(frame, Reason):
            return None, frame
        motion, x_left, x_right, flush_tip = frame
        if sample.z_ap not in self.lefts:
            self.set_left(sample, z_a, (motion, None))
        left = self.lefts[sample.z_ap]
        if left.profiles is None:
            return None, left.why
        if right_jaw is None:
            right_jaw = self._right_jaw(motion, x_right, left.vertices)
        rights = right_jaw.refined()
        t_mod, tip_kind = self._toppling_module(rights, flush_tip, z_a)
        right_profiles = self._profiles(rights, t_mod)
        if not right_profiles:
            return None, _NO_PROFILE
        setup = TipSetup(
            ctx.report,
            pair,
            sample,
            z_a,
            span,
            motion,
            (x_left, x_right),
            tip_kind,
            t_mod.z_lo,
            left.profiles,
            right_profiles,
            opts.plate_clearance,
            left.vertices,
            opts.module_clearance,
        )
        return setup, None

    def _right_jaw(
        self, motion: JawMotion, x_right: float, vertices: NDArray[np.float64]
    ) -> JawCandidates:
        """The right :class:`JawCandidates` of a tip choice's motion, its final position
        ``x_right``, on the part's vertices over the motion's refined angles. Its modules
        must clear the part both for the fall the motion models (A′ kept on e_i, P sliding
        by ∫ k_A′ dθ) and for the fall of a part that leaves A′ on a slippery table (the
        centre of mass keeps its x, P slides under it): :func:`_free_fall`."""
        ctx = self.ctx
        return JawCandidates(
            ctx.part,
            motion,
            ctx.theta_d,
            ctx.instance.epsilon,
            +1,
            x_right,
            ctx.options.min_module_height,
            vertices,
            ctx.options.module_clearance,
            also=_free_fall(ctx.part, motion),
        )

    def _toppling_module(
        self, rights: list[CandidateSegment], flush_tip: bool, z_a: float
    ) -> tuple[Module, str]:
        """The right jaw's required module and its kind: flush on e_j with the toppling tip
        as its top corner when the tip ends on e_j (``flush_tip``) inside one of the right
        candidate segments ``rights``, otherwise a dedicated tip module."""
        ctx, pair = self.ctx, self.pair
        part, theta_d, scale = ctx.part, ctx.theta_d, ctx.part.scale
        if flush_tip:
            t_seg = next(
                (s for s in rights if s.edge == pair.j and s.z_lo <= z_a <= s.z_hi + 1e-9 * scale),
                None,
            )
            if t_seg is not None:
                sin_j = abs(edge_at(part, pair.j, theta_d).direction[1])
                t_mod = CandidateSegment("R", pair.j, t_seg.z_lo, z_a, (z_a - t_seg.z_lo) / sin_j)
                return t_mod, "flush on e_j"
        return TipModule("R", max(z_a - ctx.options.tip_module_height, 0.0), z_a), "dedicated"


def _segments_bound(jaw: JawCandidates, part: Part, edge: int, theta_d: float) -> float:
    """An upper bound on any profile of ``jaw`` whose required module is part of a
    candidate segment on ``edge``: the total length of the segments clear at the motion's
    samples, with slack for rounding and the required module's 1e-9 tolerance of height
    (1e-9 of the scale, along an edge of slope ``sin``)."""
    sin = abs(edge_at(part, edge, theta_d).direction[1])
    total = math.fsum(s.length for s in jaw.at_samples()) * (1 + 1e-9)
    return total + 1e-6 * part.scale + 2e-9 * part.scale / sin
