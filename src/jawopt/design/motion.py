"""Where the jaws are, relative to the part, over the whole closing (MODEL.md §3, §5).

Positions are in the *pivot frame*: origin at P (which slides along the table), axes
aligned with the world.  Each jaw's position is the x of its tip (A′ on the left jaw, A
on the right jaw) in that frame.

* Pushing and driven toppling (0 <= θ <= θ_end): both tips touch their edges, so
  X_L(θ) = x_A′(θ) and X_R(θ) = x_A(θ) — the points of e_i and e_j at the tips' heights.
* Fall (θ_f < θ <= θ_d): both jaws dwell while P slides right by Δx_P(θ) = ∫ k_A′ dθ
  (K2 with the jaws at rest, A′ maintained).  L stays on A′; R, at rest in the world,
  moves left in the pivot frame by Δx_P.
* Final closing at θ_d: R closes from X_R(θ_d) to its flush position (see
  :mod:`jawopt.design.segments`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from jawopt.part import Part

__all__ = ["JawMotion", "jaw_motion"]


@dataclass(frozen=True, eq=False)
class JawMotion:
    """The two jaws' tip positions in the pivot frame at sampled angles.

    Attributes
    ----------
    thetas : (T,) float, radians, from 0 to θ_d
    x_left : (T,) float, X_L(θ)
    x_right : (T,) float, X_R(θ)
    theta_end : float, end of the driven phase (min(θ_f, θ_d))
    slide : (T,) float, Δx_P(θ) (0 before θ_end)
    """

    thetas: NDArray[np.float64]
    x_left: NDArray[np.float64]
    x_right: NDArray[np.float64]
    theta_end: float
    slide: NDArray[np.float64]


def jaw_motion(
    part: Part,
    i: int,
    j: int,
    z_ap: float,
    z_a: float,
    theta_end: float,
    theta_d: float,
    step: float = math.radians(0.1),
) -> JawMotion:
    """Sample the jaws' motion for tips at heights z_A′ on e_i and z_A on e_j.

    The default step (0.1°), with samples at θ_d − step/2^k (k = 1..12) where the part
    closes onto the flush faces, keeps what a module could hide between samples below 1e-8
    of the part's area (checked with shapely on a 4× finer grid); at a uniform 1° a vertex
    sweeping across a face just before θ_d hid 1e-6.
    """
    n_drive = max(2, math.ceil(theta_end / step) + 1)
    drive = np.linspace(0.0, theta_end, n_drive)
    fall = np.empty(0)
    if theta_d > theta_end + 1e-12:
        fall = np.linspace(theta_end, theta_d, max(2, math.ceil((theta_d - theta_end) / step) + 1))[
            1:
        ]
    # the part closes onto the flush faces as θ -> θ_d: sample ever closer to θ_d so that a
    # vertex sweeping across a face just before the end is seen
    near = theta_d - step * 2.0 ** -np.arange(1, 13)
    near = near[near > (fall[0] if fall.size else drive[-1])]
    if fall.size:
        fall = np.unique(np.concatenate([fall, near]))
    else:
        drive = np.unique(np.concatenate([drive, near]))
    thetas = np.concatenate([drive, fall])
    x_left, k_left = _tip_track(part, i, thetas, z_ap)
    x_right, _ = _tip_track(part, j, drive, z_a)
    slide = np.zeros(len(thetas))
    if fall.size:
        k_ap = k_left[len(drive) - 1 :]  # θ_end (the last driven sample) and the fall
        steps = np.diff(thetas[len(drive) - 1 :])
        slide[len(drive) :] = np.cumsum(0.5 * (k_ap[1:] + k_ap[:-1]) * steps)
        x_right = np.concatenate([x_right, x_right[-1] - slide[len(drive) :]])
    return JawMotion(thetas, x_left, x_right, float(theta_end), slide)


def _tip_track(part: Part, k: int, thetas, z: float):
    """x of the point of edge k at height z, and K2's k there, at each θ (vectorised)."""
    c, s = np.cos(thetas), np.sin(thetas)
    a0, b0 = part.vertices[k], part.vertices[(k + 1) % part.n]
    n0 = part.inward_normals[k]
    ax, az = c * a0[0] - s * a0[1], s * a0[0] + c * a0[1]
    bx, bz = c * b0[0] - s * b0[1], s * b0[0] + c * b0[1]
    nx, nz = c * n0[0] - s * n0[1], s * n0[0] + c * n0[1]
    x = ax + (z - az) / (bz - az) * (bx - ax)
    return x, z - x * nz / nx
