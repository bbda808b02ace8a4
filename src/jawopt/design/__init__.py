"""Jaw design (MODEL.md §5, §7): slices, jaw motion, candidate segments, profiles, engine.

:func:`design_jaws` is the front end; see :mod:`jawopt.design.engine` for the steps.
Work in progress (issue 5): see the module docstrings for what is not done yet.
"""

from jawopt.design.engine import Design, DesignOptions, DesignResult, design_jaws
from jawopt.design.export import result_to_dict, result_to_json
from jawopt.design.graph import Profile, best_profiles, segment_graph
from jawopt.design.motion import JawMotion, jaw_motion
from jawopt.design.segments import (
    CandidateSegment,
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
    "Profile",
    "best_profiles",
    "candidate_segments",
    "design_jaws",
    "facing_edges",
    "jaw_motion",
    "part_slices",
    "result_to_dict",
    "result_to_json",
    "rotated_vertices",
    "segment_graph",
    "usable_heights",
]
