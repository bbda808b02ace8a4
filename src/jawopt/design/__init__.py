"""Jaw design (issue 5, in progress): part slices, jaw motion, candidate segments.

What exists: :func:`~jawopt.design.slices.part_slices` (the rotating part's horizontal
extent, vectorised), :func:`~jawopt.design.motion.jaw_motion` (both jaws' positions in the
pivot frame over pushing, toppling and the fall) and
:func:`~jawopt.design.segments.usable_heights` / ``candidate_segments`` (the heights at
which a flush module never penetrates the part, given each jaw's final position).  The
segment graph, the optimiser and ``design_jaws`` are not written yet.
"""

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
    "JawMotion",
    "candidate_segments",
    "facing_edges",
    "jaw_motion",
    "part_slices",
    "rotated_vertices",
    "usable_heights",
]
