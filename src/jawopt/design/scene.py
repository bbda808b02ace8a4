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
from typing import Any

import numpy as np

from jawopt.design.engine import Design, DesignResult
from jawopt.mechanics.analysis import thales_value
from jawopt.mechanics.contacts import edge_at

__all__ = ["design_scene", "part_scene"]


def _r(x: float) -> float:
    return round(float(x), 9)


def _pts(points) -> list[list[float]]:
    return [[_r(x), _r(z)] for x, z in np.asarray(points, dtype=float).reshape(-1, 2)]


def part_scene(result: DesignResult) -> dict[str, Any]:
    """The part (canonical frame), its COM, θ_t, θ_d and, for a triangle whose apex lies
    inside the Thales circle over the support edge, that circle (MODEL.md §8)."""
    report = result.report
    part = report.part
    out: dict[str, Any] = {
        "vertices": _pts(part.vertices),
        "com": _pts(part.com)[0],
        "theta_t_deg": _r(math.degrees(report.theta_t)),
        "theta_d_deg": _r(math.degrees(report.theta_d)),
        "theta_max_deg": _r(math.degrees(report.theta_max)),
        "mirrored": report.mirrored,
        "scale": _r(part.scale),
        "thales": None,
    }
    if part.n == 3:
        length = float(part.vertices[1][0])
        out["thales"] = {
            "center": [_r(length / 2), 0.0],
            "radius": _r(length / 2),
            "apex_inside": bool(thales_value(part) < 0),
        }
    return out


def design_scene(result: DesignResult, k: int, *, frames: int = 240) -> dict[str, Any]:
    """Design ``k`` (0 = best) of ``result`` as geometry.

    Returns a dict with ``left`` and ``right`` jaws (``modules``: polygons in the jaw's
    frame, each with its kind, edge and heights; ``plate``: the plate's x in the jaw frame;
    ``tip``: the tip point; ``final``: the jaw's position in the final grasp) and
    ``frames``: the motion sampled at about ``frames`` steps, each {theta_deg, left,
    right, phase} with the jaws' positions in the pivot frame.  Phases: "approach" (the
    jaws close in at θ = 0), "topple", "fall", "close" (the final closing at θ_d).
    """
    d: Design = result.designs[k]
    report = result.report
    part, theta_d = report.part, report.theta_d
    canon = {v: c for c, v in report.edge_labels.items()}  # user label -> canonical edge
    top = float(np.max(np.hypot(*part.vertices.T))) * 1.1  # plates as tall as the part turns

    def modules(segments, x_final: float, plate: float, side: int):
        out = []
        for s in segments:
            if s.is_tip:  # the dedicated tip module: face from A down to the set-back corner
                poly = [
                    (plate, s.z_lo),
                    (d.tip_setback, s.z_lo),
                    (0.0, s.z_hi),
                    (plate, s.z_hi),
                ]
                out.append(
                    {
                        "kind": "tip",
                        "edge": None,
                        "z": [_r(s.z_lo), _r(s.z_hi)],
                        "polygon": _pts(poly),
                    }
                )
                continue
            e = edge_at(part, canon[s.edge], theta_d)
            f_lo = float(e.point_at_height(s.z_lo)[0]) - x_final
            f_hi = float(e.point_at_height(s.z_hi)[0]) - x_final
            poly = [(plate, s.z_lo), (f_lo, s.z_lo), (f_hi, s.z_hi), (plate, s.z_hi)]
            out.append(
                {
                    "kind": "flush",
                    "edge": s.edge,
                    "z": [_r(s.z_lo), _r(s.z_hi)],
                    "contact_length": _r(s.length),
                    "polygon": _pts(poly),
                }
            )
        return out

    m = d.motion
    x_l, x_r = d.x_final
    idx = np.unique(
        np.linspace(0, len(m.thetas) - 1, min(frames, len(m.thetas))).round().astype(int)
    )
    span = part.scale
    seq = []
    for a in np.linspace(1.0, 0.0, 12):  # approach: both jaws close in at θ = 0
        seq.append((0.0, m.x_left[0] - a * span, m.x_right[0] + a * span, "approach"))
    for q in idx:
        phase = "topple" if m.thetas[q] <= m.theta_end + 1e-12 else "fall"
        seq.append((m.thetas[q], m.x_left[q], m.x_right[q], phase))
    for a in np.linspace(0.0, 1.0, 12)[1:]:  # the final closing: R onto its flush position
        seq.append((theta_d, x_l, (1 - a) * m.x_right[-1] + a * x_r, "close"))
    return {
        "rank": k + 1,
        "objective": _r(d.objective),
        "closure_margin": _r(d.closure.margin),
        "pair": list(d.pair),
        "tip_module": d.tip_module,
        "tolerance": _r(d.tolerance),
        "z_toppling_tolerance": [_r(d.z_a_tolerance[0]), _r(d.z_a_tolerance[1])],
        "top": _r(top),
        "left": {
            "modules": modules(d.left, x_l, d.plates[0], -1),
            "plate": _r(d.plates[0]),
            "tip": [0.0, _r(d.z_ap)],
            "final": _r(x_l),
        },
        "right": {
            "modules": modules(d.right, x_r, d.plates[1], +1),
            "plate": _r(d.plates[1]),
            "tip": [0.0, _r(d.z_a)],
            "final": _r(x_r),
        },
        "frames": [
            {"theta_deg": _r(math.degrees(t)), "left": _r(xl), "right": _r(xr), "phase": ph}
            for t, xl, xr, ph in seq
        ],
    }
