"""The landing on the next face (θ_d = θ_max): where the pushing tip slides off the landing
edge, and the table's contacts once the part has landed (docs/model.md §3.5).

In the canonical frame the part turns counter-clockwise about P = vertex 0 and lands on
edge n − 1 = [v_{n−1}, P] (the paper's e_n) at θ_max, the exterior angle at P.  A pushing
tip A′ at a fixed height z on that edge slides up it, away from P (K1), and leaves it over
its far vertex v_{n−1} when that vertex sinks to the tip's height:

    |P v_{n−1}| sin(β + θ_off) = z,   θ_off = π − β − asin(z / |P v_{n−1}|),

β the polar angle of v_{n−1} about P.  With a vertex clearance ε the edge contact ends
where the contact point comes within ε of v_{n−1} (:func:`slide_off_angles`, the first
angle); between the two the tip rides the (rounded) corner.  A part that comes to rest on P
and A′ on the way (a second rest window opens near the face) is lowered onto its face by
the jaws opening (docs/model.md §3.5).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from jawopt.geometry.transforms import rotate_many
from jawopt.part import Part

__all__ = [
    "is_landing",
    "landing_edge",
    "landing_supports",
    "slide_off_angles",
]


def landing_edge(part: Part) -> int:
    """The canonical edge the part lands on at θ_max (edge n − 1, [v_{n−1}, P])."""
    return part.n - 1


def is_landing(part: Part, theta_d: float) -> bool:
    """Whether θ_d is the next stable pose: the landing edge reaches the table."""
    return bool(theta_d >= part.exterior_angle(0) - 1e-12)


def slide_off_angles(part: Part, z: float, epsilon: float = 0.0) -> tuple[float, float]:
    """(θ_on, θ_off) for a pushing tip at height ``z`` on the landing edge: up to θ_on the
    tip touches the edge at least ε from v_{n−1}; at θ_off v_{n−1} sinks to the tip's height
    and the tip is past the corner.  Each is −inf when the tip is not on the edge (ε from
    v_{n−1}, or at v_{n−1}) on the way down at all (z at or above the edge's reach)."""
    v = part.vertices[part.n - 1]
    r = float(math.hypot(v[0], v[1]))
    beta = math.atan2(float(v[1]), float(v[0]))

    def at(length: float) -> float:
        if length <= 0 or z >= length:
            return -math.inf
        return math.pi - beta - math.asin(max(z, 0.0) / length)

    return at(r - epsilon), at(r)


def landing_supports(part: Part, theta_d: float) -> NDArray[np.float64]:
    """The part's points on the table at θ_d, relative to P: P alone before θ_max, and P and
    v_{n−1} (both ends of the landed edge) at θ_max."""
    if not is_landing(part, theta_d):
        return np.zeros((1, 2))
    v = rotate_many(part.vertices[part.n - 1], np.array([theta_d]))[0]
    return np.array([[0.0, 0.0], [float(v[0]), 0.0]])
