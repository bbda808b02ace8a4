"""The geometric functions of toppling, in closed form (MODEL.md §4.2, fast path).

For a tip pair (A′ on left edge e_i at height z_A′, A on right edge e_j) at rotation θ:

* :func:`rolling_set` — heights z_A on e_j at which the *rolling mode* is possible: both
  tips maintained, P on the table, ω > 0, every contact sliding the way the K2 twist says
  (sticking where the slip speed is zero), forces in balance with gravity.
  H_j(θ) is its infimum.
* :func:`wedge_set` — heights at which a *wedge* exists: full friction cones at P, A′
  and A balance a squeeze with N_A >= 1 and no gravity (a stall under position control).
  J_j(θ) is its supremum (a strict bound: report tolerances as (J, z_max]).
* :func:`pinch_set` — heights at which the tips alone can hold the part against gravity
  (full tip cones, no table force): the conservative liftoff screen.

Each set is computed exactly, without an LP: every force question is a cone membership
(:func:`jawopt.mechanics.cones.in_cone`), the columns are affine in z_A, so the only
heights where the answer can change are the slip transitions (x_A = 0, k_A = k_A′,
v_L k_A + v_R k_A′ = 0) and the roots of the Cramer determinants; one closed-form test per
cell between them decides the cell (:func:`jawopt.mechanics.intervals.cells_where`).
The LP reference in :mod:`jawopt.mechanics.modes` must agree (tested on random parts).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from jawopt.mechanics.cones import cone_generators, in_cone, subset_critical_values, tangent, wrench
from jawopt.mechanics.contacts import EdgeAtAngle, edge_at
from jawopt.mechanics.intervals import Intervals, cells_where
from jawopt.part import Part

__all__ = [
    "TipPair",
    "jamming_height",
    "pinch_set",
    "rolling_height",
    "rolling_set",
    "wedge_set",
]

_STICK_TOL = 1e-12
_NORMAL_UP = np.array([0.0, 1.0])


@dataclass(frozen=True)
class TipPair:
    """A toppling set-up: the placed part, tip edges, friction values and jaw speeds.

    Attributes
    ----------
    part : Part, placed (pivot at the origin, support edge 0)
    i : int, left-chain edge carrying the pushing tip A′
    j : int, right-chain edge carrying the toppling tip A
    mu_s, mu_t : float, table and jaw friction coefficients (one value each)
    v_l, v_r : float, closing speeds of the left and right jaws (symmetric: 1, 1)
    """

    part: Part
    i: int
    j: int
    mu_s: float
    mu_t: float
    v_l: float = 1.0
    v_r: float = 1.0

    @property
    def scale(self) -> float:
        return self.part.scale


@dataclass(frozen=True)
class _Frame:
    """Everything about one (θ, z_A′) that does not depend on z_A."""

    ei: EdgeAtAngle
    ej: EdgeAtAngle
    p_ap: NDArray[np.float64]
    k_ap: float
    sigma_ap: int  # slip of A′ for ω > 0
    com: NDArray[np.float64]
    lo: float
    hi: float
    u: NDArray[np.float64]  # d(point)/dz along e_j
    p0: NDArray[np.float64]  # point of e_j's line at z = 0


def _frame(pair: TipPair, theta: float, z_ap: float) -> _Frame | None:
    part = pair.part
    ei = edge_at(part, pair.i, theta)
    ej = edge_at(part, pair.j, theta)
    if abs(ei.b[1] - ei.a[1]) <= 1e-12 * ei.length or abs(ej.b[1] - ej.a[1]) <= 1e-12 * ej.length:
        return None  # a horizontal tip edge cannot carry a tip at a fixed height
    lo_i, hi_i = sorted((ei.a[1], ei.b[1]))
    if not (lo_i - 1e-12 <= z_ap <= hi_i + 1e-12):
        return None
    p_ap = ei.point_at_height(z_ap)
    k_ap = float(p_ap[1] - p_ap[0] * ei.normal[1] / ei.normal[0])
    t_i = tangent(ei.normal)
    x_ap = float(p_ap[0])
    sigma_ap = 0 if abs(x_ap) <= _STICK_TOL * pair.scale else int(np.sign(x_ap / t_i[1]))
    r = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    com = r @ part.com
    lo, hi = sorted((ej.a[1], ej.b[1]))
    u = (ej.b - ej.a) / (ej.b[1] - ej.a[1])
    p0 = ej.a - ej.a[1] * u
    return _Frame(ei, ej, p_ap, k_ap, sigma_ap, com, lo, hi, u, p0)


def _rolling_signs(pair: TipPair, f: _Frame, z: NDArray[np.float64]):
    """(ω > 0 mask, σ_P, σ_A) at heights z (vectorised)."""
    p = f.p0 + z[:, None] * f.u
    k_a = p[:, 1] - p[:, 0] * f.ej.normal[1] / f.ej.normal[0]
    omega_pos = k_a > f.k_ap
    v_px = pair.v_l * k_a + pair.v_r * f.k_ap  # sign of v_Px when ω > 0
    sig_p = -np.sign(np.where(np.abs(v_px) <= _STICK_TOL * pair.scale, 0.0, v_px))
    t_j = tangent(f.ej.normal)
    x = np.where(np.abs(p[:, 0]) <= _STICK_TOL * pair.scale, 0.0, p[:, 0])
    sig_a = np.sign(x / t_j[1])
    return omega_pos, sig_p.astype(int), sig_a.astype(int), p, k_a


def _gravity_b(pair: TipPair, f: _Frame) -> NDArray[np.float64]:
    # minus the gravity wrench: gravity (0, -1) at the COM has wrench (0, -1, -c_x / L)
    return np.array([0.0, 1.0, f.com[0] / pair.scale])


def _columns(
    pair: TipPair, f: _Frame, sig_p: int, sig_a: int, p_a, *, table: bool = True, full: bool = False
) -> NDArray[np.float64]:
    """(S, 3, k) wrench columns of the contact cone generators at heights with points p_a.

    P and A′ do not move with z_A; A's columns are affine in z_A.  A sliding contact
    contributes one cone edge, a sticking one (σ = 0) or ``full`` both.
    """
    ga = cone_generators(f.ej.normal, pair.mu_t, 0 if full else sig_a)
    fixed = [
        wrench(g, f.p_ap, pair.scale)
        for g in cone_generators(f.ei.normal, pair.mu_t, 0 if full else f.sigma_ap)
    ]
    if table:
        fixed = [
            wrench(g, (0.0, 0.0), pair.scale)
            for g in cone_generators(_NORMAL_UP, pair.mu_s, 0 if full else sig_p)
        ] + fixed
    s_count = len(p_a)
    cols = np.empty((s_count, 3, len(fixed) + len(ga)))
    for c, w in enumerate(fixed):
        cols[:, :, c] = w
    for c, g in enumerate(ga):
        cols[:, :, len(fixed) + c] = wrench(np.broadcast_to(g, p_a.shape), p_a, pair.scale)
    return cols


def _breakpoints(pair: TipPair, f: _Frame) -> list[float]:
    """Heights on e_j's line where a slip state changes: x_A = 0, k_A = k_A′, v_Px = 0."""
    out = []
    # x_A(z) = p0_x + z u_x ; k_A(z) = z - x_A(z) n_z / n_x  (affine)
    if f.u[0] != 0:
        out.append(-f.p0[0] / f.u[0])
    c = f.ej.normal[1] / f.ej.normal[0]
    slope = 1 - f.u[0] * c
    if slope != 0:
        k0 = -f.p0[0] * c
        out.append((f.k_ap - k0) / slope)
        out.append((-pair.v_r * f.k_ap / pair.v_l - k0) / slope)
    return out


def rolling_set(pair: TipPair, theta: float, z_ap: float) -> Intervals:
    """Heights z_A on e_j at which the rolling mode is possible (MODEL.md §4.1).

    The whole edge is considered (no ε clearance); empty when A′ is not on e_i at z_A′.
    """
    f = _frame(pair, theta, z_ap)
    if f is None:
        return Intervals()
    b = _gravity_b(pair, f)
    cuts = _breakpoints(pair, f)

    def combo_columns(combo):
        return lambda z: _columns(pair, f, combo[0], combo[1], f.p0 + z[:, None] * f.u)

    # critical values of every slip-state combination that occurs on the edge
    edges = np.sort(np.r_[[c for c in cuts if f.lo < c < f.hi], f.lo, f.hi])
    probe = np.r_[0.5 * (edges[:-1] + edges[1:]), edges]
    _, sp, sa, _, _ = _rolling_signs(pair, f, probe)
    combos = {(int(a), int(c)) for a, c in zip(sp, sa, strict=True)}
    for combo in combos:
        if combo[0] != 0 and combo[1] != 0:  # sticking states occur at isolated heights only
            cuts.extend(subset_critical_values(combo_columns(combo), b, f.lo, f.hi, 1).tolist())

    def predicate(z):
        omega_pos, sp, sa, p, _ = _rolling_signs(pair, f, z)
        ok = np.zeros(len(z), dtype=bool)
        for combo in {(int(a), int(c)) for a, c in zip(sp, sa, strict=True)}:
            sel = (sp == combo[0]) & (sa == combo[1]) & omega_pos
            if sel.any():
                cols = _columns(pair, f, combo[0], combo[1], p[sel])
                ok[sel] = in_cone(np.broadcast_to(b, (int(sel.sum()), 3)), cols)
        return ok

    return cells_where(predicate, f.lo, f.hi, cuts)


def wedge_set(pair: TipPair, theta: float, z_ap: float) -> Intervals:
    """Heights z_A on e_j at which a wedge (stall) exists (MODEL.md §4.1).

    Full cones at P, A′ and A, no gravity, N_A >= 1: a non-negative combination of the
    contact wrenches vanishes with A's normal weight 1, i.e. (0, 0, 0, 1) is in the cone
    of the columns (w, 0) for P and A′ and (w, 1) for A (each cone edge n ± μt has unit
    normal component).
    """
    f = _frame(pair, theta, z_ap)
    if f is None:
        return Intervals()
    b4 = np.array([0.0, 0.0, 0.0, 1.0])

    n_a = len(cone_generators(f.ej.normal, pair.mu_t, 0))

    def columns(z):
        cols3 = _columns(pair, f, 0, 0, f.p0 + z[:, None] * f.u, full=True)
        marker = np.zeros((len(z), 1, cols3.shape[2]))
        marker[:, 0, -n_a:] = 1.0
        return np.concatenate([cols3, marker], axis=1)

    cuts = subset_critical_values(columns, b4, f.lo, f.hi, 2 if n_a == 2 else 1)
    return cells_where(
        lambda z: in_cone(np.broadcast_to(b4, (len(z), 4)), columns(z)), f.lo, f.hi, cuts
    )


def pinch_set(pair: TipPair, theta: float, z_ap: float) -> Intervals:
    """Heights z_A at which the two tips alone (full cones) can hold the part up.

    The conservative liftoff screen of MODEL.md §4.1: where it is empty, P cannot leave
    the table in any tip slip state.
    """
    f = _frame(pair, theta, z_ap)
    if f is None:
        return Intervals()
    b = _gravity_b(pair, f)

    def columns(z):
        return _columns(pair, f, 0, 0, f.p0 + z[:, None] * f.u, full=True, table=False)

    cuts = subset_critical_values(columns, b, f.lo, f.hi, 2 if pair.mu_t > 0 else 1)
    return cells_where(
        lambda z: in_cone(np.broadcast_to(b, (len(z), 3)), columns(z)), f.lo, f.hi, cuts
    )


def rolling_height(pair: TipPair, theta: float, z_ap: float) -> float:
    """H_j(θ): the lowest height on e_j at which rolling is possible (+inf if none)."""
    return rolling_set(pair, theta, z_ap).lo


def jamming_height(pair: TipPair, theta: float, z_ap: float) -> float:
    """J_j(θ): the highest height on e_j at which a wedge exists (-inf if none)."""
    return wedge_set(pair, theta, z_ap).hi
