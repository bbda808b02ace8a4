"""Contact modes as linear programs: the reference model (docs/model.md §4.1).

Every mode is checked twice, as in the model: a *kinematics* LP in the part twist
ξ = (v_x, v_z, ω) (velocity of the point at the pivot P, and the angular velocity) with a
strictness slack τ, and a *forces* LP in the normal and tangential contact forces.  A mode
is possible when both are feasible.  Solved with Clarabel's own API.

States of a contact: ``"separating"``, ``"sticking"``, ``"sliding+"`` / ``"sliding-"``
(the part moves along +t / −t relative to the other body, t = n turned +90°), and for
force-only problems ``"full"`` (any force in the cone).  The geometric functions in
:mod:`jawopt.mechanics.functions` must agree with these LPs.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import clarabel
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import sparse

from jawopt.errors import SolverError
from jawopt.mechanics._checks import angle, height
from jawopt.mechanics.cones import tangent
from jawopt.mechanics.contacts import edge_at
from jawopt.mechanics.functions import TipPair
from jawopt.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "Contact",
    "ModeResult",
    "com_at",
    "forces_lp",
    "kinematics_lp",
    "mode_possible",
    "pinch_mode",
    "possible_modes",
    "pushing_modes",
    "rest_possible",
    "tip_contacts",
    "wedge_mode",
]

_STATES = ("sticking", "sliding+", "sliding-")


@dataclass(frozen=True)
class Contact:
    """A point contact on the part.

    Attributes
    ----------
    name : str
    r : (2,) float, position relative to P (world frame)
    n : (2,) float, unit inward normal (pointing into the part)
    mu : float
    w : (2,) float, velocity of the other body at the contact (table 0, L (v_L, 0), R (−v_R, 0))
    """

    name: str
    r: tuple[float, float]
    n: tuple[float, float]
    mu: float
    w: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class ModeResult:
    """Evidence for one mode: whether it is possible, and the LP solutions that show it.

    Attributes
    ----------
    name : str
    possible : bool
    states : tuple of str, the contact states of the possible assignment (or the last tried)
    tau : float or None, the kinematics LP's slack (possible iff > 0)
    twist : (3,) float or None, (v_x, v_z, ω)
    forces : dict of contact name -> (N, T), or None
    """

    name: str
    possible: bool
    states: tuple[str, ...] = ()
    tau: float | None = None
    twist: NDArray[np.float64] | None = None
    forces: dict[str, tuple[float, float]] | None = None


def _solve(
    q: Sequence[float] | NDArray[np.float64],
    a_eq: ArrayLike,
    b_eq: ArrayLike,
    a_in: ArrayLike,
    b_in: ArrayLike,
) -> tuple[bool, NDArray[np.float64] | None]:
    """minimise qᵀx s.t. a_eq x = b_eq, a_in x >= b_in (Clarabel)."""
    a_eq = np.atleast_2d(np.asarray(a_eq, float)).reshape(-1, len(q))
    a_in = np.atleast_2d(np.asarray(a_in, float)).reshape(-1, len(q))
    if len(a_eq):  # an inconsistent equality system stalls the interior-point method
        x_ls, *_ = np.linalg.lstsq(a_eq, np.asarray(b_eq, float), rcond=None)
        if np.linalg.norm(a_eq @ x_ls - b_eq) > 1e-9 * (1 + np.linalg.norm(b_eq)):
            return False, None
    a = sparse.csc_matrix(np.vstack([a_eq, -a_in]))
    b = np.concatenate([np.asarray(b_eq, float), -np.asarray(b_in, float)])
    cones = []
    if len(a_eq):
        cones.append(clarabel.ZeroConeT(len(a_eq)))
    if len(a_in):
        cones.append(clarabel.NonnegativeConeT(len(a_in)))
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    sol = clarabel.DefaultSolver(
        sparse.csc_matrix((len(q), len(q))), np.asarray(q, float), a, b, cones, settings
    ).solve()
    st = sol.status
    if st in (clarabel.SolverStatus.Solved, clarabel.SolverStatus.AlmostSolved):
        return True, np.asarray(sol.x)
    if st in (clarabel.SolverStatus.PrimalInfeasible, clarabel.SolverStatus.AlmostPrimalInfeasible):
        return False, None
    # a second opinion from HiGHS before calling it a solver failure
    from scipy.optimize import linprog

    res = linprog(
        q,
        A_ub=-a_in if len(a_in) else None,
        b_ub=-np.asarray(b_in) if len(a_in) else None,
        A_eq=a_eq if len(a_eq) else None,
        b_eq=b_eq if len(a_eq) else None,
        bounds=(None, None),
        method="highs",
    )
    if res.status == 0:
        return True, res.x
    if res.status == 2:
        return False, None
    raise SolverError(f"Clarabel failed on a contact-mode LP: status {st}; HiGHS: {res.message}")


def kinematics_lp(
    contacts: Sequence[Contact], states: Sequence[str], *, omega_sign: int = 0
) -> tuple[float, NDArray[np.float64] | None]:
    """Maximise τ <= 1 subject to the kinematic constraints of the states.

    Variables (v_x, v_z, ω, τ).  The relative velocity at contact c is
    g_c = (v_x − ω r_z − w_x, v_z + ω r_x − w_z).  Maintained: n·g = 0; separating:
    n·g >= τ; sticking: t·g = 0; sliding±: ±t·g >= τ.  ``omega_sign`` = +1 adds ω >= τ.

    Returns
    -------
    tau : float (-inf when infeasible)
    twist : (3,) float or None
    """
    a_eq, b_eq, a_in, b_in = [], [], [], []
    for c, s in zip(contacts, states, strict=True):
        n = np.asarray(c.n, float)
        t = tangent(n)
        rx, rz = c.r
        # g = G ξ − w with G = [[1, 0, −r_z], [0, 1, r_x]]
        g = np.array([[1.0, 0.0, -rz], [0.0, 1.0, rx]])
        w = np.asarray(c.w, float)
        ng, tg = n @ g, t @ g
        if s == "separating":
            a_in.append([*ng, -1.0])
            b_in.append(n @ w)
            continue
        a_eq.append([*ng, 0.0])
        b_eq.append(n @ w)
        if s == "sticking":
            a_eq.append([*tg, 0.0])
            b_eq.append(t @ w)
        elif s in ("sliding+", "sliding-"):
            sign = 1.0 if s == "sliding+" else -1.0
            a_in.append([*(sign * tg), -1.0])
            b_in.append(sign * (t @ w))
        elif s not in ("maintained", "full"):
            raise ValueError(f"state: expected one of {_STATES} or 'separating', got {s!r}")
    if omega_sign:
        a_in.append([0.0, 0.0, float(omega_sign), -1.0])
        b_in.append(0.0)
    a_in.append([0.0, 0.0, 0.0, -1.0])  # τ <= 1
    b_in.append(-1.0)
    ok, x = _solve([0.0, 0.0, 0.0, -1.0], a_eq, b_eq, a_in, b_in)
    if not ok or x is None:  # x is None exactly when not ok
        return -np.inf, None
    return float(x[3]), x[:3]


# a constraint row of the forces LP and its right-hand side
_Row = tuple[NDArray[np.float64], float]


def forces_lp(
    contacts: Sequence[Contact],
    states: Sequence[str],
    *,
    com: tuple[float, float] | None,
    weight: float = 1.0,
    normal_at_least: dict[str, float] | None = None,
    scale: float = 1.0,
) -> dict[str, tuple[float, float]] | None:
    """Feasible contact forces for the states, or None.

    Variables (N_c, T_c) per contact, force f_c = N n + T t.  Separating: N = T = 0;
    sticking / full: N >= 0, |T| <= μN; sliding± (part moving along ±t): T = ∓μN, N >= 0.
    Balance: Σ f + (0, −weight) = 0 and Σ r × f + com × (0, −weight) = 0 (gravity only when
    ``com`` is given).  ``normal_at_least`` adds N_c >= value (the wedge's N_A >= 1).
    """
    nv = 2 * len(contacts)
    eq: list[_Row] = []
    ineq: list[_Row] = []
    for idx, (c, s) in enumerate(zip(contacts, states, strict=True)):
        c_eq, c_in = _state_rows(c, s, 2 * idx, nv, normal_at_least)
        eq += c_eq
        ineq += c_in
    fx, fz, mz = _balance_rows(contacts, nv, scale)
    gx, gz, gm = 0.0, 0.0, 0.0
    if com is not None:
        gz = -weight
        gm = (com[0] * (-weight)) / scale
    a_eq = [r for r, _ in eq] + [fx, fz, mz]
    b_eq = [v for _, v in eq] + [-gx, -gz, -gm]
    ok, x = _solve(np.zeros(nv), a_eq, b_eq, [r for r, _ in ineq], [v for _, v in ineq])
    if not ok or x is None:  # x is None exactly when not ok
        return None
    return {c.name: (float(x[2 * i]), float(x[2 * i + 1])) for i, c in enumerate(contacts)}


def _balance_rows(
    contacts: Sequence[Contact], nv: int, scale: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The coefficients of the variables (N_c, T_c) in the total force's x and z and in
    the total moment about P (over ``scale``)."""
    fx, fz, mz = np.zeros(nv), np.zeros(nv), np.zeros(nv)
    for idx, c in enumerate(contacts):
        n = np.asarray(c.n, float)
        t = tangent(n)
        rx, rz = c.r
        col_n, col_t = 2 * idx, 2 * idx + 1
        fx[col_n], fz[col_n] = n
        fx[col_t], fz[col_t] = t
        mz[col_n] = (rx * n[1] - rz * n[0]) / scale
        mz[col_t] = (rx * t[1] - rz * t[0]) / scale
    return fx, fz, mz


def _state_rows(
    c: Contact, s: str, col_n: int, nv: int, normal_at_least: dict[str, float] | None
) -> tuple[list[_Row], list[_Row]]:
    """The equality rows (= rhs) and inequality rows (>= rhs) of one contact's state, its
    variables (N, T) in columns ``col_n`` and ``col_n + 1``."""
    col_t = col_n + 1
    eq: list[_Row] = []
    ineq: list[_Row] = []
    if s == "separating":
        for col in (col_n, col_t):
            r = np.zeros(nv)
            r[col] = 1.0
            eq.append((r, 0.0))
        return eq, ineq
    row = np.zeros(nv)
    row[col_n] = 1.0
    ineq.append((row, 0.0))
    if s in ("sticking", "full", "maintained"):
        for sign in (1.0, -1.0):
            r = np.zeros(nv)
            r[col_n], r[col_t] = c.mu, -sign
            ineq.append((r, 0.0))
    elif s in ("sliding+", "sliding-"):
        r = np.zeros(nv)
        r[col_t] = 1.0
        r[col_n] = c.mu if s == "sliding+" else -c.mu
        eq.append((r, 0.0))
    else:
        raise ValueError(f"state: expected one of {_STATES}, 'separating' or 'full', got {s!r}")
    if normal_at_least and c.name in normal_at_least:
        r = np.zeros(nv)
        r[col_n] = 1.0
        ineq.append((r, normal_at_least[c.name]))
    return eq, ineq


def mode_possible(
    name: str,
    contacts: Sequence[Contact],
    state_options: Sequence[Sequence[str]],
    *,
    com: tuple[float, float] | None,
    omega_sign: int = 0,
    scale: float = 1.0,
    exclude: Sequence[tuple[str, ...]] = (),
    tol: Tolerances = DEFAULT_TOLERANCES,
    normal_at_least: dict[str, float] | None = None,
) -> ModeResult:
    """Try every assignment of states (one option list per contact); possible if any is.
    ``normal_at_least``: see :func:`forces_lp`."""
    last = ModeResult(name, False)
    for states in itertools.product(*state_options):
        if tuple(states) in exclude:
            continue
        tau, twist = kinematics_lp(contacts, states, omega_sign=omega_sign)
        if tau <= tol.mode_slack:
            last = ModeResult(name, False, tuple(states), tau, twist)
            continue
        forces = forces_lp(contacts, states, com=com, scale=scale, normal_at_least=normal_at_least)
        if forces is not None:
            return ModeResult(name, True, tuple(states), tau, twist, forces)
        last = ModeResult(name, False, tuple(states), tau, twist)
    return last


def tip_contacts(pair: TipPair, theta: float, z_ap: float, z_a: float) -> list[Contact]:
    """The toppling-phase contacts P, A′ (on e_i at z_A′) and A (on e_j at z_A) at θ."""
    ei = edge_at(pair.part, pair.i, theta)
    ej = edge_at(pair.part, pair.j, theta)
    p_ap = ei.point_at_height(z_ap)
    p_a = ej.point_at_height(z_a)
    return [
        Contact("P", (0.0, 0.0), (0.0, 1.0), pair.mu_s),
        Contact("A'", tuple(p_ap), tuple(ei.normal), pair.mu_t, (pair.v_l, 0.0)),
        Contact("A", tuple(p_a), tuple(ej.normal), pair.mu_t, (-pair.v_r, 0.0)),
    ]


def com_at(pair: TipPair, theta: float) -> tuple[float, float]:
    """The COM of the part rotated by θ about P."""
    c, s = np.cos(theta), np.sin(theta)
    x, z = pair.part.com
    return (float(c * x - s * z), float(s * x + c * z))


def possible_modes(pair: TipPair, theta: float, z_ap: float, z_a: float) -> dict[str, ModeResult]:
    """Which toppling-phase modes are possible at (θ, z_A′, z_A), with LP evidence.

    Keys: ``"rolling"`` (intended: every contact maintained, ω > 0, slip states found by
    enumeration), ``"wedge"`` (full cones, no gravity, N_A >= 1), ``"liftoff"`` (P
    separating, tips maintained, not both sticking, gravity) and ``"pinch"`` (the
    conservative liftoff screen: full tip cones, no table, gravity).
    """
    theta = angle(theta, "theta")
    z_ap, z_a = height(z_ap, pair.scale, "z_ap"), height(z_a, pair.scale, "z_a")
    contacts = tip_contacts(pair, theta, z_ap, z_a)
    com = com_at(pair, theta)
    scale = pair.scale
    out = {
        "rolling": mode_possible(
            "rolling", contacts, [_STATES] * 3, com=com, omega_sign=1, scale=scale
        ),
        "liftoff": mode_possible(
            "liftoff",
            contacts,
            [("separating",), _STATES, _STATES],
            com=com,
            scale=scale,
            exclude=[("separating", "sticking", "sticking")],
        ),
    }
    out["wedge"] = wedge_mode(contacts, scale)
    out["pinch"] = pinch_mode(contacts, com, scale)
    return out


def wedge_mode(contacts: Sequence[Contact], scale: float = 1.0) -> ModeResult:
    """The wedge LP on the contacts (P, A′, A): full cones, no gravity, N_A >= 1."""
    forces = forces_lp(contacts, ["full"] * 3, com=None, normal_at_least={"A": 1.0}, scale=scale)
    return ModeResult("wedge", forces is not None, ("full",) * 3, forces=forces)


def pinch_mode(
    contacts: Sequence[Contact], com: tuple[float, float], scale: float = 1.0
) -> ModeResult:
    """The pinch LP on (P, A′, A): P separating, full tip cones, gravity at ``com``."""
    states = ("separating", "full", "full")
    forces = forces_lp(contacts, list(states), com=com, scale=scale)
    return ModeResult("pinch", forces is not None, states, forces=forces)


def rest_possible(pair: TipPair, theta: float, z_ap: float) -> ModeResult:
    """Fall phase: can the part rest on P and A′ alone (full cones, gravity)?"""
    theta, z_ap = angle(theta, "theta"), height(z_ap, pair.scale, "z_ap")
    ei = edge_at(pair.part, pair.i, theta)
    p_ap = ei.point_at_height(z_ap)
    contacts = [
        Contact("P", (0.0, 0.0), (0.0, 1.0), pair.mu_s),
        Contact("A'", tuple(p_ap), tuple(ei.normal), pair.mu_t, (pair.v_l, 0.0)),
    ]
    f = forces_lp(contacts, ["full", "full"], com=com_at(pair, theta), scale=pair.scale)
    return ModeResult("rest", f is not None, ("full", "full"), forces=f)


def pushing_modes(pair: TipPair, z_ap: float) -> dict[str, ModeResult]:
    """Pushing phase at θ = 0 with contacts v_1 = P, v_2 (table) and A′ on e_i.

    ``"sliding"``: twist (v_L, 0, 0), v_1 and v_2 slide right, A′ sticks (intended), v_1
    carrying at least ``pair.rear_share`` of the weight (the pushing margin).
    ``"premature rolling"``: v_1 separating, v_2 and A′ each stick or slide.
    ``"jamming"``: full cones, no gravity, N_A′ >= 1.
    """
    z_ap = height(z_ap, pair.scale, "z_ap")
    part = pair.part
    ei = edge_at(part, pair.i, 0.0)
    p_ap = ei.point_at_height(z_ap)
    v2 = part.vertices[1]
    contacts = [
        Contact("v1", (0.0, 0.0), (0.0, 1.0), pair.mu_s),
        Contact("v2", (float(v2[0]), 0.0), (0.0, 1.0), pair.mu_s),
        Contact("A'", tuple(p_ap), tuple(ei.normal), pair.mu_t, (pair.v_l, 0.0)),
    ]
    com = com_at(pair, 0.0)
    scale = pair.scale
    # sliding right along the table: t = (-1, 0), so the part moves along -t: "sliding-"
    slide = mode_possible(
        "sliding",
        contacts,
        [("sliding-",), ("sliding-",), ("sticking",)],
        com=com,
        scale=scale,
        normal_at_least={"v1": pair.rear_share} if pair.rear_share > 0 else None,
    )
    rolling = mode_possible(
        "premature rolling", contacts, [("separating",), _STATES, _STATES], com=com, scale=scale
    )
    jam = forces_lp(contacts, ["full"] * 3, com=None, normal_at_least={"A'": 1.0}, scale=scale)
    return {
        "sliding": slide,
        "premature rolling": rolling,
        "jamming": ModeResult("jamming", jam is not None, ("full",) * 3, forces=jam),
    }
