"""An independent check of a design: a 2-D rigid-body simulation of the whole closing.

pymunk (Chipmunk2D) with a static table, the part as a dynamic polygon (its mass, COM and
moment of inertia), and the two jaws as kinematic bodies carrying the designed plate and
modules.  The gripper is position-controlled the way a real one would run this design:

1. both jaws close symmetrically at ``speed`` until their separation is the design's at
   θ_end (the end of the driven toppling, where the toppling tip lets go);
2. they dwell for ``dwell`` seconds while gravity carries the part on (the fall);
3. they close again to the final grasp's separation, less a small squeeze, and hold.

Friction is set per contact pair: the part's shape has friction 1 and pymunk multiplies
the two shapes' values, so table–part contacts get μ_s and jaw–part contacts μ_t.

A run passes when the part ends within ``tolerance_deg`` of θ_d, touching both jaws,
without having turned back (below its running maximum) or past θ_d by more than the
tolerance on the way.  Reported: the final angle, the peak penetration, when each phase
began.  Everything is in the engine's canonical frame (pivot P at the origin at t = 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from jawopt.design.engine import DesignResult
from jawopt.design.scene import design_scene

__all__ = ["SimulationOptions", "SimulationResult", "simulate_corners", "simulate_design"]


@dataclass(frozen=True)
class SimulationOptions:
    """Attributes
    ----------
    speed : float or None, each jaw's closing speed (default 2 % of the part's size per s)
    gravity : float or None, (default 50 part sizes per s², so the closing is slow: one
        part size of travel takes as long as a fall of 625 sizes)
    dt : float, time step (s)
    dwell : float, seconds the jaws rest after the driven toppling
    tolerance_deg : float, the pass band around θ_d, and the allowed turning back
    squeeze : float, final closing past the design's separation, as a fraction of the
        part's size (the jaws must press to hold)
    trajectory : bool, keep (t, θ, x_P, z_P, x_L, x_R) every 10 steps
    """

    speed: float | None = None
    gravity: float | None = None
    dt: float = 1.0 / 400.0
    dwell: float = 1.5
    tolerance_deg: float = 2.0
    squeeze: float = 0.002
    trajectory: bool = False


@dataclass(frozen=True)
class SimulationResult:
    """One simulated closing.

    Attributes
    ----------
    passed : bool
    reason : str, why it failed ("" when it passed)
    final_angle_deg, target_deg : float
    peak_penetration : float, deepest contact overlap seen (instance units)
    phase_times : dict phase -> seconds, when each began ("push": A′ touches; "topple": A
        touches; "dwell"; "close"; "hold")
    mu_s, mu_t : float, the friction values of this run
    trajectory : tuple of (t, θ_deg, x_P, z_P, x_L, x_R), empty unless asked for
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
    scene = design_scene(result, k, frames=400)
    d = result.designs[k]
    part = result.report.part
    size = part.scale
    speed = options.speed if options.speed is not None else 0.02 * size
    g = options.gravity if options.gravity is not None else 50.0 * size
    target = math.degrees(result.report.theta_d)

    space = pymunk.Space()
    space.gravity = (0.0, -g)
    space.iterations = 60
    space.collision_slop = 1e-4 * size
    table = pymunk.Segment(space.static_body, (-20 * size, 0.0), (20 * size, 0.0), 0.0)
    table.friction = mu_s
    space.add(table)

    verts = [tuple(v - part.com) for v in part.vertices]
    mass = 1.0
    body = pymunk.Body(mass, pymunk.moment_for_poly(mass, verts))
    body.position = tuple(part.com)
    shape = pymunk.Poly(body, verts, radius=0.0)
    shape.friction = 1.0
    space.add(body, shape)

    # the jaws start clear of the part: the left one a little closer, so that its tip
    # touches first (the pushing phase), the right one further out
    motion = [f for f in scene["frames"] if f["phase"] in ("topple", "fall")]
    gap = 0.1 * size
    jaws = {}
    for key, sign, start in (
        ("left", -1.0, motion[0]["left"] - gap),
        ("right", 1.0, motion[0]["right"] + 2 * gap),
    ):
        jb = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        jb.position = (start, 0.0)
        jaw = scene[key]
        x0 = jaw["plate"]
        thick = 0.12 * size
        polys = [
            [
                (x0, 0.0),
                (x0 + sign * thick, 0.0),
                (x0 + sign * thick, scene["top"]),
                (x0, scene["top"]),
            ]
        ]
        polys += [m["polygon"] for m in jaw["modules"]]
        shapes = []
        for poly in polys:
            ps = pymunk.Poly(jb, [tuple(p) for p in poly], radius=0.0)
            ps.friction = mu_t
            shapes.append(ps)
        space.add(jb, *shapes)
        jaws[key] = (jb, shapes)

    theta_end = math.degrees(d.theta_end)
    at_end = min(motion, key=lambda f: abs(f["theta_deg"] - theta_end))
    sep_dwell = at_end["right"] - at_end["left"]
    sep_final = scene["right"]["final"] - scene["left"]["final"] - options.squeeze * size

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

    phase, times = "approach", {}
    theta_max = 0.0
    penetration = 0.0
    traj = []
    t = 0.0
    t_limit = 4 * (abs(jaws["right"][0].position.x - jaws["left"][0].position.x) / speed) + 10
    dwell_until = None
    reason = ""
    step = 0
    while t < t_limit:
        sep = jaws["right"][0].position.x - jaws["left"][0].position.x
        if phase in ("approach", "push", "topple"):
            v = speed if sep > sep_dwell else 0.0
            if v == 0.0:
                phase, dwell_until = "dwell", t + options.dwell
                times["dwell"] = t
        elif phase == "dwell":
            v = 0.0
            if t >= dwell_until:
                phase = "close"
                times["close"] = t
        elif phase == "close":
            v = speed if sep > sep_final else 0.0
            if v == 0.0:
                phase = "hold"
                times["hold"] = t
                hold_until = t + 1.0
        else:
            v = 0.0
            if t >= hold_until:
                break
        jaws["left"][0].velocity = (v, 0.0)
        jaws["right"][0].velocity = (-v, 0.0)
        space.step(options.dt)
        t += options.dt
        step += 1
        theta = math.degrees(body.angle)
        who, deepest = contacts()
        penetration = max(penetration, deepest)
        if phase == "approach" and "left" in who:
            phase = "push"
            times["push"] = t
        if phase == "push" and "right" in who:
            phase = "topple"
            times["topple"] = t
        theta_max = max(theta_max, theta)
        if not reason and theta < theta_max - options.tolerance_deg:
            reason = (
                f"the part turned back from {theta_max:.2f}° to {theta:.2f}° at "
                f"t = {t:.2f} s ({phase})"
            )
        if not reason and theta > target + options.tolerance_deg:
            reason = f"the part overshot θ_d: {theta:.2f}° > {target:.2f}° at t = {t:.2f} s"
        if options.trajectory and step % 10 == 0:
            pivot = body.local_to_world((-part.com[0], -part.com[1]))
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
    who, _ = contacts()
    held = {"left", "right"} <= who
    if not reason and abs(final - target) > options.tolerance_deg:
        reason = (
            f"the part ended at {final:.2f}°, not within {options.tolerance_deg:g}° of "
            f"θ_d = {target:.2f}°"
        )
    if not reason and not held:
        reason = "the jaws do not both hold the part at the end"
    if not reason and "topple" not in times:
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
    )


def simulate_corners(
    result: DesignResult,
    instance,
    k: int = 0,
    *,
    options: SimulationOptions = SimulationOptions(),
) -> list[SimulationResult]:
    """The design at the corners of the friction ranges: μ_s ∈ {low, max} (a small table
    friction, 5 % of the maximum, stands for 0: on a frictionless table nothing holds a
    leaning part while the jaws dwell) and μ_t ∈ {min, max}."""
    f = instance.friction
    corners = sorted(
        {
            (0.05 * f.mu_s_max, f.mu_t_min),
            (0.05 * f.mu_s_max, f.mu_t_max),
            (f.mu_s_max, f.mu_t_min),
            (f.mu_s_max, f.mu_t_max),
        }
    )
    return [simulate_design(result, k, mu_s=ms, mu_t=mt, options=options) for ms, mt in corners]
