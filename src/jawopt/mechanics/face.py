"""A part vertex on a flat vertical face of the right jaw: the toppling phase's conditions
(docs/model.md §3.2, "The simplest face: a flat one").  Mechanics only — the design search
does not use it yet (issue 19).

A vertical face on the right jaw touches the part at its rightmost point, a vertex v (two
at the instants an edge lies flat on the face), and pushes it with the face's inward normal
n = (−1, 0).  K2 with that normal gives k_F = z_v (the vertex's height): the part turns
counter-clockwise iff z_v > k_A′.  K1: the vertex slides up the face (σ = −1 for x_v > 0,
t = n turned +90° = (0, −1)).  The conditions at each angle are the tip's, with F in A's
place: the rolling mode possible (every sampled jaw friction), neither the wedge (full
cones, no gravity, N_F ≥ 1) nor the pinch (P lifted, full tip cones, gravity).

The fast path (:func:`face_conditions`) is the tip-on-edge machinery of
:mod:`jawopt.mechanics.functions` on frames whose toppling contact is the vertex with the
face's normal (a contact line p0 + z u with u = 0); the reference is the contact-mode LPs of
:mod:`jawopt.mechanics.modes` on the same contacts (:func:`face_conditions_lp`), and the two
agree (``tests/mechanics/test_face.py``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.geometry.transforms import rotate_many
from jawopt.mechanics import functions as fn
from jawopt.mechanics.cones import in_cone
from jawopt.mechanics.functions import TipPair
from jawopt.part import Part

__all__ = ["FaceConditions", "face_conditions", "face_conditions_lp", "rightmost_vertex"]

_FACE_NORMAL = np.array([-1.0, 0.0])


@dataclass(frozen=True)
class FaceConditions:
    """Per angle: where the face touches and which of the toppling conditions hold.

    Attributes (T = number of angles)
    ----------
    vertex : (T,) int, the rightmost vertex (the contact), −1 where A′ is not on e_i
    point : (T, 2) float, its position relative to P
    rolling, wedge, pinch : (T,) bool, the modes possible there (False where A′ is off e_i)
    """

    vertex: NDArray[np.intp]
    point: NDArray[np.float64]
    rolling: NDArray[np.bool_]
    wedge: NDArray[np.bool_]
    pinch: NDArray[np.bool_]

    @property
    def rolls(self) -> NDArray[np.bool_]:
        """Rolling possible and neither a wedge nor a pinch (the toppling phase's test)."""
        return self.rolling & ~self.wedge & ~self.pinch


def rightmost_vertex(part: Part, thetas: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """The vertex with the largest x at each angle (the lower-numbered one of a tie) and
    its position: ((T,), (T, 2))."""
    th = np.atleast_1d(np.asarray(thetas, dtype=float))
    verts = rotate_many(part.vertices, th)  # (T, n, 2)
    k = np.argmax(verts[..., 0], axis=1)
    return k.astype(np.intp), verts[np.arange(len(th)), k]


def face_conditions(pair: TipPair, thetas: ArrayLike, z_ap: float) -> FaceConditions:
    """The toppling conditions of the face contact at each angle, with A′ on e_i of
    ``pair`` at height ``z_ap`` (``pair.j`` is not used: the face touches whichever vertex
    is rightmost); rolling at ``pair.mu_t``, the wedge and the pinch at it too (call with
    the largest jaw friction for those, as the toppling phase does)."""
    th = np.atleast_1d(np.asarray(thetas, dtype=float))
    k, point = rightmost_vertex(pair.part, th)
    j = (pair.i + 1) % pair.part.n if pair.j == pair.i else pair.j  # any other edge
    base = TipPair.trusted(pair.part, pair.i, j, pair.mu_s, pair.mu_t)
    count = len(th)
    rolling = np.zeros(count, dtype=bool)
    wedge = np.zeros(count, dtype=bool)
    pinch = np.zeros(count, dtype=bool)
    vertex = np.full(count, -1, dtype=np.intp)
    st = fn._setups([base] * count, count)
    f = None if st is None else fn._frames(st, th, z_ap)
    if f is None or f.count == 0:  # no angle, or A′ off e_i at every one
        return FaceConditions(vertex, point, rolling, wedge, pinch)
    where = f.where
    p = point[where]
    f = dataclasses.replace(
        f,
        n_j=np.broadcast_to(_FACE_NORMAL, (f.count, 2)).copy(),
        p0=p.copy(),
        u=np.zeros((f.count, 2)),
        lo=p[:, 1].copy(),
        hi=p[:, 1].copy(),
    )
    v = np.arange(f.count, dtype=np.intp)
    z = np.zeros(f.count)  # any height: the contact line has no length (u = 0)
    rolling[where] = fn.rolls_at(base, f, v, z)
    for flag, is_wedge in ((wedge, True), (pinch, False)):
        flag[where] = in_cone(
            fn.full_cone_rhs(base, f, v, wedge=is_wedge),
            fn.full_cone_columns(base, f, v, z, wedge=is_wedge),
        )
    vertex[where] = k[where]
    return FaceConditions(vertex, point, rolling, wedge, pinch)


def face_conditions_lp(pair: TipPair, theta: float, z_ap: float) -> tuple[bool, bool, bool]:
    """(rolling, wedge, pinch) of the face contact at one angle by the contact-mode LPs
    (the reference; A′ must be on e_i at ``z_ap``)."""
    from jawopt.mechanics.contacts import edge_at
    from jawopt.mechanics.modes import (
        _STATES,
        Contact,
        com_at,
        mode_possible,
        pinch_mode,
        wedge_mode,
    )

    _, point = rightmost_vertex(pair.part, [theta])
    e = edge_at(pair.part, pair.i, theta)
    contacts = [
        Contact("P", (0.0, 0.0), (0.0, 1.0), pair.mu_s),
        Contact("A'", tuple(e.point_at_height(z_ap)), tuple(e.normal), pair.mu_t, (pair.v_l, 0.0)),
        Contact(
            "A", (float(point[0, 0]), float(point[0, 1])), (-1.0, 0.0), pair.mu_t, (-pair.v_r, 0.0)
        ),
    ]
    com = com_at(pair, theta)
    scale = pair.scale
    rolling = mode_possible(
        "rolling", contacts, [_STATES] * 3, com=com, omega_sign=1, scale=scale
    ).possible
    return (
        bool(rolling),
        bool(wedge_mode(contacts, scale).possible),
        bool(pinch_mode(contacts, com, scale).possible),
    )
