"""Rigid transforms of planar points (x, z) in the world frame of docs/model.md §2."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["mirror_x", "rotate", "rotate_many", "rotation_matrix"]


def rotation_matrix(theta: float) -> NDArray[np.float64]:
    """Counter-clockwise rotation by ``theta`` radians, (2, 2) float.

    Counter-clockwise as drawn with X to the right and Z up.
    """
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def rotate(points: ArrayLike, theta: float, about: ArrayLike = (0.0, 0.0)) -> NDArray[np.float64]:
    """Rotate points counter-clockwise by ``theta`` radians about ``about``.

    Parameters
    ----------
    points : (..., 2) float
    theta : float, radians, counter-clockwise positive
    about : (2,) float, the fixed point (the pivot P in the world frame)

    Returns
    -------
    (..., 2) float
    """
    p = np.asarray(points, dtype=float)
    c = np.asarray(about, dtype=float)
    return (p - c) @ rotation_matrix(theta).T + c


def mirror_x(points: ArrayLike) -> NDArray[np.float64]:
    """Mirror points in the vertical axis, x -> -x.  Reverses the orientation of a polygon."""
    p = np.array(points, dtype=float)
    p[..., 0] = -p[..., 0]
    return p


def rotate_many(points: ArrayLike, thetas: ArrayLike) -> NDArray[np.float64]:
    """Rotate points counter-clockwise about the origin by each of many angles.

    Parameters
    ----------
    points : (n, 2) float, or (2,) for one point (any (..., 2) works)
    thetas : (T,) float, radians, counter-clockwise positive (a scalar counts as (1,))

    Returns
    -------
    (T, n, 2) float — ``(T, 2)`` for one point: ``out[t, k]`` is point k turned by
    ``thetas[t]``, computed as (c x − s z, s x + c z) with c, s the cosines and sines of
    ``thetas`` taken once: the same expression, so the same bits, as rotating by hand.
    """
    p = np.asarray(points, dtype=float)
    th = np.atleast_1d(np.asarray(thetas, dtype=float))
    lift = th.shape + (1,) * (p.ndim - 1)  # one angle per leading index, broadcast over points
    c, s = np.cos(th).reshape(lift), np.sin(th).reshape(lift)
    x, z = p[..., 0], p[..., 1]
    out = np.empty((*np.broadcast_shapes(c.shape, x.shape), 2))
    np.subtract(c * x, s * z, out=out[..., 0])
    np.add(s * x, c * z, out=out[..., 1])
    return out
