"""An independent check of a design: a 2-D rigid-body simulation of the whole closing.

pymunk (Chipmunk2D) with a static table, the part as a dynamic polygon (its mass, COM and
moment of inertia), and the two jaws as kinematic bodies carrying the designed plate and
modules.  The gripper is position-controlled the way a real one would run this design,
following the design's closing schedule (:mod:`jawopt.design.schedule`; each phase says
how it drives the jaws).  The default one:

1. both jaws close symmetrically at ``speed`` until their separation is the design's at
   θ_end (the end of the driven toppling, where the toppling tip lets go);
2. they dwell for ``dwell`` seconds while gravity carries the part on (the fall);
3. they close again to the final grasp's separation, less a small squeeze, and hold.

Friction is set per contact pair: the part's shape has friction 1 and pymunk multiplies
the two shapes' values, so table–part contacts get μ_s and jaw–part contacts μ_t.

A run passes when the part ends within ``tolerance_deg`` of θ_d, touching both jaws,
without having turned back (below its running maximum) or past θ_d by more than the
tolerance on the way — except where the schedule lets the part tumble under gravity alone
(a landing on the next face: in the dwell and the lowering, and in the drive once the part
is past the drive's stop angle): there it may rebound but must not come back
past θ_t (``SchedulePhase.rebound_floor``; the largest rebound is reported). Reported:
the final angle, the peak penetration, when each phase began.  Everything is in the
engine's canonical frame (pivot P at the origin at t = 0).
"""

from __future__ import annotations

import collections
import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from jawopt.design.engine import DesignResult
from jawopt.design.scene import DesignScene, design_scene, plate_thickness

__all__ = [
    "NOMINAL",
    "Perturbation",
    "SimulationOptions",
    "SimulationResult",
    "friction_corners",
    "perturbations",
    "simulate_corners",
    "simulate_design",
    "simulate_perturbed",
]


@dataclass(frozen=True)
class Perturbation:
    """A making or placing error the simulation applies to a design (lengths in the
    instance's units; the design itself is unchanged).

    Attributes
    ----------
    label : str, what it is, in words
    jaw_dz : (left, right), each whole jaw mounted this much higher (all its modules)
    tip_dz : float, the right jaw's dedicated toppling-tip module alone made this much
        higher (the toppling tip A off its designed height; its other modules in place)
    com_shift : (dx, dz), the part's true centre of mass off the one it was designed for
    speed_ratio : (left, right), each jaw's closing speed as a multiple of the nominal one
        (asymmetric closing)
    """

    label: str = "nominal"
    jaw_dz: tuple[float, float] = (0.0, 0.0)
    tip_dz: float = 0.0
    com_shift: tuple[float, float] = (0.0, 0.0)
    speed_ratio: tuple[float, float] = (1.0, 1.0)


NOMINAL = Perturbation()


@dataclass(frozen=True)
class SimulationOptions:
    """Attributes
    ----------
    speed : float or None, each jaw's closing speed (default: the schedule's, 2 % of the
        part's size per s)
    gravity : float or None, (default 50 part sizes per s², so the closing is slow: one
        part size of travel takes as long as a fall of 625 sizes)
    dt : float, time step (s)
    dwell : float or None, seconds the jaws rest after the driven toppling (default: the
        schedule's, 1.5 s)
    tolerance_deg : float, the pass band around θ_d, and the allowed turning back
    squeeze : float or None, final closing past the design's separation, as a fraction of
        the part's size (the jaws must press to hold; default: the schedule's, 0.002)
    trajectory : bool, keep (t, θ, x_P, z_P, x_L, x_R) every 10 steps
    perturbation : Perturbation, a making or placing error to apply (none by default)

    The phases and their other parameters are the design's closing schedule's
    (``Design.motion.schedule``, :data:`jawopt.design.schedule.DEFAULT_SCHEDULE`).
    """

    speed: float | None = None
    gravity: float | None = None
    dt: float = 1.0 / 400.0
    dwell: float | None = None
    tolerance_deg: float = 2.0
    squeeze: float | None = None
    trajectory: bool = False
    perturbation: Perturbation = NOMINAL


@dataclass(frozen=True)
class SimulationResult:
    """One simulated closing.

    Attributes
    ----------
    passed : bool
    reason : str, why it failed ("" when it passed)
    final_angle_deg, target_deg : float
    peak_penetration : float, deepest contact overlap seen (instance units)
    phase_times : dict phase -> seconds, when each began after the start (the schedule's
        names; the default's: "push": A′ touches; "topple": A touches; "dwell"; "close";
        "hold")
    mu_s, mu_t : float, the friction values of this run
    trajectory : tuple of (t, θ_deg, x_P, z_P, x_L, x_R), empty unless asked for
    corner : str, which corner of the friction ranges this run is (set by
        :func:`simulate_corners`, e.g. "table low, jaw max"; "" for a single run)
    rebound_deg : float, the largest turn back of the part where the schedule allows one
        (a landing's tumble onto its face: not past θ_t), 0 elsewhere
    """

    passed: bool
    reason: str
    final_angle_deg: float
    target_deg: float
    peak_penetration: float
    phase_times: dict[str, float]
    mu_s: float
    mu_t: float
    trajectory: tuple[tuple[float, ...], ...] = field(default=(), repr=False)
    corner: str = ""
    rebound_deg: float = 0.0


def simulate_design(
    result: DesignResult,
    k: int = 0,
    *,
    mu_s: float,
    mu_t: float,
    options: SimulationOptions = SimulationOptions(),
) -> SimulationResult:
    """Simulate design ``k`` of ``result`` at one pair of friction values."""
    import pymunk

    if not result.designs:
        raise ValueError("no design to simulate: " + result.diagnosis())
    scene = design_scene(result, k, frames=_FRAMES)
    d = result.designs[k]
    part = result.report.part
    size = part.scale
    overrides = {"dwell": options.dwell, "squeeze": options.squeeze}
    schedule = d.motion.schedule.override(
        **{name: v for name, v in overrides.items() if v is not None}
    )
    speed = options.speed if options.speed is not None else schedule.speed * size
    g = options.gravity if options.gravity is not None else 50.0 * size
    target = math.degrees(result.report.theta_d)
    landing = d.motion.slide_off is not None  # the part tumbles onto its next face
    view = _View(
        scene,
        speed,
        size,
        d.motion.theta_stop,
        _lowering(part, d.motion),
        result.report.theta_t if landing else None,
    )

    space = pymunk.Space()
    space.gravity = (0.0, -g)
    space.iterations = 60
    space.collision_slop = 1e-4 * size
    table = pymunk.Segment(space.static_body, (-20 * size, 0.0), (20 * size, 0.0), 0.0)
    table.friction = mu_s
    space.add(table)

    err = options.perturbation
    com = part.com + np.asarray(err.com_shift, dtype=float)  # where the mass really is
    verts = [tuple(v - com) for v in part.vertices]
    mass = 1.0
    body = pymunk.Body(mass, pymunk.moment_for_poly(mass, verts))
    body.position = (float(com[0]), float(com[1]))
    shape = pymunk.Poly(body, verts, radius=0.0)
    shape.friction = 1.0
    space.add(body, shape)

    # the jaws start clear of the part where the schedule's first phase puts them (the
    # default: the left one a little closer, so that its tip touches first — the pushing
    # phase — the right one further out)
    jaws = {}
    thick = plate_thickness(size)
    starts = schedule.phases[0].sim_start(view)
    for n, (key, start) in enumerate(zip(("left", "right"), starts, strict=True)):
        jb = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        jb.position = (start, err.jaw_dz[n])
        jaw = scene.left if key == "left" else scene.right
        polys: list[Sequence[tuple[float, float]]] = [jaw.plate_outline(scene.top, thick)]
        polys += [
            [(x, z + err.tip_dz) for x, z in m.polygon]
            if key == "right" and m.kind == "tip" and err.tip_dz
            else m.polygon
            for m in jaw.modules
        ]
        shapes = []
        for poly in polys:
            ps = pymunk.Poly(jb, [tuple(p) for p in poly], radius=0.0)
            ps.friction = mu_t
            shapes.append(ps)
        space.add(jb, *shapes)
        jaws[key] = (jb, shapes)

    owner = {s: key for key in jaws for s in jaws[key][1]}
    owner[table] = "table"

    def contacts() -> tuple[set[str], float]:
        """Who touches the part now, and the deepest overlap of its contacts."""
        who, deepest = set(), 0.0

        def visit(arb):
            nonlocal deepest
            other = arb.shapes[1] if arb.shapes[0] is shape else arb.shapes[0]
            pts = arb.contact_point_set.points
            if pts:
                who.add(owner.get(other, "?"))
                deepest = max(deepest, *(-p.distance for p in pts))

        body.each_arbiter(visit)
        return who, deepest

    phases = schedule.phases
    current, stage = 0, 0  # the phase running and its stage (sim_stages)
    phase, times = phases[0].sim_stages[0][0], {}
    theta_max = 0.0
    rebound = 0.0  # the largest turn back where the schedule allows one (a landing)
    penetration = 0.0
    traj = []
    t = 0.0
    t_limit = 4 * (abs(jaws["right"][0].position.x - jaws["left"][0].position.x) / speed) + 10
    t_limit += 4 * view.lowering / speed  # a landing: the jaws open, then close as far again
    reason = ""
    step = 0
    # who touched the part in each of the last steps: a resting contact flickers in and out
    # of pymunk's arbiters from one step to the next, so the grip is judged over the last
    # quarter second, not at the last step alone
    recent: collections.deque[set[str]] = collections.deque(maxlen=max(1, round(0.25 / options.dt)))
    while t < t_limit:
        view.t = t
        view.separation = jaws["right"][0].position.x - jaws["left"][0].position.x
        closing = phases[current].control(view)
        if closing is None:  # the phase is over: the jaws stand still, the next one begins
            closing = (0.0, 0.0)
            if current + 1 == len(phases):
                break
            current, stage = current + 1, 0
            phase = phases[current].sim_stages[0][0]
            times[phase] = view.since = t
        jaws["left"][0].velocity = (closing[0] * err.speed_ratio[0], 0.0)
        jaws["right"][0].velocity = (-closing[1] * err.speed_ratio[1], 0.0)
        space.step(options.dt)
        t += options.dt
        step += 1
        theta = math.degrees(body.angle)
        who, deepest = contacts()
        recent.append(who)
        view.touching = frozenset(who)
        penetration = max(penetration, deepest)
        stages = phases[current].sim_stages
        while stage + 1 < len(stages) and stages[stage + 1][1] in who:  # a stage begins
            stage += 1
            phase = stages[stage][0]
            times[phase] = t
        theta_max = max(theta_max, theta)
        view.theta_peak = math.radians(theta_max)
        floor = phases[current].rebound_floor(view)
        if floor is None:
            if not reason and theta < theta_max - options.tolerance_deg:
                reason = (
                    f"the part turned back from {theta_max:.2f}° to {theta:.2f}° at "
                    f"t = {t:.2f} s ({phase})"
                )
        else:  # a landing's tumble: a rebound is allowed, a fall back past θ_t is not
            rebound = max(rebound, theta_max - theta)
            if not reason and theta < math.degrees(floor):
                reason = (
                    f"the part fell back past θ_t = {math.degrees(floor):.2f}° while it "
                    f"tumbled onto its face (to {theta:.2f}° at t = {t:.2f} s, {phase})"
                )
        if not reason and theta > target + options.tolerance_deg:
            reason = f"the part overshot θ_d: {theta:.2f}° > {target:.2f}° at t = {t:.2f} s"
        if options.trajectory and step % 10 == 0:
            pivot = body.local_to_world((-com[0], -com[1]))
            traj.append(
                (
                    t,
                    theta,
                    pivot.x,
                    pivot.y,
                    jaws["left"][0].position.x,
                    jaws["right"][0].position.x,
                )
            )
    final = math.degrees(body.angle)
    held = all(sum(jaw in w for w in recent) >= 0.5 * len(recent) for jaw in ("left", "right"))
    if not reason and abs(final - target) > options.tolerance_deg:
        reason = (
            f"the part ended at {final:.2f}°, not within {options.tolerance_deg:g}° of "
            f"θ_d = {target:.2f}°"
        )
    if not reason and not held:
        reason = "the jaws do not both hold the part at the end"
    if not reason and "topple" not in times:  # the default schedule's toppling stage
        reason = "the toppling tip never touched the part"
    return SimulationResult(
        passed=not reason,
        reason=reason,
        final_angle_deg=final,
        target_deg=target,
        peak_penetration=penetration,
        phase_times=times,
        mu_s=mu_s,
        mu_t=mu_t,
        trajectory=tuple(traj),
        rebound_deg=rebound,
    )


def _lowering(part: Any, motion: Any) -> float:
    """How far the left jaw moves back from the drive's stop until A′ passes the landing
    edge's far vertex (pivot frame; 0 without a landing): schedule.Lower's distance."""
    if motion.slide_off is None:
        return 0.0
    from jawopt.design.motion import left_track

    at = left_track(part, motion, np.array([motion.theta_stop, motion.slide_off]))
    return max(0.0, float(at[0] - at[1]))


_FRAMES = 400  # the scene's motion frames the simulation reads the design's separations from


class _View:
    """What the schedule's phases see of a running simulation (schedule.SimView)."""

    def __init__(
        self,
        scene: DesignScene,
        speed: float,
        size: float,
        theta_stop: float,
        lowering: float = 0.0,
        fall_floor: float | None = None,
    ):
        self.t = self.since = 0.0
        self.lowering, self.fall_floor = lowering, fall_floor
        self.theta_peak = 0.0
        self.separation = math.inf
        self.touching: frozenset[str] = frozenset()
        self.speed, self.size, self.theta_stop = speed, size, theta_stop
        self.final_separation = scene.right.final - scene.left.final
        self._motion = scene.motion_frames
        self._at: dict[float, float] = {}

    def separation_at(self, theta: float) -> float:
        """The design's separation at the motion frame nearest θ (radians)."""
        if theta not in self._at:
            deg = math.degrees(theta)
            f = min(self._motion, key=lambda f: abs(f.theta_deg - deg))
            self._at[theta] = f.right - f.left
        return self._at[theta]

    def first_frame(self) -> tuple[float, float]:
        return self._motion[0].left, self._motion[0].right


def friction_corners(
    instance: Any, table_range: tuple[float, float] | None = None
) -> list[tuple[str, float, float]]:
    """The corners of the friction ranges a design is simulated at: (label, μ_s, μ_t) for
    the table's low end and μ_s,max, each with μ_t,min and μ_t,max.  The table's range is
    ``table_range`` (a design's certified one) or the instance's; its low end, when 0, is
    simulated at 5 % of μ_s,max, which stands for 0 (pymunk's contacts do not settle on a
    perfectly frictionless table)."""
    f = instance.friction
    lo = f.mu_s_min if table_range is None else table_range[0]
    low = lo if lo > 0 else 0.05 * f.mu_s_max
    tables: tuple[tuple[str, float], ...] = (("table low", low), ("table max", f.mu_s_max))
    if lo > f.mu_s_max:  # a design certified only above the instance's range: its need
        tables = (("table needed", lo),)
    jaws = (
        (("jaw min", f.mu_t_min), ("jaw max", f.mu_t_max))
        if f.mu_t_min < f.mu_t_max
        else (("jaw", f.mu_t_max),)
    )
    out: dict[tuple[float, float], str] = {}
    for tl, ms in tables:
        for jl, mt in jaws:
            out.setdefault((ms, mt), f"{tl}, {jl}")
    return [(label, ms, mt) for (ms, mt), label in sorted(out.items())]


def simulate_corners(
    result: DesignResult,
    instance: Any,
    k: int = 0,
    *,
    options: SimulationOptions = SimulationOptions(),
) -> list[SimulationResult]:
    """The design at the corners of its certified friction ranges (:func:`friction_corners`
    of ``Design.table_range``), each run labelled with its corner; a design certified for
    none of the instance's table range at the table friction it needs
    (``Design.table_friction_needed``, above μ_s,max: "designs exist for μ_s ≥ …" is a
    promise too)."""
    d = result.designs[k]
    table = d.table_range
    if table is None and d.table_friction_needed > 0:
        table = (d.table_friction_needed, d.table_friction_needed)
    return [
        dataclasses.replace(
            simulate_design(result, k, mu_s=ms, mu_t=mt, options=options), corner=label
        )
        for label, ms, mt in friction_corners(instance, table)
    ]


def perturbations(
    result: DesignResult, k: int = 0, *, com_radius: float = 0.005
) -> list[Perturbation]:
    """The making and placing errors a design is checked against: its toppling tip at
    either end of the design's stated tolerance (the dedicated tip module alone moved; a
    tip flush on e_j is the top corner of a flush module and is not moved, nor is a tip
    whose stated tolerance is 0), the right jaw mounted half the tip margin higher or
    lower (all its modules), the centre of mass
    ``com_radius`` of the part's size off in four directions, and one jaw closing 10 %
    faster than the other (either way). (Placing the part off its place is no test here:
    the jaws close until their separation is the design's, so the push takes it up.)"""
    d = result.designs[k]
    size = result.report.part.scale
    r = com_radius * size
    tol = d.tolerance
    tips = (
        [
            Perturbation(f"toppling tip {tol:.3g} higher", tip_dz=tol),
            Perturbation(f"toppling tip {tol:.3g} lower", tip_dz=-tol),
        ]
        if d.tip_module == "dedicated" and tol > 1e-9 * size
        else []  # a flush tip moves with its module; a tolerance of 0 is no test
    )
    mount = 0.005 * size
    return [
        *tips,
        Perturbation(f"right jaw mounted {mount:.3g} higher", jaw_dz=(0.0, mount)),
        Perturbation(f"right jaw mounted {mount:.3g} lower", jaw_dz=(0.0, -mount)),
        *(
            Perturbation(f"COM off by {r:.3g} ({name})", com_shift=shift)
            for name, shift in (
                ("right", (r, 0.0)),
                ("left", (-r, 0.0)),
                ("up", (0.0, r)),
                ("down", (0.0, -r)),
            )
        ),
        Perturbation("left jaw 10 % faster", speed_ratio=(1.1, 0.9)),
        Perturbation("right jaw 10 % faster", speed_ratio=(0.9, 1.1)),
    ]


def simulate_perturbed(
    result: DesignResult,
    instance: Any,
    k: int = 0,
    *,
    errors: Sequence[Perturbation] | None = None,
    options: SimulationOptions = SimulationOptions(),
) -> list[tuple[Perturbation, list[SimulationResult]]]:
    """The design at the corners of its certified ranges (:func:`simulate_corners`) under
    each making or placing error (:func:`perturbations` by default)."""
    errors = perturbations(result, k) if errors is None else errors
    return [
        (
            err,
            simulate_corners(
                result, instance, k, options=dataclasses.replace(options, perturbation=err)
            ),
        )
        for err in errors
    ]
