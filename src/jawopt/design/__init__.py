"""Jaw design (docs/model.md §5, §7): slices, jaw motion, candidate segments, profiles, engine.

:func:`design_jaws` is the front end (:mod:`jawopt.design.engine`); the options are
:mod:`jawopt.design.options`, the tip-choice search :mod:`jawopt.design.search`, the final
grasp (contacts, closure, plates) :mod:`jawopt.design.grasp`.
"""

from jawopt.design.engine import Design, DesignOptions, DesignResult, design_jaws
from jawopt.design.export import result_to_dict, result_to_json
from jawopt.design.graph import Profile, best_profiles, segment_graph
from jawopt.design.grasp import grasp_contacts
from jawopt.design.motion import JawMotion, jaw_motion
from jawopt.design.options import ResolvedOptions
from jawopt.design.search import tip_choices
from jawopt.design.segments import (
    CandidateSegment,
    Module,
    TipModule,
    candidate_segments,
    facing_edges,
    usable_heights,
)
from jawopt.design.slices import part_slices, rotated_vertices

__all__ = [
    "CandidateSegment",
    "Design",
    "DesignOptions",
    "DesignResult",
    "JawMotion",
    "Module",
    "Profile",
    "ResolvedOptions",
    "TipModule",
    "best_profiles",
    "candidate_segments",
    "design_jaws",
    "facing_edges",
    "grasp_contacts",
    "jaw_motion",
    "part_slices",
    "result_to_dict",
    "result_to_json",
    "rotated_vertices",
    "segment_graph",
    "tip_choices",
    "usable_heights",
]
