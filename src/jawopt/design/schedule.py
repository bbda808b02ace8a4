"""The gripper's closing schedule: its phases, in order, and the parameters they run with.

One value says how the gripper runs a design, and each phase carries its own code for the
three places that follow the schedule:

* the jaw motion in the pivot frame (:func:`jawopt.design.motion.jaw_motion`): a phase that
  turns the part spans an interval of θ (:meth:`SchedulePhase.theta_interval`) and says
  where the two jaws are over it (:meth:`SchedulePhase.track`);
* the animation (:func:`jawopt.design.scene.design_scene`): the frames it adds
  (:meth:`SchedulePhase.scene_frames`);
* the rigid-body check (:func:`jawopt.simulate.simulate_design`): how it drives the jaws —
  each jaw's closing speed, until the phase is over (:meth:`SchedulePhase.control`) — and
  the names under which the run records when it and its stages began
  (:attr:`SchedulePhase.sim_stages`).

The default schedule, :data:`DEFAULT_SCHEDULE` (close, dwell, close, hold):

1. :class:`Drive` — the jaws approach at θ = 0, the left tip A′ pushes, then both tips
   topple the part up to θ_end, each on its edge.  The simulation starts the jaws clear of
   the part and closes both at the closing speed until their separation is the design's at
   θ_end (stages "approach", "push" when the left jaw touches, "topple" when the right does).
   When a fall follows, they drive on past θ_f by ``overtravel_deg`` (1°, at most half the
   way to θ_d), so that a tip a little off its height still carries the part past θ_f.
2. :class:`Dwell` — the fall: both jaws rest while gravity carries the part from there to
   θ_d onto the left jaw (L stays on A′, P slides by ∫ k_A′ dθ, R — at rest in the world —
   moves left in the pivot frame by as much); the simulation dwells ``dwell`` seconds.
3. :class:`Close` — the final closing at θ_d: R closes onto its flush position.  The
   simulation closes both jaws to the final grasp's separation less ``squeeze`` of the
   part's size, so that they press ("close"), and on (up to ``reach``) until both touch.
4. :class:`Hold` — the simulation holds ``seconds`` before it judges ("hold"), closing on
   while a jaw does not touch (a gripper holds with a force).

A new schedule — say, the right jaw keeps closing during the fall — is one new phase class
here (its θ interval and jaw tracks, its frames, its control) and one new
:class:`ClosingSchedule` value with it in place of :class:`Dwell`; the motion, the scene and
the simulation follow the schedule they are given.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, NamedTuple, Protocol

import numpy as np
from numpy.typing import NDArray

from jawopt.errors import InvalidArgumentError

if TYPE_CHECKING:
    from jawopt.design.motion import JawMotion

__all__ = [
    "CLOSING_FALL",
    "Close",
    "ClosingFall",
    "ClosingSchedule",
    "DEFAULT_SCHEDULE",
    "Drive",
    "Dwell",
    "FrameSpec",
    "Hold",
    "Lower",
    "MotionState",
    "SCHEDULES",
    "SceneView",
    "SchedulePhase",
    "SimView",
    "Track",
    "TrackView",
]

Closing = tuple[float, float]
"""Each jaw's closing speed (left, right), toward the part, in instance units per second."""


# ---------- what a phase sees of the three consumers ----------


@dataclass(frozen=True)
class MotionState:
    """The jaw motion at the last sample of the phase before: where the next one starts.

    Attributes
    ----------
    theta : float, radians
    x_left, x_right : float, the jaws' positions in the pivot frame
    slide : float, Δx_P so far
    k_left : float, K2's k at A′ there
    """

    theta: float
    x_left: float
    x_right: float
    slide: float
    k_left: float


@dataclass(frozen=True, eq=False)
class TrackView:
    """What a phase that turns the part sees of the jaw motion being sampled.

    Attributes
    ----------
    thetas : (m,) float, the phase's samples (radians, increasing)
    left : (m,) float, the x of A′ (the point of e_i at height z_A′) at those angles
    k_left : (m,) float, K2's k at A′ there
    start : MotionState or None (the first phase)
    right_on_edge : callable, angles (m,) -> (x, k): the x of A (the point of e_j at height
        z_A) and K2's k there, for a phase where the right tip stays on its edge
    """

    thetas: NDArray[np.float64]
    left: NDArray[np.float64]
    k_left: NDArray[np.float64]
    start: MotionState | None
    right_on_edge: Callable[[NDArray[np.float64]], tuple[NDArray[np.float64], NDArray[np.float64]]]


class Track(NamedTuple):
    """A phase's jaw positions (pivot frame) and Δx_P at its samples, each (m,) float."""

    x_left: NDArray[np.float64]
    x_right: NDArray[np.float64]
    slide: NDArray[np.float64]


class FrameSpec(NamedTuple):
    """One animation frame before rounding: θ (radians), X_L, X_R (pivot frame), the phase's
    name, and whether it is a sample of the jaw motion (not an approach or closing step)."""

    theta: float
    x_left: float
    x_right: float
    phase: str
    of_motion: bool = False


@dataclass(frozen=True, eq=False)
class SceneView:
    """What a phase sees of the design being drawn.

    Attributes
    ----------
    motion : JawMotion, the design's jaw motion (sampled under this schedule)
    samples : (F,) int, the motion's samples the animation shows (increasing)
    phase : int, the index of the phase asking (into the schedule's phases)
    size : float, the part's size (``Part.scale``)
    theta_d : float, radians
    final : (x_left, x_right), the jaws' positions in the final grasp
    """

    motion: JawMotion
    samples: NDArray[np.intp]
    phase: int
    size: float
    theta_d: float
    final: tuple[float, float]

    def motion_frames(self, label: str) -> list[FrameSpec]:
        """The shown samples of this phase's stretch of the motion, named ``label``."""
        m = self.motion
        lo, hi = m.spans[self.phase]
        return [
            FrameSpec(m.thetas[q], m.x_left[q], m.x_right[q], label, True)
            for q in self.samples
            if lo <= q < hi
        ]


class SimView(Protocol):
    """What a phase sees of a running simulation (:mod:`jawopt.simulate` provides it).

    Attributes: ``t`` (now, s), ``since`` (when this phase began, s), ``separation``
    (x_R − x_L now), ``touching`` (who touches the part now: "left", "right", "table"),
    ``speed`` (the closing speed, instance units per s), ``size`` (the
    part's size), ``theta_stop`` (radians: where the motion's driven phase ends,
    :attr:`JawMotion.theta_stop`), ``final_separation`` (the design's x_R − x_L in
    the final grasp), ``lowering`` (for a landing, how far the left jaw must move back from
    where the drive stopped for A′ to pass the landing edge's far vertex, in the pivot
    frame; 0 otherwise), ``fall_floor`` (for a landing, θ_t in radians: the part falling
    onto its face must not come back past it; None otherwise), ``theta_peak`` (radians: the
    furthest the part has turned so far); ``separation_at(θ)`` is the
    design's separation at the motion frame nearest θ (radians), ``first_frame()`` the
    jaws' design positions at θ = 0.
    """

    t: float
    since: float
    separation: float
    touching: frozenset[str]
    speed: float
    size: float
    theta_stop: float
    final_separation: float
    lowering: float
    fall_floor: float | None
    theta_peak: float

    def separation_at(self, theta: float) -> float: ...

    def first_frame(self) -> tuple[float, float]: ...


# ---------- the phases ----------


@dataclass(frozen=True)
class SchedulePhase:
    """One phase of a closing schedule.  Subclasses are frozen dataclasses whose fields are
    the phase's parameters; the methods say what it does in each consumer (by default:
    it turns the part through no angle, adds no frames and is over at once)."""

    sim_stages: ClassVar[tuple[tuple[str, str | None], ...]] = ()
    """The simulation's names for the phase and its stages, in order: (name, jaw) — the
    first begins with the phase (its jaw None); each later one when ``jaw`` ("left" or
    "right") first touches the part."""

    def theta_interval(
        self, theta_end: float, theta_d: float, after: float | None = None
    ) -> tuple[float, float] | None:
        """The angles (lo, hi) the part turns through in this phase (radians), or None when
        the phase happens at one angle; ``after`` is where the phase before that turned the
        part ended (None for the first).  A phase after another starts at lo, exclusive."""
        return None

    def track(self, view: TrackView) -> Track:
        """The jaws' positions over the phase's samples (phases with a θ interval)."""
        raise NotImplementedError(f"{type(self).__name__} turns the part through no angle")

    def scene_frames(self, view: SceneView) -> list[FrameSpec]:
        """The animation's frames of this phase, in order."""
        return []

    def control(self, view: SimView) -> Closing | None:
        """Each jaw's closing speed now, or None when the phase is over (the jaws then stand
        still for that step and the next phase begins)."""
        return None

    def sim_start(self, view: SimView) -> tuple[float, float]:
        """Where the jaws start the simulation (x_L, x_R) when the schedule begins here."""
        raise NotImplementedError(f"a schedule cannot begin with {type(self).__name__}")

    def rebound_floor(self, view: SimView) -> float | None:
        """How far back the part may turn while this phase runs in the simulation: None
        (the default) for no more than the pass band's tolerance below its running
        maximum — a phase that drives, pushes or holds the part must not turn it back —
        or an angle (radians) it must not come back below."""
        return None


@dataclass(frozen=True)
class Drive(SchedulePhase):
    """The approach at θ = 0, the push and the driven toppling up to θ_end: both tips on
    their edges (X_L(θ) = x_A′(θ), X_R(θ) = x_A(θ)).

    When a fall follows (θ_d > θ_end = θ_f), the jaws drive on past θ_f by
    ``overtravel_deg`` (at most half the way to θ_d): at θ_f itself the part is on the
    knife edge of its rest window on {P, A′} (docs/model.md §3.2), and a toppling tip made
    or mounted a little off its height leaves the part resting short of θ_f when the jaws
    stop at θ_f's separation (the simulation: the pentagon house stopped 0.1° short of θ_t
    with the tip 0.07 off). Past θ_f the part falls ahead of the tip, so the drive on needs
    no force from it; the tracks X_R = x_A(θ) up to the stop are the most closed the right
    jaw can be while the part is at θ (the tip cannot be inside e_j's line), and the fall
    then starts from the stop with the jaws at rest, so the modules clear the jaw that comes
    on (docs/model.md §3.3).

    Attributes
    ----------
    overtravel_deg : float, how far past θ_f the jaws drive when a fall follows (degrees)
    approach_distance : float, how far out (in part sizes) the animation's jaws start
    approach_frames : int, the animation's frames of the approach
    start_gaps : (left, right) float, where the simulation's jaws start: this far (in part
        sizes) outside their positions at θ = 0 — the left one closer, so that its tip
        touches first (the pushing phase)
    """

    overtravel_deg: float = 1.0
    approach_distance: float = 1.0
    approach_frames: int = 12
    start_gaps: tuple[float, float] = (0.1, 0.2)

    sim_stages = (("approach", None), ("push", "left"), ("topple", "right"))

    def __post_init__(self) -> None:
        if not (math.isfinite(self.overtravel_deg) and self.overtravel_deg >= 0):
            raise InvalidArgumentError(
                f"overtravel_deg: expected an angle >= 0 (degrees), got {self.overtravel_deg!r}",
                field="overtravel_deg",
            )

    def theta_interval(
        self, theta_end: float, theta_d: float, after: float | None = None
    ) -> tuple[float, float] | None:
        if theta_d > theta_end + 1e-12:  # a fall follows: drive on past θ_f
            on = min(math.radians(self.overtravel_deg), 0.5 * (theta_d - theta_end))
            return (0.0, theta_end + on)
        return (0.0, theta_end)

    def track(self, view: TrackView) -> Track:
        x_right, _ = view.right_on_edge(view.thetas)
        return Track(view.left, x_right, np.zeros(len(view.thetas)))

    def scene_frames(self, view: SceneView) -> list[FrameSpec]:
        m = view.motion
        reach = self.approach_distance * view.size
        out = [
            FrameSpec(0.0, m.x_left[0] - a * reach, m.x_right[0] + a * reach, "approach")
            for a in np.linspace(1.0, 0.0, self.approach_frames)
        ]
        return out + view.motion_frames("topple")

    def rebound_floor(self, view: SimView) -> float | None:
        """In a landing, once the part has turned past where the drive takes it (θ_stop) it
        is ahead of the jaws, tumbling onto its face (see :class:`Lower`): on a slippery
        table it leaves the toppling tip at θ_t and may strike the table while the jaws
        still close the last of the overtravel."""
        if view.fall_floor is not None and view.theta_peak > view.theta_stop:
            return view.fall_floor
        return None

    def control(self, view: SimView) -> Closing | None:
        # close until the separation is the design's where the drive ends (θ_f and on)
        if view.separation > view.separation_at(view.theta_stop):
            return (view.speed, view.speed)
        return None

    def sim_start(self, view: SimView) -> tuple[float, float]:
        x_left, x_right = view.first_frame()
        gap_left, gap_right = self.start_gaps
        return (x_left - gap_left * view.size, x_right + gap_right * view.size)


@dataclass(frozen=True)
class Dwell(SchedulePhase):
    """The fall from θ_end to θ_d with the jaws at rest: L stays on A′ while P slides by
    Δx_P(θ) = ∫ k_A′ dθ (K2), and R, at rest in the world, moves left in the pivot frame by
    as much.

    Attributes
    ----------
    dwell : float, seconds the simulation's jaws rest
    """

    dwell: float = 1.5

    sim_stages = (("dwell", None),)

    def theta_interval(
        self, theta_end: float, theta_d: float, after: float | None = None
    ) -> tuple[float, float] | None:
        lo = theta_end if after is None else after
        return (lo, theta_d) if theta_d > lo + 1e-12 else None

    def track(self, view: TrackView) -> Track:
        start = view.start
        if start is None:
            raise ValueError("the fall follows a phase that turned the part")
        k = np.concatenate([[start.k_left], view.k_left])
        steps = np.diff(np.concatenate([[start.theta], view.thetas]))
        slid = np.cumsum(0.5 * (k[1:] + k[:-1]) * steps)  # trapezoids of k_A′ dθ
        return Track(view.left, start.x_right - slid, start.slide + slid)

    def scene_frames(self, view: SceneView) -> list[FrameSpec]:
        return view.motion_frames("fall")

    def control(self, view: SimView) -> Closing | None:
        return (0.0, 0.0) if view.t < view.since + self.dwell else None

    def rebound_floor(self, view: SimView) -> float | None:
        """In a landing the part tumbles onto its face from here (see :class:`Lower`)."""
        return view.fall_floor


@dataclass(frozen=True)
class ClosingFall(Dwell):
    """The fall with the right jaw closing on (an alternative to :class:`Dwell`): in the
    motion R closes ``rate`` (the instance's units) per radian of the part's turn beyond
    θ_end (so the modules must clear a jaw that comes on), in the simulation at the
    closing speed for ``dwell`` seconds; L rests as in :class:`Dwell`.

    Investigated as a schedule that needs less table friction (the part would land
    between both jaws instead of leaning on the left one): it did not (docs/simulation.md,
    "Schedules"), so it is not the default.

    Attributes
    ----------
    rate : float, R's closing per radian of the fall, in the instance's units
    """

    rate: float = 0.2

    def track(self, view: TrackView) -> Track:
        rest = super().track(view)
        start = view.start
        if start is None:
            raise ValueError("the fall follows a phase that turned the part")
        closed = self.rate * (view.thetas - start.theta)
        return Track(rest.x_left, rest.x_right - closed, rest.slide)

    def control(self, view: SimView) -> Closing | None:
        return (0.0, view.speed) if view.t < view.since + self.dwell else None

    def rebound_floor(self, view: SimView) -> float | None:
        """The right jaw closes on: the 2° rule, also in a landing (its tumble rule is
        the dwell's, where the jaws rest)."""
        return None


@dataclass(frozen=True)
class Close(SchedulePhase):
    """The final closing at θ_d: R closes from where the motion left it onto its flush
    position (L is there already).

    Attributes
    ----------
    frames : int, the animation's steps of the closing (its first is the motion's last)
    squeeze : float, how far past the design's separation the simulation closes, as a
        fraction of the part's size (the jaws must press to hold)
    reach : float, how much further (a fraction of the part's size) the simulation's jaws
        close while one of them does not touch the part yet: a gripper closes until it
        grips, so a jaw mounted or made a little off still meets the part (with the
        closing stopped at the design's separation alone, a right jaw mounted 0.5 % of the
        size higher stopped short of a sloped face it should press)
    """

    frames: int = 12
    squeeze: float = 0.002
    reach: float = 0.02

    sim_stages = (("close", None),)

    def scene_frames(self, view: SceneView) -> list[FrameSpec]:
        x_l, x_r = view.final
        l_from, x_from = view.motion.x_left[-1], view.motion.x_right[-1]
        return [
            FrameSpec(view.theta_d, (1 - a) * l_from + a * x_l, (1 - a) * x_from + a * x_r, "close")
            for a in np.linspace(0.0, 1.0, self.frames)[1:]
        ]

    def control(self, view: SimView) -> Closing | None:
        target = view.final_separation - self.squeeze * view.size
        if view.separation > target:
            return (view.speed, view.speed)
        if _short_of_grip(view, target - self.reach * view.size):
            return (view.speed, view.speed)
        return None


@dataclass(frozen=True)
class Lower(SchedulePhase):
    """The landing on the next face (docs/model.md §3.5): after the fall the part may rest
    on P and the pushing tip A′, which lies under the landing edge; the jaws open
    (symmetrically, ``speedup`` times the closing speed) until the left jaw has moved back
    ``lowering`` (the design's: from the drive's stop to where A′ passes the edge's far
    vertex) and ``excess`` of it and ``margin`` of the part's size more — a jaw 10 % slower
    than the other stopped short of the vertex with 2 % alone, and the part stayed on A′ (5
    of 19 generated triangles' designs) — and wait ``settle`` seconds while the part, following
    A′ down, drops onto its face.  In the jaw motion (pivot frame) the left jaw keeps A′ on
    the edge up to there as in the fall — relative to the part it makes no difference
    whether the jaw moves back or P slides — so the phase turns the part through no angle
    of its own; a phase with nothing to lower (``lowering`` 0) is over at once.

    Attributes
    ----------
    excess : float, how much further than needed the left jaw moves back, as a share of
        the lowering
    margin : float, and how much further still (part sizes)
    settle : float, seconds the jaws rest once open
    speedup : float, how much faster than they close the jaws open (a gripper opens at
        its full speed; the part follows the left jaw down by gravity or drops ahead of it)
    """

    excess: float = 0.25
    margin: float = 0.02
    settle: float = 1.0
    speedup: float = 4.0

    sim_stages = (("lower", None),)

    def rebound_floor(self, view: SimView) -> float | None:
        """The part tumbles onto its face under gravity alone here (the jaws only move
        away), sliding on A′ and over the landing edge's far vertex: it may rebound where
        it strikes the tip or the table, but it must not come back past θ_t (it would
        fall back onto its first face), the landing's condition (docs/model.md §3.5)."""
        return view.fall_floor

    def control(self, view: SimView) -> Closing | None:
        if view.lowering <= 0:
            return None
        # each jaw moves back at the opening speed for as long as the distance takes
        fast = self.speedup * view.speed
        opening = ((1 + self.excess) * view.lowering + self.margin * view.size) / fast
        if view.t < view.since + opening:
            return (-fast, -fast)
        if view.t < view.since + opening + self.settle:
            return (0.0, 0.0)
        return None


def _short_of_grip(view: SimView, limit: float) -> bool:
    """A gripper grips with a force, not at a separation: while a jaw does not touch the
    part yet (one made or mounted a little off), the jaws close on, down to ``limit``."""
    return not {"left", "right"} <= view.touching and view.separation > limit


@dataclass(frozen=True)
class Hold(SchedulePhase):
    """The jaws hold before the simulation judges the grasp: still, as long as both touch
    the part; a gripper holds with a force, so while one does not, both close on (at most
    ``reach`` of the part's size past the design's separation, as in :class:`Close`).

    Attributes
    ----------
    seconds : float
    reach : float, a fraction of the part's size
    """

    seconds: float = 1.0
    reach: float = 0.02

    sim_stages = (("hold", None),)

    def control(self, view: SimView) -> Closing | None:
        if view.t >= view.since + self.seconds:
            return None
        if _short_of_grip(view, view.final_separation - self.reach * view.size):
            return (view.speed, view.speed)
        return (0.0, 0.0)


# ---------- the schedule ----------


@dataclass(frozen=True)
class ClosingSchedule:
    """How the gripper closes on a design: its phases in order and the shared parameters.

    Attributes
    ----------
    phases : tuple of SchedulePhase, in order (the first says where the simulation starts)
    speed : float, each jaw's closing speed in the simulation, part sizes per second
    motion_frames : int, about how many samples of the jaw motion the animation shows
    """

    phases: tuple[SchedulePhase, ...] = (Drive(), Dwell(), Close(), Hold())
    speed: float = 0.02
    motion_frames: int = 240

    def __post_init__(self) -> None:
        if not self.phases or not all(isinstance(p, SchedulePhase) for p in self.phases):
            raise InvalidArgumentError(
                f"phases: expected SchedulePhase values, got {self.phases!r}", field="phases"
            )
        if not (math.isfinite(self.speed) and self.speed > 0):
            raise InvalidArgumentError(
                f"speed: expected a speed > 0, got {self.speed!r}", field="speed"
            )
        if int(self.motion_frames) != self.motion_frames or self.motion_frames < 2:
            raise InvalidArgumentError(
                f"motion_frames: expected a whole number >= 2, got {self.motion_frames!r}",
                field="motion_frames",
            )

    def landing(self, overtravel_deg: float = 1.0) -> ClosingSchedule:
        """This schedule for a landing on the next face: with a :class:`Lower` phase before
        its :class:`Close` (unchanged when it has one), and its :class:`Drive` going on at
        least ``overtravel_deg`` past θ_t, where a landing's drive ends (docs/model.md
        §3.5). Short of θ_t the part falls back onto its first face, and a toppling tip
        made off its height moves where the drive leaves the part by about 1–4° per 1 % of
        the part's size (generated triangles), so the design's tip tolerance is capped to
        keep it half the overtravel past θ_t (:func:`~jawopt.design.engine.
        landing_tip_tolerance`). On 60 generated triangles at 10° (19 designs) 1° and 3°
        passed every friction corner alike, and under the making errors 12 and 11 of 19:
        the longer drive closes on a part already tumbling ahead; 1° is the default.
        """
        phases = tuple(
            dataclasses.replace(p, overtravel_deg=max(p.overtravel_deg, overtravel_deg))
            if isinstance(p, Drive)
            else p
            for p in self.phases
        )
        if not any(isinstance(p, Lower) for p in phases):
            at = next((k for k, p in enumerate(phases) if isinstance(p, Close)), len(phases))
            phases = (*phases[:at], Lower(), *phases[at:])
        return dataclasses.replace(self, phases=phases)

    def override(self, **values: Any) -> ClosingSchedule:
        """This schedule with parameters replaced by name — the schedule's own (``speed``,
        ``motion_frames``) or those of every phase that has one (``dwell``, ``squeeze``,
        ``seconds``, …); a name nothing has is an error."""
        own = {f.name for f in dataclasses.fields(self)} - {"phases"}
        phases = []
        used = set(values) & own
        for p in self.phases:
            names = {f.name for f in dataclasses.fields(p)} & set(values)
            used |= names
            phases.append(dataclasses.replace(p, **{n: values[n] for n in names}))
        unknown = sorted(set(values) - used)
        if unknown:
            raise InvalidArgumentError(
                f"override: no parameter {unknown} in the schedule; expected one of "
                f"{sorted(own | {f.name for p in self.phases for f in dataclasses.fields(p)})}",
                field=unknown[0],
            )
        return dataclasses.replace(
            self, phases=tuple(phases), **{n: values[n] for n in set(values) & own}
        )


DEFAULT_SCHEDULE = ClosingSchedule()
"""Close to θ_end, dwell while the part falls, close onto the final grasp, hold."""
CLOSING_FALL = ClosingSchedule((Drive(), ClosingFall(), Close(), Hold()))
"""As the default, with the right jaw closing on during the fall (:class:`ClosingFall`).
The designs' certification notes assume the default's dwell."""
SCHEDULES: dict[str, ClosingSchedule] = {"dwell": DEFAULT_SCHEDULE, "closing-fall": CLOSING_FALL}
"""The named schedules (``jawopt solve --schedule``): the default dwell, and the fall with
the right jaw closing on (investigated, not better: docs/simulation.md, "Schedules")."""
