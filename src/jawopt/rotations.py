"""Which desired rotations have a design: the θ_d in (0, θ_max] as intervals (docs/rotations.md).

:func:`feasible_rotations` samples θ_d, asks the engine (:func:`jawopt.design_jaws`) at
every sample — a θ_d counts as feasible exactly when the engine returns a design there —
and refines where the answer changes:

1. the first samples (:func:`first_angles`): every ``step_deg`` from ``step_deg`` up, the
   first ``resolution_deg``, θ_t and θ_max;
2. then, over and over (:func:`next_angles`), the midpoint of every pair of neighbouring
   samples that still says something is between them: one with a design and one without,
   until they are ``resolution_deg`` apart (the interval ends, by bisection); or two
   whose answers differ in kind — the best design's tip pair, tip module or fall, or,
   without a design, which tip pairs fail in which phase for what — until they are
   ``fine_deg`` apart (where the engine's answer changes, a short interval or gap may
   hide); and, once, the midpoint of two neighbouring first samples without a design
   where some tip pair's final push jams (the engine names the failure of the heaviest
   left-jaw profile only, and a lighter one may pass between them: :func:`next_angles`).

Between two neighbouring samples that agree in kind nothing else is evaluated: an
interval or a gap narrower than ``step_deg`` whose neighbours agree is missed
(docs/rotations.md says when that happens).  Every sample shares one
:class:`~jawopt.mechanics.memo.AnalysisMemo` (the pushing phase's answers do not depend on
θ_d; the fall's rest windows are shared by every θ_d ≤ θ_t), which changes no answer.

The map is in the canonical frame: θ_d is the rotation's magnitude, in the instance's
direction (:attr:`RotationMap.clockwise`); degrees appear only in the JSON
(:func:`rotation_map_to_dict`, format ``jawopt-rotation-map`` version 1).

>>> import jawopt
>>> inst = jawopt.load_instance("instances/pentagon-regular.json")  # doctest: +SKIP
>>> m = jawopt.feasible_rotations(inst)  # doctest: +SKIP
>>> [(round(i.lo_deg, 1), round(i.hi_deg, 1)) for i in m.intervals]  # doctest: +SKIP
[(0.1, 37.7), (40.4, 65.9)]
"""

from __future__ import annotations

import bisect
import itertools
import json
import math
from collections.abc import Collection, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from jawopt.design.engine import DesignResult, design_jaws
from jawopt.design.options import DesignOptions
from jawopt.design.schedule import DEFAULT_SCHEDULE, ClosingSchedule
from jawopt.errors import InvalidArgumentError
from jawopt.instance import Instance
from jawopt.mechanics.contacts import theta_t as _theta_t
from jawopt.mechanics.memo import AnalysisMemo
from jawopt.mechanics.reasons import Phase, Reason

__all__ = [
    "GapCause",
    "MAP_FORMAT",
    "MAP_VERSION",
    "RotationGap",
    "RotationInterval",
    "RotationMap",
    "RotationSample",
    "at_rotation",
    "feasible_rotations",
    "first_angles",
    "next_angles",
    "rotation_map",
    "rotation_map_to_dict",
    "rotation_map_to_json",
    "sample_rotation",
]

MAP_FORMAT = "jawopt-rotation-map"
MAP_VERSION = 1

_DEFAULTS = DesignOptions()
_PHASES = list(Phase)  # the order of the closing: a later phase got further
_SAME = 1e-9  # radians: two samples closer than this are one


@dataclass(frozen=True)
class RotationSample:
    """The engine's answer at one θ_d.

    Attributes
    ----------
    theta_d : float, radians, the rotation's magnitude (in the instance's direction)
    found : bool, whether :func:`jawopt.design_jaws` returned a design
    objective : float or None, the best design's total contact length (instance units)
    closure_margin : float or None, the best design's form-closure margin
    certified : bool, whether the best design is certified for the instance's whole
        friction ranges (False without a design)
    table_range : (float, float) or None, the table friction range μ_s the best design is
        certified for (:attr:`jawopt.Design.table_range`)
    least_table_friction : float or None, the least table friction any returned design is
        certified from (:attr:`jawopt.DesignResult.least_table_friction`)
    pair : (int, int) or None, the best design's tip edges e_i/e_j (the user's numbering)
    tip_module : str, the best design's toppling-tip module ("" without a design)
    theta_f : float or None, radians, the best design's θ_f (where the driven phase ends)
    falls : bool, whether the best design's part falls onto the left jaw (θ_end < θ_d)
    diagnosis : str, why there is no design (:meth:`jawopt.DesignResult.diagnosis`), "" with one
    reason : Reason or None, without a design: the reason of the tip pair that got furthest
        through the closing (the latest :class:`~jawopt.mechanics.reasons.Phase`; the first
        such pair in the engine's order)
    reason_pair : (int, int) or None, that pair (the user's numbering)
    reason_words : str, that reason in words, in the user's numbering
    """

    theta_d: float
    found: bool
    objective: float | None = None
    closure_margin: float | None = None
    certified: bool = False
    table_range: tuple[float, float] | None = None
    least_table_friction: float | None = None
    pair: tuple[int, int] | None = None
    tip_module: str = ""
    theta_f: float | None = None
    falls: bool = False
    diagnosis: str = ""
    reason: Reason | None = None
    reason_pair: tuple[int, int] | None = None
    reason_words: str = ""
    # what kind of answer this is, and the θ_f below θ_d of the analysis's feasible
    # heights, for the refinement (see next_angles)
    kind: tuple[Any, ...] = field(default=(), repr=False)
    theta_fs: tuple[float, ...] = field(default=(), repr=False)

    @property
    def cause(self) -> tuple[Any, ...] | None:
        """(pair, phase, what) of :attr:`reason`: what a gap's causes are grouped by."""
        if self.reason is None:
            return None
        return (self.reason_pair, self.reason.phase, self.reason.what)


@dataclass(frozen=True)
class RotationInterval:
    """A run of θ_d with a design: ``lo`` and ``hi`` are its outermost samples with a
    design; the true ends lie at most ``resolution`` beyond them (less at 0 and θ_max).

    Attributes
    ----------
    lo, hi : float, radians
    samples : tuple of RotationSample, the samples in [lo, hi], in order (all with a design)
    """

    lo: float
    hi: float
    samples: tuple[RotationSample, ...]

    @property
    def lo_deg(self) -> float:
        return math.degrees(self.lo)

    @property
    def hi_deg(self) -> float:
        return math.degrees(self.hi)

    @property
    def best(self) -> RotationSample:
        """The sample with the longest contact."""
        return max(self.samples, key=lambda s: (s.objective or 0.0, -s.theta_d))

    @property
    def closure_margins(self) -> tuple[float, float]:
        """(least, largest) closure margin of the best designs over the samples."""
        margins = [s.closure_margin or 0.0 for s in self.samples]
        return min(margins), max(margins)

    @property
    def certified_everywhere(self) -> bool:
        """Whether the best design of every sample is certified for the instance's whole
        friction ranges."""
        return all(s.certified for s in self.samples)

    @property
    def table_friction(self) -> tuple[float, float] | None:
        """(least, largest) over the samples of the least table friction a design there is
        certified from: at every θ_d of the interval's samples some design is certified for
        μ_s from the larger value up to μ_s,max (None when a sample has none in the range)."""
        lows = [s.least_table_friction for s in self.samples]
        if any(v is None for v in lows):
            return None
        values = [float(v) for v in lows if v is not None]
        return min(values), max(values)


@dataclass(frozen=True)
class GapCause:
    """Why there is no design over a run of a gap's samples: the tip pair that got
    furthest, its phase and condition, the same at every sample of the run.

    Attributes
    ----------
    lo, hi : float, radians, the run's first and last sample
    pair : (int, int) or None, the tip edges (the user's numbering)
    reason : Reason or None, the reason at the run's middle sample
    words : str, it in words; diagnosis : str, the engine's diagnosis there
    """

    lo: float
    hi: float
    pair: tuple[int, int] | None
    reason: Reason | None
    words: str
    diagnosis: str

    @property
    def phase(self) -> Phase | None:
        return None if self.reason is None else self.reason.phase


@dataclass(frozen=True)
class RotationGap:
    """A run of θ_d without a design, between two intervals (or 0, or θ_max).

    Attributes
    ----------
    lo, hi : float, radians, its outermost samples without a design
    samples : tuple of RotationSample
    causes : tuple of GapCause, in order of θ_d
    """

    lo: float
    hi: float
    samples: tuple[RotationSample, ...]
    causes: tuple[GapCause, ...]

    @property
    def diagnosis(self) -> str:
        """The engine's diagnosis at the gap's middle sample."""
        return self.samples[len(self.samples) // 2].diagnosis


@dataclass(frozen=True)
class RotationMap:
    """The θ_d in (0, θ_max] that have a design (see the module docstring).

    Attributes
    ----------
    name : str, the instance's name
    clockwise : bool, whether the rotations are clockwise (the instance's direction)
    theta_t, theta_max : float, radians: where the COM passes over the pivot, and where
        the next edge reaches the table
    theta_d : float, radians, the instance's own desired rotation
    samples : tuple of RotationSample, every θ_d evaluated, in order
    intervals : tuple of RotationInterval; gaps : tuple of RotationGap, in order
    step, resolution, fine : float, radians, the sampling (see :func:`feasible_rotations`)
    top, closure : the engine's arguments at every sample
    """

    name: str
    clockwise: bool
    theta_t: float
    theta_max: float
    theta_d: float
    samples: tuple[RotationSample, ...]
    intervals: tuple[RotationInterval, ...]
    gaps: tuple[RotationGap, ...]
    step: float
    resolution: float
    fine: float
    top: int
    closure: str

    @property
    def found(self) -> bool:
        """Whether some θ_d has a design."""
        return bool(self.intervals)

    @property
    def theta_f(self) -> tuple[float, float] | None:
        """(least, largest) θ_f of the best designs over the samples (None without any)."""
        values = [s.theta_f for s in self.samples if s.theta_f is not None]
        return (min(values), max(values)) if values else None

    def feasible(self, theta: float) -> bool:
        """Whether ``theta`` (radians) lies in an interval (its ends within
        ``resolution`` are undecided by the map; see :class:`RotationInterval`)."""
        return any(i.lo - _SAME <= theta <= i.hi + _SAME for i in self.intervals)

    def nearest(self, theta: float) -> float | None:
        """The θ_d of an interval nearest to ``theta`` (radians; ``theta`` itself inside one;
        None when no θ_d has a design)."""
        best: float | None = None
        for i in self.intervals:
            near = min(max(theta, i.lo), i.hi)
            if best is None or abs(near - theta) < abs(best - theta):
                best = near
        return best


def first_angles(
    theta_t: float, theta_max: float, step: float, resolution: float
) -> tuple[float, ...]:
    """The first samples: ``resolution``, every ``step`` from ``step`` below θ_max, θ_t
    (when inside) and θ_max (radians, in order, none closer than 1e-9)."""
    count = math.floor((theta_max - 0.5 * resolution) / step + 1e-9)
    grid = [k * step for k in range(1, count + 1)]
    extra = [resolution, theta_max] + ([theta_t] if 0 < theta_t < theta_max else [])
    return _distinct([t for t in grid + extra if 0 < t <= theta_max])


def next_angles(
    samples: Iterable[RotationSample],
    resolution: float,
    fine: float,
    first: Collection[float] = (),
) -> tuple[float, ...]:
    """The angles to evaluate next (radians, in order; empty when the map is done): the
    midpoints of each pair of neighbouring samples, one with a design and one without,
    more than ``resolution`` apart, and of each pair whose answers differ in kind
    (:attr:`RotationSample.kind`) more than ``fine`` apart; and ``resolution``/2 below
    every θ_f that the analysis of a sample at one of the ``first`` angles found below its
    θ_d (:attr:`RotationSample.theta_fs`; a design whose toppling tip is still on e_j at
    θ_d exists only up to θ_f, so short intervals end there) and that has no sample within
    ``fine`` below it.  Only the first samples' θ_f are used: θ_f moves with θ_d, and the
    θ_f of a sample placed below a θ_f would ask for another below it, and so on.

    And the midpoint of each pair of neighbouring samples at ``first`` angles, more than
    ``fine`` apart, that agree in kind without a design where some tip pair's final push
    jams (:func:`_hides`): the engine names the failure of the heaviest left-jaw profile
    of a tip choice only, and a lighter one — without the face that wedges the part — can
    pass the final push over a short run of θ_d between them, where its own jam has
    stopped and its sliding has not yet failed.  Once: the midpoint is not a first angle,
    so the halves are not split again by this rule."""
    ordered = sorted(samples, key=lambda s: s.theta_d)
    at = [s.theta_d for s in ordered]
    grid = sorted(first)
    out = []

    def on_grid(t: float) -> bool:
        k = bisect.bisect_left(grid, t - _SAME)
        return k < len(grid) and grid[k] <= t + _SAME

    breaks = _distinct(b for s in ordered if on_grid(s.theta_d) for b in s.theta_fs)
    for b in breaks:
        k = bisect.bisect_left(at, b - fine)
        if b > resolution and not (k < len(at) and at[k] < b - _SAME):
            out.append(b - 0.5 * resolution)
            at.insert(bisect.bisect_left(at, out[-1]), out[-1])
    for a, b in itertools.pairwise(ordered):
        width = b.theta_d - a.theta_d
        if a.found != b.found:
            if width > resolution * (1 + 1e-6):
                out.append(0.5 * (a.theta_d + b.theta_d))
        elif a.kind != b.kind and width > fine * (1 + 1e-6):
            out.append(0.5 * (a.theta_d + b.theta_d))
        elif (
            _hides(a)
            and _hides(b)
            and on_grid(a.theta_d)
            and on_grid(b.theta_d)
            and width > fine * (1 + 1e-6)
        ):
            out.append(0.5 * (a.theta_d + b.theta_d))
    return _distinct(out)


def _hides(s: RotationSample) -> bool:
    """Whether the engine's answer at ``s`` may hide designs close beside it although its
    neighbours answer alike: no design, and some tip pair's final push jams.

    A tip choice's left jaw is refused when its heaviest profile fails the final push
    (:meth:`jawopt.design.search.PairSearch.left_setup` names that failure alone).  Both
    conditions of the final push are cone tests (:func:`jawopt.mechanics.phases.final_push`):
    more faces only widen the cones, so when the heaviest profile cannot slide the part,
    no profile of a subset of its faces can, but when it jams, a lighter profile without
    the wedging face may not — and it passes over a run of θ_d between its own jam and its
    own failure to slide, unseen by samples on either side that both report the jam (on the
    engine of e87a923, the generated 8-gon ``random_instance(8, seed=1029)``: designs over
    θ_d ≈ 4.4–5.9°, while the final push of e_0/e_2 and of e_6/e_2 jammed at 4° and at
    6°)."""
    if s.found or s.kind[:1] != ("none",):
        return False
    return any(phase is Phase.FINAL_PUSH and what == "jam" for _, phase, what in s.kind[1])


def at_rotation(instance: Instance, theta: float) -> Instance:
    """``instance`` with its desired rotation set to ``theta`` (radians, magnitude) in its
    own direction."""
    sign = -1.0 if instance.clockwise else 1.0
    return instance.replace(rotation_deg=sign * math.degrees(theta), target_edge=None)


def sample_rotation(
    instance: Instance,
    theta: float,
    *,
    top: int = 1,
    closure: str = "lp",
    options: DesignOptions = _DEFAULTS,
    memo: AnalysisMemo | None = None,
    schedule: ClosingSchedule = DEFAULT_SCHEDULE,
) -> RotationSample:
    """The engine's answer at θ_d = ``theta`` (radians): :func:`jawopt.design_jaws` on
    :func:`at_rotation`'s instance, with these arguments."""
    result = design_jaws(
        at_rotation(instance, theta),
        top=top,
        closure=closure,
        options=options,
        memo=memo,
        schedule=schedule,
    )
    return _sample(theta, result)


def _sample(theta: float, result: DesignResult) -> RotationSample:
    if result.designs:
        d = result.designs[0]
        return RotationSample(
            theta,
            True,
            objective=float(d.objective),
            closure_margin=float(d.closure.margin),
            certified=bool(d.certified),
            table_range=d.table_range,
            least_table_friction=result.least_table_friction,
            pair=(int(d.pair[0]), int(d.pair[1])),
            tip_module=d.tip_module,
            theta_f=float(d.theta_f),
            falls=bool(d.falls),
            kind=("design", d.pair, d.tip_module, bool(d.falls)),
            theta_fs=_theta_fs(theta, result),
        )
    reason, pair = None, None
    for key, why in result.reasons.items():  # the furthest phase; the first such pair
        if reason is None or _PHASES.index(why.phase) > _PHASES.index(reason.phase):
            reason, pair = why, key
    kind = ("none", frozenset((k, r.phase, r.what) for k, r in result.reasons.items()))
    return RotationSample(
        theta,
        False,
        diagnosis=result.diagnosis(),
        reason=reason,
        reason_pair=pair,
        reason_words=result.report.words(reason),
        kind=kind,
        theta_fs=_theta_fs(theta, result),
    )


def _theta_fs(theta: float, result: DesignResult) -> tuple[float, ...]:
    """θ_f of the analysis's height samples with feasible toppling-tip heights, below θ_d."""
    found = {
        float(h.theta_f)
        for p in result.report.pairs
        for h in p.samples
        if not h.z_a.empty and 0 < h.theta_f < theta - _SAME
    }
    return _distinct(found)


def feasible_rotations(
    instance: Instance,
    *,
    step_deg: float = 2.0,
    resolution_deg: float = 0.1,
    fine_deg: float = 0.25,
    top: int = 1,
    closure: str = "lp",
    options: DesignOptions = _DEFAULTS,
    memo: AnalysisMemo | None = None,
    schedule: ClosingSchedule = DEFAULT_SCHEDULE,
) -> RotationMap:
    """The θ_d in (0, θ_max] with a design, as intervals, and why the gaps have none.

    Parameters
    ----------
    instance : Instance, the part, pose and friction (its own θ_d is only marked)
    step_deg : float, degrees between the first samples (default 2)
    resolution_deg : float, degrees: interval ends are bisected until the samples with and
        without a design are this close (default 0.1)
    fine_deg : float, degrees: neighbouring samples whose answers differ in kind are
        bisected until this close (default 0.25; ``step_deg`` turns it off)
    top, closure, options, schedule : the arguments of every :func:`jawopt.design_jaws`
        call (``top`` does not change where a design exists; 1 is the cheapest)
    memo : AnalysisMemo or None, answers of the toppling analysis shared by every sample
        (a fresh, large one when None)

    Returns
    -------
    RotationMap

    See Also
    --------
    jawopt.design_jaws : the engine asked at every sample
    """
    step, resolution, fine = _check_sampling(step_deg, resolution_deg, fine_deg)
    memo = AnalysisMemo(size=1 << 16) if memo is None else memo
    part = instance.canonical
    theta_t, theta_max = _theta_t(part), part.exterior_angle(0)
    samples: list[RotationSample] = []
    todo = first = first_angles(theta_t, theta_max, step, resolution)
    while todo:
        samples += [
            sample_rotation(
                instance,
                t,
                top=top,
                closure=closure,
                options=options,
                memo=memo,
                schedule=schedule,
            )
            for t in todo
        ]
        todo = next_angles(samples, resolution, fine, first)
    return rotation_map(
        instance, samples, step=step, resolution=resolution, fine=fine, top=top, closure=closure
    )


def _check_sampling(step_deg: Any, resolution_deg: Any, fine_deg: Any) -> tuple[float, ...]:
    values = {"step_deg": step_deg, "resolution_deg": resolution_deg, "fine_deg": fine_deg}
    for name, v in values.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise InvalidArgumentError(
                f"{name}: expected a positive number of degrees, got {v!r}", field=name
            )
    if not 0.001 <= resolution_deg <= step_deg <= 15:
        raise InvalidArgumentError(
            "step_deg, resolution_deg: expected 0.001 ≤ resolution_deg ≤ step_deg ≤ 15 "
            f"degrees, got resolution_deg={resolution_deg!r}, step_deg={step_deg!r}",
            field="resolution_deg" if resolution_deg > step_deg else "step_deg",
        )
    if not resolution_deg <= fine_deg:
        raise InvalidArgumentError(
            f"fine_deg: expected at least resolution_deg = {resolution_deg!r}, got {fine_deg!r}",
            field="fine_deg",
        )
    return tuple(math.radians(float(v)) for v in (step_deg, resolution_deg, fine_deg))


def rotation_map(
    instance: Instance,
    samples: Iterable[RotationSample],
    *,
    step: float,
    resolution: float,
    fine: float,
    top: int = 1,
    closure: str = "lp",
) -> RotationMap:
    """The map of ``samples`` (in any order; angles radians): runs of samples with a
    design are the intervals, the runs between them the gaps."""
    ordered = _runs(sorted(samples, key=lambda s: s.theta_d))
    intervals, gaps = [], []
    for found, run in ordered:
        if found:
            intervals.append(RotationInterval(run[0].theta_d, run[-1].theta_d, tuple(run)))
        else:
            gaps.append(RotationGap(run[0].theta_d, run[-1].theta_d, tuple(run), _causes(run)))
    part = instance.canonical
    return RotationMap(
        name=instance.name,
        clockwise=instance.clockwise,
        theta_t=_theta_t(part),
        theta_max=part.exterior_angle(0),
        theta_d=instance.theta_d,
        samples=tuple(s for _, run in ordered for s in run),
        intervals=tuple(intervals),
        gaps=tuple(gaps),
        step=step,
        resolution=resolution,
        fine=fine,
        top=top,
        closure=closure,
    )


def _runs(ordered: Sequence[RotationSample]) -> list[tuple[bool, list[RotationSample]]]:
    out: list[tuple[bool, list[RotationSample]]] = []
    for s in ordered:
        if out and out[-1][1][-1].theta_d > s.theta_d - _SAME:
            continue  # the same angle twice
        if out and out[-1][0] == s.found:
            out[-1][1].append(s)
        else:
            out.append((s.found, [s]))
    return out


def _causes(run: Sequence[RotationSample]) -> tuple[GapCause, ...]:
    groups: list[list[RotationSample]] = []
    for s in run:
        if groups and groups[-1][-1].cause == s.cause:
            groups[-1].append(s)
        else:
            groups.append([s])
    out = []
    for g in groups:
        mid = g[len(g) // 2]
        out.append(
            GapCause(
                g[0].theta_d,
                g[-1].theta_d,
                mid.reason_pair,
                mid.reason,
                mid.reason_words,
                mid.diagnosis,
            )
        )
    return tuple(out)


def _distinct(values: Iterable[float]) -> tuple[float, ...]:
    out: list[float] = []
    for v in sorted(values):
        if not out or v - out[-1] > _SAME:
            out.append(float(v))
    return tuple(out)


# -- JSON -----------------------------------------------------------------------------


def _deg(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else round(math.degrees(x), 6)


def _num(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else round(float(x), 9)


def _pair(p: tuple[int, int] | None) -> list[int] | None:
    return None if p is None else [int(p[0]), int(p[1])]


def _sample_dict(s: RotationSample) -> dict[str, Any]:
    return {
        "theta_deg": _deg(s.theta_d),
        "found": bool(s.found),
        "objective": _num(s.objective),
        "closure_margin": _num(s.closure_margin),
        "certified": bool(s.certified),
        "table_range": None if s.table_range is None else [_num(v) for v in s.table_range],
        "least_table_friction": _num(s.least_table_friction),
        "pair": _pair(s.pair),
        "tip_module": s.tip_module,
        "theta_f_deg": _deg(s.theta_f),
        "falls": bool(s.falls),
        "phase": None if s.reason is None else s.reason.phase.value,
        "condition": None if s.reason is None else s.reason.what,
        "reason_pair": _pair(s.reason_pair),
        "reason": s.reason_words,
        "diagnosis": s.diagnosis,
    }


def rotation_map_to_dict(m: RotationMap) -> dict[str, Any]:
    """The map as plain data (format ``jawopt-rotation-map``, version 1; angles in degrees,
    magnitudes in the direction ``direction``)."""
    theta_f = m.theta_f
    return {
        "format": MAP_FORMAT,
        "version": MAP_VERSION,
        "instance": m.name,
        "direction": "cw" if m.clockwise else "ccw",
        "theta_t_deg": _deg(m.theta_t),
        "theta_max_deg": _deg(m.theta_max),
        "theta_d_deg": _deg(m.theta_d),
        "theta_f_deg": None if theta_f is None else [_deg(theta_f[0]), _deg(theta_f[1])],
        "sampling": {
            "step_deg": _deg(m.step),
            "resolution_deg": _deg(m.resolution),
            "fine_deg": _deg(m.fine),
            "top": m.top,
            "closure": m.closure,
            "samples": len(m.samples),
        },
        "intervals": [
            {
                "lo_deg": _deg(i.lo),
                "hi_deg": _deg(i.hi),
                "best_objective": _num(i.best.objective),
                "best_at_deg": _deg(i.best.theta_d),
                "closure_margin": [_num(v) for v in i.closure_margins],
                "certified_everywhere": bool(i.certified_everywhere),
                "table_friction": (
                    None if i.table_friction is None else [_num(v) for v in i.table_friction]
                ),
            }
            for i in m.intervals
        ],
        "gaps": [
            {
                "lo_deg": _deg(g.lo),
                "hi_deg": _deg(g.hi),
                "diagnosis": g.diagnosis,
                "causes": [
                    {
                        "lo_deg": _deg(c.lo),
                        "hi_deg": _deg(c.hi),
                        "pair": _pair(c.pair),
                        "phase": None if c.phase is None else c.phase.value,
                        "condition": None if c.reason is None else c.reason.what,
                        "reason": c.words,
                        "diagnosis": c.diagnosis,
                    }
                    for c in g.causes
                ],
            }
            for g in m.gaps
        ],
        "samples": [_sample_dict(s) for s in m.samples],
    }


def rotation_map_to_json(m: RotationMap) -> str:
    """:func:`rotation_map_to_dict` as JSON text (sorted keys)."""
    return json.dumps(rotation_map_to_dict(m), indent=2, sort_keys=True, ensure_ascii=False) + "\n"
