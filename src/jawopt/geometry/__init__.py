"""Planar primitives: polygon validation and measures, rigid transforms."""

from jawopt.geometry.polygon import (
    centroid,
    characteristic_length,
    convex_hull,
    edge_directions,
    edge_lengths,
    inward_normals,
    is_convex,
    normalize_polygon,
    signed_area,
)
from jawopt.geometry.transforms import mirror_x, rotate, rotation_matrix

__all__ = [
    "centroid",
    "characteristic_length",
    "convex_hull",
    "edge_directions",
    "edge_lengths",
    "inward_normals",
    "is_convex",
    "mirror_x",
    "normalize_polygon",
    "rotate",
    "rotation_matrix",
    "signed_area",
]
