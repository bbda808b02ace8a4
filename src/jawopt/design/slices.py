"""Horizontal slices of the rotating part (vectorised), the basis of non-interference.

A jaw translates horizontally and every module is x-monotone from its plate, so a module
meets the part iff at some height z its slice reaches into the part's slice at z
(MODEL.md §5).  These functions give the part's slice [x_min, x_max] at many heights and
angles at once.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.part import Part

__all__ = ["part_slices", "rotated_vertices"]


def rotated_vertices(part: Part, thetas: ArrayLike) -> NDArray[np.float64]:
    """The placed part's vertices rotated by each θ about P, (T, n, 2)."""
    th = np.atleast_1d(np.asarray(thetas, dtype=float))
    c, s = np.cos(th)[:, None], np.sin(th)[:, None]
    v = part.vertices
    return np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]], axis=-1)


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
    v = rotated_vertices(part, thetas) if vertices is None else vertices  # (T, n, 2)
    a, b = v, np.roll(v, -1, axis=1)
    z = np.asarray(heights, dtype=float)[None, None, :]  # (1, 1, Z)
    az, bz = a[..., 1:2], b[..., 1:2]  # (T, n, 1)
    dz = bz - az
    eps = 1e-12 * part.scale  # edges flatter than this count as horizontal
    steep = np.abs(dz) > eps
    t = (z - az) / np.where(steep, dz, 1.0)
    lo, hi = np.minimum(az, bz), np.maximum(az, bz)
    crosses = (z >= lo) & (z <= hi) & steep
    x = a[..., 0:1] + t * (b[..., 0:1] - a[..., 0:1])
    x_lo = np.where(crosses, x, np.inf)
    x_hi = np.where(crosses, x, -np.inf)
    # (nearly) horizontal edges at this height contribute both endpoints
    flat = ~steep & (np.abs(z - az) <= eps)
    x_lo = np.where(flat, np.minimum(a[..., 0:1], b[..., 0:1]), x_lo)
    x_hi = np.where(flat, np.maximum(a[..., 0:1], b[..., 0:1]), x_hi)
    return x_lo.min(axis=1), x_hi.max(axis=1)
