"""Stable resting poses of a part on the table (exact, no sampling)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.errors import UnstablePoseError
from jawopt.geometry.transforms import rotation_matrix
from jawopt.part import Part
from jawopt.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = ["StablePose", "is_stable_edge", "place_on_edge", "pose_on_edge", "stable_poses"]


@dataclass(frozen=True)
class StablePose:
    """The part resting on one edge.

    The pose maps a point p of the part (in the part's own frame) to the world frame of
    docs/model.md §2: ``p_W = R(rotation) @ p + translation``, which puts the support edge on
    the table (z = 0) with its left end (the pivot P for counter-clockwise toppling) at
    the origin.

    Attributes
    ----------
    edge : int
        The support edge, in the part's canonical (counter-clockwise) numbering.
    rotation : float
        Radians, counter-clockwise, in (-π, π].
    translation : (2,) float
    com_fraction : float
        Where the COM's vertical projection falls along the support edge, 0 = pivot,
        1 = right end.  Stable iff strictly inside (0, 1) by the stability margin.
    com_height : float
        Height of the COM above the table in this pose.
    """

    edge: int
    rotation: float
    translation: tuple[float, float]
    com_fraction: float
    com_height: float

    @property
    def rotation_deg(self) -> float:
        """The rotation in degrees."""
        return float(np.degrees(self.rotation))

    @property
    def margin(self) -> float:
        """Distance of ``com_fraction`` from the nearer end of the edge (fraction of length)."""
        return min(self.com_fraction, 1.0 - self.com_fraction)

    def apply(self, points: ArrayLike) -> NDArray[np.float64]:
        """Map (..., 2) points of the part frame into the world frame."""
        p = np.asarray(points, dtype=float)
        return p @ rotation_matrix(self.rotation).T + np.asarray(self.translation)


def pose_on_edge(part: Part, edge: int) -> StablePose:
    """The pose that puts ``edge`` on the table, left end at the origin (stable or not)."""
    k = int(edge) % part.n
    d = part.edge_directions[k]
    rotation = float(np.arctan2(-d[1], d[0])) + 0.0  # in (-π, π], no -0.0
    if rotation <= -np.pi:
        rotation = float(np.pi)
    r = rotation_matrix(rotation)
    translation = -(r @ part.vertices[k])
    com_w = r @ part.com + translation
    return StablePose(
        edge=k,
        rotation=rotation,
        translation=(float(translation[0]), float(translation[1])),
        com_fraction=float(com_w[0] / part.edge_lengths[k]),
        com_height=float(com_w[1]),
    )


def is_stable_edge(part: Part, edge: int, tol: Tolerances = DEFAULT_TOLERANCES) -> bool:
    """True when the COM's vertical projection lies strictly inside ``edge`` (with margin)."""
    return pose_on_edge(part, edge).margin > tol.stability_margin


def stable_poses(
    part: Part, *, start: int = 0, tol: Tolerances = DEFAULT_TOLERANCES
) -> tuple[StablePose, ...]:
    """Every stable resting pose, in the order "Next stable pose" cycles them.

    The order is the order in which the part meets the edges when it tips over
    counter-clockwise (tips to the left, docs/model.md §2): from edge ``start`` the next edge
    to land on the table is ``start - 1``, then ``start - 2`` and so on.  The first pose
    is the stable edge met first from ``start`` (``start`` itself when it is stable).

    Stability: the COM's vertical projection lies strictly inside the support edge, by
    ``tol.stability_margin`` of its length.  Exact 2-D computation.

    Parameters
    ----------
    part : Part
    start : int, the canonical edge to start from
    tol : Tolerances

    Returns
    -------
    tuple of StablePose

    Examples
    --------
    >>> sq = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
    >>> [p.edge for p in stable_poses(sq)]
    [0, 3, 2, 1]
    """
    n = part.n
    order = [(start - i) % n for i in range(n)]
    return tuple(
        pose
        for pose in (pose_on_edge(part, k) for k in order)
        if pose.margin > tol.stability_margin
    )


def place_on_edge(part: Part, edge: int, *, tol: Tolerances = DEFAULT_TOLERANCES) -> Part:
    """The part in the world frame resting on ``edge``, renumbered so that edge is edge 0.

    Vertex 0 is the pivot P at the origin, vertex 1 the right end of the support edge,
    and the other vertices follow counter-clockwise (docs/model.md §2: e_1 = [v_1 = P, v_2]).

    Raises
    ------
    UnstablePoseError
        When the part cannot rest on ``edge``.
    """
    pose = pose_on_edge(part, edge)
    if pose.margin <= tol.stability_margin:
        stable = [p.edge for p in stable_poses(part, tol=tol)]
        raise UnstablePoseError(
            f"initial_edge: the part cannot rest on edge {pose.edge}: its centre of mass "
            f"projects at {pose.com_fraction:.4f} of the edge's length (stable needs a value "
            f"strictly between 0 and 1); stable edges are {stable}",
            field="initial_edge",
        )
    placed = part.transformed(pose.rotation, pose.translation).reindexed(pose.edge)
    # snap the support edge exactly onto the table
    v = np.array(placed.vertices)
    v[0] = 0.0
    v[1, 1] = 0.0
    v.setflags(write=False)
    return Part(v, placed.com, placed.source, placed.n_input)
