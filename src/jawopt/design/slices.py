"""Horizontal slices of the rotating part (vectorised), the basis of non-interference.

A jaw translates horizontally and every module is x-monotone from its plate, so a module
meets the part iff at some height z its slice reaches into the part's slice at z
(docs/model.md §5).  These functions give the part's slice [x_min, x_max] at many heights and
angles at once.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.geometry.transforms import rotate_many
from jawopt.part import Part

__all__ = ["part_right_extent", "part_slices", "rotated_vertices"]


def rotated_vertices(part: Part, thetas: ArrayLike) -> NDArray[np.float64]:
    """The placed part's vertices rotated by each θ about P, (T, n, 2)."""
    return rotate_many(part.vertices, thetas)


def part_slices(
    part: Part,
    thetas: ArrayLike,
    heights: ArrayLike,
    vertices: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The part's horizontal extent at each height and angle.

    ``vertices`` may pass :func:`rotated_vertices` of the same angles, computed once.

    Returns
    -------
    x_min, x_max : (T, Z) float; +inf / −inf where the height misses the part at that angle.
    """
    xs = _crossings(part, thetas, heights, vertices)
    return _side(xs, lower=True), _side(xs, lower=False)


def part_right_extent(
    part: Part,
    thetas: ArrayLike,
    heights: ArrayLike,
    vertices: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """x_max of :func:`part_slices` alone, (T, Z).

    Only the (angle, edge) pairs whose edge reaches the band of heights are evaluated (an
    edge crosses a height only within its own heights, a horizontal one within 1e-12 of
    the part's scale): a thin band, as for a tip module, meets a few edges per angle.
    """
    v = rotated_vertices(part, thetas) if vertices is None else vertices  # (T, n, 2)
    z = np.asarray(heights, dtype=float).ravel()
    out = np.full((v.shape[0], z.size), -np.inf)
    if z.size == 0 or v.shape[0] == 0:
        return out
    n = v.shape[1]
    eps = 1e-12 * part.scale  # edges flatter than this count as horizontal
    nxt = (np.arange(n) + 1) % n
    az_all, bz_all = v[..., 1], v[..., 1][:, nxt]
    near = (np.maximum(az_all, bz_all) >= z.min() - eps) & (
        np.minimum(az_all, bz_all) <= z.max() + eps
    )
    ti, ki = np.nonzero(near)  # ordered by angle
    if ti.size == 0:
        return out
    a, b = v[ti, ki][:, None, :], v[ti, nxt[ki]][:, None, :]  # (P, 1, 2): one edge per row
    vals = _extent(_edge_crossings(a, b, z[None, :], eps), lower=False)  # (P, Z)
    first = np.flatnonzero(np.concatenate([[True], ti[1:] != ti[:-1]]))
    out[ti[first]] = np.maximum.reduceat(vals, first, axis=0)
    return out


_Crossings = tuple[
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.bool_],
    NDArray[np.float64],
    NDArray[np.bool_],
]


def _crossings(
    part: Part, thetas: ArrayLike, heights: ArrayLike, vertices: NDArray[np.float64] | None
) -> _Crossings:
    """Per angle, edge and height: :func:`_edge_crossings` of every edge of the part."""
    v = rotated_vertices(part, thetas) if vertices is None else vertices  # (T, n, 2)
    z = np.asarray(heights, dtype=float)[None, None, :]  # (1, 1, Z)
    return _edge_crossings(
        v[:, :, None, :], np.roll(v, -1, axis=1)[:, :, None, :], z, 1e-12 * part.scale
    )


def _edge_crossings(
    a: NDArray[np.float64], b: NDArray[np.float64], z: NDArray[np.float64], eps: float
) -> _Crossings:
    """For edges from a to b (..., 2) and heights z (broadcast against a[..., 0]): the
    edges' end x, where they cross the height, their x there, and which are horizontal
    (|Δz| <= ``eps``) at that height."""
    ax, az, bx, bz = a[..., 0], a[..., 1], b[..., 0], b[..., 1]
    dz = bz - az
    steep = np.abs(dz) > eps
    t = (z - az) / np.where(steep, dz, 1.0)
    lo, hi = np.minimum(az, bz), np.maximum(az, bz)
    crosses = (z >= lo) & (z <= hi) & steep
    x = ax + t * (bx - ax)
    flat = ~steep & (np.abs(z - az) <= eps)
    return ax, bx, crosses, x, flat


def _extent(crossings: _Crossings, *, lower: bool) -> NDArray[np.float64]:
    """Each edge's lowest (or highest) x at each height: its crossing, both ends of a
    (nearly) horizontal edge at the height, ±inf where it misses."""
    ax, bx, crosses, x, flat = crossings
    if lower:
        return np.where(flat, np.minimum(ax, bx), np.where(crosses, x, np.inf))
    return np.where(flat, np.maximum(ax, bx), np.where(crosses, x, -np.inf))


def _side(crossings: _Crossings, *, lower: bool) -> NDArray[np.float64]:
    """The lowest (or highest) x at each angle and height over the edges (axis 1)."""
    vals = _extent(crossings, lower=lower)
    return vals.min(axis=1) if lower else vals.max(axis=1)
