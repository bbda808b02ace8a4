"""Design results as JSON-ready dictionaries (format ``jawopt-design-result``, version 3).

Version 2 adds ``vertex_clearance`` (how far the tips and module faces keep from the part's
vertices: the instance's ε, or the design option ``min_clearance`` when larger) and each
design's ``lean_friction`` (the least table friction that holds the part leaning on the
left jaw after the fall; null when no table friction can).  Version 3 adds
``module_clearance`` (the least distance kept between the modules and the part over the
motion), ``least_table_friction`` (the least table friction any design is certified from)
and each design's ``push_rear_share`` (the pushing margin: the share of the weight the
rear support keeps while the part is pushed), ``table_friction_needed`` and
``tips.toppling_tolerance`` (the stated ± of the toppling tip: its feasible span capped by
how far a dedicated tip module can move and clear the part in the final grasp).
Version 4 adds each design's ``final_push_friction``: the table friction its final push
was checked at (the largest at which the part leaves the toppling tip before θ_d), null
when the part reaches θ_d on both tips at every table friction of the range and nothing
pushes it along the table alone.
"""

from __future__ import annotations

import json
import math
from typing import Any

from jawopt.design.engine import Design, DesignResult
from jawopt.design.segments import Module

__all__ = ["RESULT_FORMAT", "RESULT_VERSION", "result_to_dict", "result_to_json"]

RESULT_FORMAT = "jawopt-design-result"
RESULT_VERSION = 4


def _num(x: float) -> float | None:
    return None if not math.isfinite(x) else round(float(x), 9)


def _module(s: Module) -> dict[str, Any]:
    if s.is_tip:
        return {"kind": "tip", "z_lo": _num(s.z_lo), "z_hi": _num(s.z_hi)}
    return {
        "kind": "flush",
        "edge": s.edge,
        "z_lo": _num(s.z_lo),
        "z_hi": _num(s.z_hi),
        "contact_length": _num(s.length),
    }


def _design(rank: int, d: Design) -> dict[str, Any]:
    return {
        "rank": rank,
        "objective": _num(d.objective),
        "closure": {
            "status": d.closure.status.value,
            "method": d.closure.method,
            "margin": _num(d.closure.margin),
            "rank": d.closure.rank,
            "reason": d.closure.reason,
        },
        "tips": {
            "pushing_edge": d.pair[0],
            "toppling_edge": d.pair[1],
            "z_pushing": _num(d.z_ap),
            "z_toppling": _num(d.z_a),
            "z_toppling_tolerance": [_num(d.z_a_tolerance[0]), _num(d.z_a_tolerance[1])],
            "toppling_tolerance": _num(d.tolerance),
            "toppling_module": d.tip_module,
            "tip_setback": _num(d.tip_setback),
        },
        "left_jaw": [_module(s) for s in d.left],
        "right_jaw": [_module(s) for s in d.right],
        "final_jaw_positions": [_num(d.x_final[0]), _num(d.x_final[1])],
        "plates": [_num(d.plates[0]), _num(d.plates[1])],
        "theta_end_deg": _num(math.degrees(d.theta_end)),
        "theta_f_deg": _num(math.degrees(d.theta_f)),
        "notes": list(d.notes),
        "lean_friction": _num(d.lean_friction),
        "certified": d.certified,
        "table_range": None if d.table_range is None else [_num(x) for x in d.table_range],
        "push_rear_share": _num(d.push_rear_share),
        "table_friction_needed": _num(d.table_friction_needed),
        "final_push_friction": None if d.push_friction is None else _num(d.push_friction),
        "landing": None
        if not d.lands
        else {
            "slide_off_deg": None
            if d.motion.slide_off is None
            else _num(math.degrees(d.motion.slide_off)),
            "table_fixture": d.table_fixture,
            "pushing_tip_setback": _num(d.left_tip_setback),
        },
    }


def result_to_dict(result: DesignResult, *, instance_name: str = "") -> dict[str, Any]:
    """The result as plain data: designs best first, or the diagnosis."""
    return {
        "format": RESULT_FORMAT,
        "version": RESULT_VERSION,
        "instance": instance_name,
        "status": "designs" if result.found else "no design",
        "closure_method": result.closure_method,
        "vertex_clearance": _num(result.vertex_clearance),
        "module_clearance": _num(result.module_clearance),
        "least_table_friction": (
            None if result.least_table_friction is None else _num(result.least_table_friction)
        ),
        "theta_t_deg": _num(math.degrees(result.report.theta_t)),
        "theta_d_deg": _num(math.degrees(result.report.theta_d)),
        "mirrored": result.report.mirrored,
        "designs": [_design(k + 1, d) for k, d in enumerate(result.designs)],
        "diagnosis": result.diagnosis(),
        "pairs_without_design": [
            {"pushing_edge": i, "toppling_edge": j, "reason": why} for i, j, why in result.why_not()
        ],
    }


def result_to_json(result: DesignResult, *, instance_name: str = "") -> str:
    """:func:`result_to_dict` as JSON text (sorted keys: byte-identical across runs)."""
    return (
        json.dumps(
            result_to_dict(result, instance_name=instance_name),
            indent=2,
            sort_keys=True,
            ensure_ascii=False,
        )
        + "\n"
    )
