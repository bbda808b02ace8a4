"""A design as drawable geometry: module polygons, plates, tips and the motion's frames.

One geometry module for every picture of a design (the web page draws the JSON this
produces; renderers draw the same polygons).  Everything is in the engine's canonical
frame: the part placed on its support edge at θ = 0 with the pivot P at the origin, and
turned by θ counter-clockwise about P; each jaw's polygons are in its own frame (its tip
at x = 0), drawn at the jaw's position X(θ) in the pivot frame.  ``mirrored`` says that
the instance's rotation is clockwise, so a picture in the user's frame flips x.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from jawopt.design.engine import Design, DesignResult
from jawopt.design.schedule import FrameSpec, SceneView
from jawopt.design.segments import Module
from jawopt.mechanics.analysis import inside_thales
from jawopt.mechanics.contacts import edge_at

__all__ = [
    "DesignScene",
    "Frame",
    "JawScene",
    "ModuleShape",
    "PLATE_THICKNESS",
    "PartScene",
    "Thales",
    "design_scene",
    "part_scene",
    "plate_thickness",
]

Point = tuple[float, float]

PLATE_THICKNESS = 0.12
"""The jaws' plates are this fraction of the part's size thick (every picture, the CAD
files and the simulation; the web page's app.js draws them at the same fraction)."""


def plate_thickness(scale: float) -> float:
    """The plates' thickness for a part of size ``scale``."""
    return PLATE_THICKNESS * scale


def _r(x: float) -> float:
    return round(float(x), 9)


def _pts(points: ArrayLike) -> tuple[Point, ...]:
    return tuple((_r(x), _r(z)) for x, z in np.asarray(points, dtype=float).reshape(-1, 2))


def _lists(points: Iterable[Point]) -> list[list[float]]:
    return [list(p) for p in points]


@dataclass(frozen=True)
class Thales:
    """The Thales circle over a triangle's support edge, and whether the apex is inside."""

    center: Point
    radius: float
    apex_inside: bool

    def to_dict(self) -> dict[str, Any]:
        return {"center": list(self.center), "radius": self.radius, "apex_inside": self.apex_inside}


@dataclass(frozen=True)
class PartScene:
    """The part in the canonical frame (coordinates rounded to 1e-9, angles in degrees).

    Attributes
    ----------
    vertices : tuple of (x, z), the placed part
    com : (x, z)
    theta_t_deg, theta_d_deg, theta_max_deg : float
    mirrored : bool, the instance turns clockwise (a picture in the user's frame flips x)
    scale : float, the part's size
    thales : Thales or None (triangles only)
    """

    vertices: tuple[Point, ...]
    com: Point
    theta_t_deg: float
    theta_d_deg: float
    theta_max_deg: float
    mirrored: bool
    scale: float
    thales: Thales | None

    def to_dict(self) -> dict[str, Any]:
        """The wire format (the web API's ``part``)."""
        return {
            "vertices": _lists(self.vertices),
            "com": list(self.com),
            "theta_t_deg": self.theta_t_deg,
            "theta_d_deg": self.theta_d_deg,
            "theta_max_deg": self.theta_max_deg,
            "mirrored": self.mirrored,
            "scale": self.scale,
            "thales": None if self.thales is None else self.thales.to_dict(),
        }


@dataclass(frozen=True)
class ModuleShape:
    """One module of a jaw, in the jaw's frame (its tip at x = 0).

    Attributes
    ----------
    kind : "flush" or "tip" (the dedicated toppling-tip module)
    edge : int or None, the part edge a flush module lies on (canonical numbering)
    z : (z_lo, z_hi)
    polygon : four (x, z) corners: plate-bottom, face-bottom, face-top, plate-top
    contact_length : float or None (a tip module has none)
    """

    kind: str
    edge: int | None
    z: tuple[float, float]
    polygon: tuple[Point, ...]
    contact_length: float | None = None

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"kind": self.kind, "edge": self.edge, "z": list(self.z)}
        if self.contact_length is not None:
            out["contact_length"] = self.contact_length
        out["polygon"] = _lists(self.polygon)
        return out


@dataclass(frozen=True)
class JawScene:
    """One jaw: its modules and plate in its own frame, its tip and final position.

    Attributes
    ----------
    modules : tuple of ModuleShape
    plate : float, the plate's x (its face toward the part) in the jaw frame
    tip : (x, z), the tip in the jaw frame
    final : float, the jaw's position in the final grasp (pivot frame)
    back : float, −1 for the left jaw, +1 for the right: the side the plate's thickness goes
        (not part of the wire format)
    """

    modules: tuple[ModuleShape, ...]
    plate: float
    tip: Point
    final: float
    back: float

    def plate_outline(self, top: float, thickness: float, at: float | None = None) -> list[Point]:
        """The plate's rectangle from the table up to ``top``: bottom-front, bottom-back,
        top-back, top-front; in the jaw frame, or with the jaw ``at`` that position."""
        x0 = self.plate if at is None else at + self.plate
        x1 = x0 + self.back * thickness
        return [(x0, 0.0), (x1, 0.0), (x1, top), (x0, top)]

    def to_dict(self) -> dict[str, Any]:
        return {
            "modules": [m.to_dict() for m in self.modules],
            "plate": self.plate,
            "tip": list(self.tip),
            "final": self.final,
        }


@dataclass(frozen=True)
class Frame:
    """The jaws at one moment: θ (degrees), their positions in the pivot frame, the phase.

    ``of_motion``: a sample of the jaw motion (not an approach or closing step); not part of
    the wire format.
    """

    theta_deg: float
    left: float
    right: float
    phase: str
    of_motion: bool = False

    def to_dict(self) -> dict[str, Any]:
        return {
            "theta_deg": self.theta_deg,
            "left": self.left,
            "right": self.right,
            "phase": self.phase,
        }


@dataclass(frozen=True)
class DesignScene:
    """One design as geometry (coordinates rounded to 1e-9).

    Attributes
    ----------
    rank : int, from 1
    objective, closure_margin, tolerance : float
    pair : (i, j), the tip edges
    tip_module : str, "flush on e_j" or "dedicated"
    z_toppling_tolerance : (lo, hi)
    top : float, the plates' height
    left, right : JawScene
    frames : tuple of Frame, the closing as the schedule runs it
    """

    rank: int
    objective: float
    closure_margin: float
    pair: tuple[int, int]
    tip_module: str
    tolerance: float
    z_toppling_tolerance: tuple[float, float]
    top: float
    left: JawScene
    right: JawScene
    frames: tuple[Frame, ...]

    @property
    def motion_frames(self) -> tuple[Frame, ...]:
        """The frames sampled from the jaw motion (the toppling and the fall)."""
        return tuple(f for f in self.frames if f.of_motion)

    def final_frame(self) -> Frame:
        """The jaws in the final grasp."""
        return Frame(self.frames[-1].theta_deg, self.left.final, self.right.final, "final grasp")

    def to_dict(self) -> dict[str, Any]:
        """The wire format (one of the web API's ``scenes``)."""
        return {
            "rank": self.rank,
            "objective": self.objective,
            "closure_margin": self.closure_margin,
            "pair": list(self.pair),
            "tip_module": self.tip_module,
            "tolerance": self.tolerance,
            "z_toppling_tolerance": list(self.z_toppling_tolerance),
            "top": self.top,
            "left": self.left.to_dict(),
            "right": self.right.to_dict(),
            "frames": [f.to_dict() for f in self.frames],
        }


def part_scene(result: DesignResult) -> PartScene:
    """The part (canonical frame), its COM, θ_t, θ_d and, for a triangle whose apex lies
    inside the Thales circle over the support edge, that circle (docs/model.md §8)."""
    report = result.report
    part = report.part
    thales = None
    if part.n == 3:
        length = float(part.vertices[1][0])
        thales = Thales((_r(length / 2), 0.0), _r(length / 2), inside_thales(part))
    return PartScene(
        vertices=_pts(part.vertices),
        com=_pts(part.com)[0],
        theta_t_deg=_r(math.degrees(report.theta_t)),
        theta_d_deg=_r(math.degrees(report.theta_d)),
        theta_max_deg=_r(math.degrees(report.theta_max)),
        mirrored=report.mirrored,
        scale=_r(part.scale),
        thales=thales,
    )


def design_scene(result: DesignResult, k: int, *, frames: int | None = None) -> DesignScene:
    """Design ``k`` (0 = best) of ``result`` as geometry.

    The jaws (``left``, ``right``: modules in the jaw's frame, each with its kind, edge and
    heights; the plate's x in the jaw frame; the tip point; the jaw's position in the final
    grasp) and ``frames``: the closing as the design's schedule runs it
    (:mod:`jawopt.design.schedule`), with the jaw motion shown at about ``frames`` samples
    (default: the schedule's ``motion_frames``), each frame θ, the jaws' positions in the
    pivot frame and the phase.  The default schedule's phases: "approach" (the jaws close
    in at θ = 0), "topple", "fall", "close" (the final closing at θ_d).
    """
    d: Design = result.designs[k]
    report = result.report
    part, theta_d = report.part, report.theta_d
    canon = {v: c for c, v in report.edge_labels.items()}  # user label -> canonical edge
    top = float(np.max(np.hypot(*part.vertices.T))) * 1.1  # plates as tall as the part turns

    def modules(
        segments: Iterable[Module], x_final: float, plate: float
    ) -> tuple[ModuleShape, ...]:
        out = []
        for s in segments:
            if s.is_tip and s.jaw == "L":  # a pushing-tip module: face from A′ up and back
                poly = [
                    (plate, s.z_lo),
                    (0.0, s.z_lo),
                    (-d.left_tip_setback, s.z_hi),
                    (plate, s.z_hi),
                ]
                out.append(ModuleShape("tip", None, (_r(s.z_lo), _r(s.z_hi)), _pts(poly)))
                continue
            if s.is_tip:  # the dedicated tip module: face from A down to the set-back corner
                poly = [
                    (plate, s.z_lo),
                    (d.tip_setback, s.z_lo),
                    (0.0, s.z_hi),
                    (plate, s.z_hi),
                ]
                out.append(ModuleShape("tip", None, (_r(s.z_lo), _r(s.z_hi)), _pts(poly)))
                continue
            e = edge_at(part, canon[s.edge], theta_d)
            f_lo = float(e.point_at_height(s.z_lo)[0]) - x_final
            f_hi = float(e.point_at_height(s.z_hi)[0]) - x_final
            poly = [(plate, s.z_lo), (f_lo, s.z_lo), (f_hi, s.z_hi), (plate, s.z_hi)]
            out.append(
                ModuleShape("flush", s.edge, (_r(s.z_lo), _r(s.z_hi)), _pts(poly), _r(s.length))
            )
        return tuple(out)

    m = d.motion
    schedule = m.schedule
    frames = schedule.motion_frames if frames is None else frames
    x_l, x_r = d.x_final
    idx = np.unique(
        np.linspace(0, len(m.thetas) - 1, min(frames, len(m.thetas))).round().astype(int)
    )
    seq: list[FrameSpec] = []
    for p, phase in enumerate(schedule.phases):
        seq += phase.scene_frames(SceneView(m, idx, p, part.scale, theta_d, (x_l, x_r)))
    return DesignScene(
        rank=k + 1,
        objective=_r(d.objective),
        closure_margin=_r(d.closure.margin),
        pair=(d.pair[0], d.pair[1]),
        tip_module=d.tip_module,
        tolerance=_r(d.tolerance),
        z_toppling_tolerance=(_r(d.z_a_tolerance[0]), _r(d.z_a_tolerance[1])),
        top=_r(top),
        left=JawScene(
            modules(d.left, x_l, d.plates[0]), _r(d.plates[0]), (0.0, _r(d.z_ap)), _r(x_l), -1.0
        ),
        right=JawScene(
            modules(d.right, x_r, d.plates[1]), _r(d.plates[1]), (0.0, _r(d.z_a)), _r(x_r), 1.0
        ),
        frames=tuple(
            Frame(_r(math.degrees(f.theta)), _r(f.x_left), _r(f.x_right), f.phase, f.of_motion)
            for f in seq
        ),
    )
