"""Where the tips touch the rotated part, and how the part moves (docs/model.md §2–3, K1, K2).

All functions take the part *placed* in the world frame at θ = 0 (pivot P = vertex 0 at
the origin, support edge = edge 0 along +x; see :meth:`jawopt.Instance.canonical`) and
rotate it counter-clockwise by θ about P.  Heights z are world heights above the table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from jawopt.geometry.transforms import rotation_matrix
from jawopt.part import Part

__all__ = [
    "EdgeAtAngle",
    "Twist",
    "chain_contact",
    "edge_at",
    "edges_at",
    "left_chain",
    "right_chain",
    "rolling_kinematics",
    "theta_t",
    "tip_angle_range",
    "tip_slip",
    "twist_two_tips",
]


@dataclass(frozen=True)
class EdgeAtAngle:
    """Edge k of the part rotated by θ about P.

    Attributes
    ----------
    k : int
    a, b : (2,) float, world endpoints (v_k, v_{k+1})
    normal : (2,) float, unit inward normal
    length : float
    """

    k: int
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    normal: NDArray[np.float64]
    length: float

    @property
    def direction(self) -> NDArray[np.float64]:
        return (self.b - self.a) / self.length

    def heights(self, epsilon: float = 0.0) -> tuple[float, float]:
        """(lowest, highest) height of the part of the edge at least ε from its vertices."""
        if 2 * epsilon >= self.length:
            return (math.inf, -math.inf)
        u = self.direction
        p0 = self.a + epsilon * u
        p1 = self.b - epsilon * u
        return (min(p0[1], p1[1]), max(p0[1], p1[1]))

    def point_at_height(self, z: float | NDArray[np.float64]) -> NDArray[np.float64]:
        """Point(s) of the edge's line at height z, (..., 2).  The edge must not be horizontal."""
        z = np.asarray(z, dtype=float)
        dz = self.b[1] - self.a[1]
        t = (z - self.a[1]) / dz
        return self.a + t[..., None] * (self.b - self.a)

    def k_value(self, z: float | NDArray[np.float64]) -> NDArray[np.float64]:
        """K2's k: the height at which the normal line through the point at z crosses x = 0."""
        p = self.point_at_height(z)
        return p[..., 1] - p[..., 0] * self.normal[1] / self.normal[0]


def edge_at(part: Part, k: int, theta: float) -> EdgeAtAngle:
    """Edge ``k`` of the placed part after rotating by ``theta`` about P."""
    r = rotation_matrix(theta)
    a = r @ part.vertices[k % part.n]
    b = r @ part.vertices[(k + 1) % part.n]
    return EdgeAtAngle(
        int(k % part.n),
        a,
        b,
        r @ part.inward_normals[k % part.n],
        float(part.edge_lengths[k % part.n]),
    )


def edges_at(part: Part, theta: float) -> tuple[EdgeAtAngle, ...]:
    """Every edge of the part at θ (``edge_at`` for k = 0 … n − 1), remembered for the last
    few hundred (outline, θ): the design engine asks for the edges at θ_d thousands of
    times.  The arrays are read-only (they are shared)."""
    key = (part.vertices.tobytes(), float(theta))
    out = _EDGES.get(key)
    if out is None:
        out = tuple(edge_at(part, k, theta) for k in range(part.n))
        for e in out:
            for a in (e.a, e.b, e.normal):
                a.flags.writeable = False
        if len(_EDGES) >= 256:
            _EDGES.pop(next(iter(_EDGES)))  # the oldest
        _EDGES[key] = out
    return out


_EDGES: dict[tuple[bytes, float], tuple[EdgeAtAngle, ...]] = {}


def left_chain(part: Part, theta: float, margin: float = 1e-9) -> list[int]:
    """Edges facing the left jaw at θ (inward normal pointing right, n_x > margin)."""
    n = part.inward_normals @ rotation_matrix(theta).T
    return [int(k) for k in np.flatnonzero(n[:, 0] > margin)]


def right_chain(part: Part, theta: float, margin: float = 1e-9) -> list[int]:
    """Edges facing the right jaw at θ (inward normal pointing left, n_x < −margin)."""
    n = part.inward_normals @ rotation_matrix(theta).T
    return [int(k) for k in np.flatnonzero(n[:, 0] < -margin)]


def theta_t(part: Part) -> float:
    """θ_t = π/2 − η: the rotation that puts the COM right above P (radians)."""
    return float(math.pi / 2 - math.atan2(part.com[1], part.com[0]))


@dataclass(frozen=True)
class Twist:
    """Part twist with P on the table: v_P = (v_px, 0), angular velocity ω (CCW > 0)."""

    v_px: float
    omega: float


def twist_two_tips(k_a: float, k_ap: float, v_l: float = 1.0, v_r: float = 1.0) -> Twist:
    """K2: ω = (v_L + v_R)/(k_A − k_A′), v_Px = (v_L k_A + v_R k_A′)/(k_A − k_A′)."""
    den = k_a - k_ap
    if den == 0:
        return Twist(math.nan, math.inf)
    return Twist((v_l * k_a + v_r * k_ap) / den, (v_l + v_r) / den)


def tip_slip(
    x_tip: float | NDArray[np.float64], t_z: float, omega: float = 1.0
) -> np.float64 | NDArray[np.float64]:
    """Sign of the part's velocity relative to a tip's jaw along the contact tangent t.

    With the contact maintained, the relative velocity lies along t and its vertical
    component is ω x_tip (the jaw moves horizontally, P stays on the table), so
    σ = sign(ω x_tip / t_z) (K1).
    """
    return np.sign(omega * np.asarray(x_tip) / t_z)


def tip_angle_range(
    part: Part, k: int, z: float, epsilon: float, theta_hi: float, step: float = math.radians(0.5)
) -> tuple[float, float] | None:
    """The angles θ in [0, theta_hi] from 0 on during which a tip at fixed height z stays on
    edge k at least ε from its vertices: (0, θ_leave), or None when it is not on the edge
    at θ = 0.

    The edge's ε-shrunk height range moves continuously with θ; the first angle at which z
    leaves it is found on a grid of ``step`` and refined by bisection to 1e-12 rad.
    """

    def on(th: float) -> bool:
        lo, hi = edge_at(part, k, th).heights(epsilon)
        return lo <= z <= hi

    if not on(0.0):
        return None
    grid = np.arange(0.0, theta_hi + step, step)
    grid[-1] = theta_hi
    prev = 0.0
    for th in grid[1:]:
        if not on(float(th)):
            a, b = prev, float(th)
            while b - a > 1e-12:
                m = 0.5 * (a + b)
                a, b = (m, b) if on(m) else (a, m)
            return (0.0, a)
        prev = float(th)
    return (0.0, float(theta_hi))


def chain_contact(
    part: Part, theta: float, z: float, side: int
) -> tuple[int, NDArray[np.float64]] | None:
    """Where a jaw tip at height z touches the rotated part: (edge, point) or None.

    ``side`` = −1 for the left jaw (the leftmost boundary point at height z, on the left
    chain), +1 for the right jaw (the rightmost point, on the right chain).  None when z is
    outside the part's height range at θ or the slice there is a horizontal edge.
    """
    best = None
    for k in range(part.n):
        e = edge_at(part, k, theta)
        lo, hi = sorted((e.a[1], e.b[1]))
        if hi - lo <= 1e-12 * e.length or not (lo <= z <= hi):
            continue
        if side * e.normal[0] >= 0:  # the jaw on this side needs n_x of the other sign
            continue
        p = e.point_at_height(z)
        if best is None or side * p[0] > side * best[1][0]:
            best = (k, p)
    return best


def rolling_kinematics(
    part: Part,
    i: int,
    j: int,
    theta: float,
    z_ap: float,
    z_a: float,
    v_l: float = 1.0,
    v_r: float = 1.0,
) -> tuple[Twist, dict[str, int]]:
    """The rolling mode's twist (K2) and the slip sign it implies at every contact.

    Signs are those of the part's velocity relative to the other body along each contact's
    tangent t = n turned +90° (+1, −1, or 0 for sticking): P's from v_Px (t = (−1, 0)), the
    tips' from K1 (σ = sign(ω x/t_z)).
    """
    ei, ej = edge_at(part, i, theta), edge_at(part, j, theta)
    p_ap, p_a = ei.point_at_height(z_ap), ej.point_at_height(z_a)
    k_ap = float(p_ap[1] - p_ap[0] * ei.normal[1] / ei.normal[0])
    k_a = float(p_a[1] - p_a[0] * ej.normal[1] / ej.normal[0])
    tw = twist_two_tips(k_a, k_ap, v_l, v_r)
    signs = {
        "P": int(-np.sign(tw.v_px)),
        "A'": int(tip_slip(float(p_ap[0]), float(ei.normal[0]), tw.omega)),
        "A": int(tip_slip(float(p_a[0]), float(ej.normal[0]), tw.omega)),
    }
    return tw, signs
