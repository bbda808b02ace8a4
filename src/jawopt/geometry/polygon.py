"""Polygon validation and measures.

Vertices are ``(n, 2) float`` arrays of (x, z) points.  Edge ``k`` runs from vertex
``k`` to vertex ``k + 1 (mod n)``.
"""

from __future__ import annotations

import warnings

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

from jawopt.errors import InvalidPartError, NonConvexPartError
from jawopt.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "CollinearVertexWarning",
    "as_vertex_array",
    "centroid",
    "characteristic_length",
    "convex_hull",
    "edge_directions",
    "edge_lengths",
    "inward_normals",
    "is_convex",
    "normalize_polygon",
    "signed_area",
]


class CollinearVertexWarning(UserWarning):
    """A vertex lay on the line through its neighbours and was dropped."""


def signed_area(vertices: ArrayLike) -> float:
    """Shoelace area, positive for counter-clockwise vertices."""
    v = np.asarray(vertices, dtype=float)
    x, z = v[:, 0], v[:, 1]
    return 0.5 * float(np.dot(x, np.roll(z, -1)) - np.dot(np.roll(x, -1), z))


def centroid(vertices: ArrayLike) -> NDArray[np.float64]:
    """Area centroid (uniform density) of a simple polygon, (2,) float."""
    v = np.asarray(vertices, dtype=float)
    origin = v[0]
    q = v - origin  # better conditioned far from the origin
    x, z = q[:, 0], q[:, 1]
    x1, z1 = np.roll(x, -1), np.roll(z, -1)
    cross = x * z1 - x1 * z
    a = cross.sum() / 2.0
    cx = ((x + x1) * cross).sum() / (6.0 * a)
    cz = ((z + z1) * cross).sum() / (6.0 * a)
    return np.array([cx, cz]) + origin


def edge_directions(vertices: ArrayLike) -> NDArray[np.float64]:
    """Unit direction of each edge k (vertex k to k + 1), (n, 2) float."""
    v = np.asarray(vertices, dtype=float)
    d = np.roll(v, -1, axis=0) - v
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def edge_lengths(vertices: ArrayLike) -> NDArray[np.float64]:
    """Length of each edge k, (n,) float."""
    v = np.asarray(vertices, dtype=float)
    return np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1)


def inward_normals(vertices: ArrayLike) -> NDArray[np.float64]:
    """Unit inward normal of each edge of a counter-clockwise polygon, (n, 2) float.

    The edge direction turned by +90° (docs/model.md §2).
    """
    d = edge_directions(vertices)
    return np.column_stack([-d[:, 1], d[:, 0]])


def characteristic_length(vertices: ArrayLike) -> float:
    """The largest distance from the vertices' mean to a vertex (a circumradius)."""
    v = np.asarray(vertices, dtype=float)
    return float(np.max(np.linalg.norm(v - v.mean(axis=0), axis=1)))


def convex_hull(vertices: ArrayLike) -> NDArray[np.float64]:
    """Counter-clockwise vertices of the convex hull (qhull), (h, 2) float."""
    from scipy.spatial import ConvexHull  # imported here: scipy.spatial costs 0.5 s to import

    v = np.asarray(vertices, dtype=float)
    hull = ConvexHull(v)
    return v[hull.vertices]  # qhull returns 2-D hull vertices counter-clockwise


def _turns(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Sine of the turn angle at each vertex (positive = left turn)."""
    d_in = edge_directions(np.roll(v, 1, axis=0))  # edge k-1 direction, indexed by k
    d_out = edge_directions(v)
    return d_in[:, 0] * d_out[:, 1] - d_in[:, 1] * d_out[:, 0]


def is_convex(vertices: ArrayLike, tol: Tolerances = DEFAULT_TOLERANCES) -> bool:
    """True when a counter-clockwise simple polygon turns left (or straight) at every vertex."""
    v = np.asarray(vertices, dtype=float)
    if signed_area(v) < 0:
        v = v[::-1]
    return bool(np.all(_turns(v) >= -tol.collinear))


def as_vertex_array(vertices: ArrayLike) -> NDArray[np.float64]:
    """Check that ``vertices`` is an (n >= 3, 2) array of finite numbers and copy it to float."""
    try:
        v = np.array(vertices, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidPartError(
            f"vertices: expected an (n, 2) array of numbers, got {vertices!r} ({exc})",
            field="vertices",
        ) from None
    if v.size == 0:
        v = v.reshape(0, 2)
    if v.ndim != 2 or v.shape[1] != 2:
        raise InvalidPartError(
            f"vertices: expected an (n, 2) array of (x, z) points, got shape {v.shape}",
            field="vertices",
        )
    if v.shape[0] < 3:
        raise InvalidPartError(
            f"vertices: a polygon needs at least 3 vertices, got {v.shape[0]}; "
            "give the outline's corners in order",
            field="vertices",
        )
    bad = np.flatnonzero(~np.isfinite(v).all(axis=1))
    if bad.size:
        raise InvalidPartError(
            f"vertices: every coordinate must be a finite number, got {v[bad[0]].tolist()} "
            f"at vertex {int(bad[0])}",
            field="vertices",
        )
    return v


def normalize_polygon(
    vertices: ArrayLike, tol: Tolerances = DEFAULT_TOLERANCES
) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Validate a convex outline and bring it to the canonical form.

    Canonical form: counter-clockwise, no collinear vertices.  Clockwise input is
    reversed; a vertex on the line through its neighbours is dropped with a
    :class:`CollinearVertexWarning`.

    Parameters
    ----------
    vertices : (n, 2) float, the outline in order (either orientation)
    tol : Tolerances

    Returns
    -------
    ccw : (m, 2) float, the canonical vertices, m <= n
    source : (m,) int, the input index of each canonical vertex

    Raises
    ------
    InvalidPartError
        Fewer than 3 vertices, non-finite coordinates, repeated vertices,
        self-intersection, zero area.
    NonConvexPartError
        A simple but non-convex outline; the error carries the convex hull.
    """
    v = as_vertex_array(vertices)
    n = v.shape[0]
    scale = max(characteristic_length(v), np.finfo(float).tiny)
    eps = tol.length * scale

    diff = np.linalg.norm(v[:, None, :] - v[None, :, :], axis=2)
    i, j = np.nonzero(np.triu(diff <= eps, k=1))
    if i.size:
        raise InvalidPartError(
            f"vertices: vertex {int(i[0])} and vertex {int(j[0])} coincide at "
            f"{v[i[0]].tolist()}; give each corner once",
            field="vertices",
        )
    spread = np.linalg.svd(v - v.mean(axis=0), compute_uv=False)
    if spread[1] <= eps:
        raise InvalidPartError(
            "vertices: the outline has zero area (all vertices lie on one line); "
            "the vertices must enclose a region",
            field="vertices",
        )
    ring = shapely.LinearRing(v)
    if not ring.is_simple:
        raise InvalidPartError(
            "vertices: the outline intersects itself; list the corners in order around "
            "the part (a convex outline is required)",
            field="vertices",
        )
    area = signed_area(v)
    if abs(area) <= eps * scale:
        raise InvalidPartError(
            f"vertices: the outline has zero area (|area| = {abs(area):.3g}); "
            "the vertices must enclose a region",
            field="vertices",
        )
    source = np.arange(n)
    if area < 0:
        v, source = v[::-1].copy(), source[::-1].copy()
    turns = _turns(v)
    if np.any(turns < -tol.collinear):
        hull = convex_hull(v)
        k = int(source[np.argmin(turns)])
        raise NonConvexPartError(
            "vertices: the outline is not convex (it turns the wrong way at input vertex "
            f"{k}); jawopt needs the convex projection of the part. Its convex hull is "
            f"{np.round(hull, 12).tolist()}",
            hull=hull,
            field="vertices",
        )
    keep = turns > tol.collinear
    if not keep.all():
        dropped = sorted(int(s) for s in source[~keep])
        warnings.warn(
            f"vertices: dropped collinear vertices {dropped} (input indices); "
            "they lie on the line through their neighbours",
            CollinearVertexWarning,
            stacklevel=3,
        )
        v, source = v[keep], source[keep]
    if v.shape[0] < 3:  # pragma: no cover - zero area is caught above
        raise InvalidPartError(
            "vertices: fewer than 3 non-collinear vertices remain", field="vertices"
        )
    return v, source
