"""The Thales result holds for every contact kind (docs/model.md §8, "Any contact").

The paper's argument looks at the toppling tip on e_2 at θ = 0.  jawopt's contacts also
include a part vertex on a jaw face and the hand-over along the right side, so the claim
"an apex strictly inside the Thales circle over the support edge has no design" needs an
argument that covers them.  It is kinematic (K2, docs/model.md §3): with P on the table and
one maintained contact on each horizontally moving jaw, ω = (v_L + v_R)/(k_A − k_A′), where
k = z − x n_z/n_x is the height at which the contact's normal line crosses the vertical
through P.  At θ = 0 every contact a right jaw can make above the table has

    k_A ≤ k(apex, n_2) = ((x₃ − ½)² + z₃² − ¼)/z₃,

negative exactly inside the circle, while every left contact has k_A′ ≥ 0; so ω < 0 —
whatever the friction, the part cannot start to roll the intended way.  At θ = 0 a
hand-over has not begun, so its first contact is one of these.  The rolling mode's
contact-mode LP (the reference, which takes any contact set) agrees.

Derivation of the bound, with the apex (x₃, z₃), the support edge from P = (0, 0) to
v_2 = (1, 0), n_2 = (−z₃, x₃ − 1)/|·| the inward normal of e_2, n_3 ∝ (z₃, −x₃) that of e_3:

* on e_2 every normal line is parallel (direction n_2), and k is affine along the edge,
  largest at its upper end, the apex: k = z₃ − x₃(1 − x₃)/z₃;
* at the apex a jaw face may press with any normal of the apex's cone that points left
  (n_x < 0): from n_2 toward straight down; as n_x → 0⁻ the line turns vertical at
  x = x₃ > 0 (inside the circle 0 < x₃ < 1), and k falls monotonically to −∞;
* at v_2 the jaw stays above the table, so its face's normal lies between −x̂ (k = 0 − 1·0
  = 0 … only for a horizontal push exactly at table height) and n_2 (k < 0): k ≤ 0; the
  horizontal push at v_2 with k = 0 = k_A′ for A′ at P is the squeeze along the table
  line (a jam, ω undefined), and for A′ above P, k_A′ > 0;
* on the left, A′ on e_3 at s·(x₃, z₃) has k = s (z₃ + x₃²/z₃) ≥ 0 (0 at P); at the apex
  from the left (normals from n_3 toward straight down) k only grows.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jawopt.mechanics.contacts import twist_two_tips
from jawopt.mechanics.modes import _STATES, Contact, mode_possible


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def _k(r, n) -> float:
    """The height where the normal line through r (direction n, n_x ≠ 0) meets x = 0."""
    return float(r[1] - r[0] * n[1] / n[0])


def _normals_between(a, b, count):
    """Unit vectors turning from a to b (the shorter way), ends included."""
    ta, tb = math.atan2(a[1], a[0]), math.atan2(b[1], b[0])
    d = (tb - ta + math.pi) % (2 * math.pi) - math.pi
    return [
        np.array([math.cos(ta + f * d), math.sin(ta + f * d)]) for f in np.linspace(0, 1, count)
    ]


def _triangle(x3, z3):
    apex = np.array([x3, z3])
    n2 = _unit((-z3, x3 - 1.0))
    n3 = _unit((z3, -x3))
    return apex, n2, n3


def _right_contacts(x3, z3, count=7):
    """(point, inward normal) of every contact kind a right jaw can make above the table
    at θ = 0: points of e_2 (tip on edge), the apex on a face (normals of its cone that
    point left), v_2 on a face above the table (normals from −x̂ to n_2)."""
    apex, n2, _ = _triangle(x3, z3)
    v2 = np.array([1.0, 0.0])
    out = [(v2 + t * (apex - v2), n2) for t in np.linspace(0.02, 1.0, count)]
    down_left = _unit((-1e-6, -1.0))
    out += [(apex, n) for n in _normals_between(n2, down_left, count)]
    out += [(v2, n) for n in _normals_between(np.array([-1.0, 0.0]), n2, count)[1:]]
    return out


def _left_contacts(x3, z3, count=7):
    """A′ on e_3 (P included) with n_3, and the apex from the left (n_3 toward down)."""
    apex, _, n3 = _triangle(x3, z3)
    out = [(s * apex, n3) for s in np.linspace(0.0, 1.0, count)]
    out += [(apex, n) for n in _normals_between(n3, _unit((1e-6, -1.0)), count)]
    return out


inside = st.tuples(st.floats(0.02, 0.98), st.floats(0.02, 0.5)).filter(
    lambda p: (p[0] - 0.5) ** 2 + p[1] ** 2 < 0.25 * (1 - 1e-3)
)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(apex=inside)
def test_the_apex_with_e2s_normal_bounds_every_right_contact(apex):
    x3, z3 = apex
    bound = ((x3 - 0.5) ** 2 + z3**2 - 0.25) / z3
    a, n2, _ = _triangle(x3, z3)
    assert _k(a, n2) == pytest.approx(bound, abs=1e-12)
    assert bound < 0
    for r, n in _right_contacts(x3, z3):
        assert _k(r, n) <= bound + 1e-9 or (r[1] == 0.0 and _k(r, n) <= 1e-12)
    for r, n in _left_contacts(x3, z3):
        assert _k(r, n) >= -1e-12


@settings(max_examples=100, deadline=None, derandomize=True)
@given(apex=inside, speeds=st.tuples(st.floats(0.2, 5.0), st.floats(0.2, 5.0)))
def test_inside_the_circle_every_pair_of_contacts_turns_the_part_clockwise(apex, speeds):
    """K2 with any jaw speeds: ω < 0 (or undefined, a squeeze) for every pair."""
    x3, z3 = apex
    for (ra, na), (rl, nl) in itertools.product(
        _right_contacts(x3, z3, 5), _left_contacts(x3, z3, 5)
    ):
        k_a, k_ap = _k(ra, na), _k(rl, nl)
        if abs(k_a - k_ap) <= 1e-12:  # the squeeze along the table line: no twist at all
            assert ra[1] == 0.0 and rl[1] == 0.0
            continue
        assert twist_two_tips(k_a, k_ap, *speeds).omega < 0


@pytest.mark.parametrize("apex", [(0.5, 0.4), (0.3, 0.3), (0.8, 0.25)])
def test_the_rolling_mode_lp_agrees_for_vertex_on_face_contacts(apex):
    """The reference: the rolling mode's LP (all 27 slip-state assignments, forces with
    gravity) finds no rolling motion with the apex or v_2 on a jaw face, at several jaw
    face angles, pushing-tip heights and frictions — including friction at v_2 that could
    lift the corner (it cannot: the twist already turns the wrong way)."""
    x3, z3 = apex
    apex_pt, _, n3 = _triangle(x3, z3)
    com = tuple((np.zeros(2) + np.array([1.0, 0.0]) + apex_pt) / 3)
    faces = [
        (r, n) for r, n in _right_contacts(x3, z3, 4) if r[1] == 0.0 or np.allclose(r, apex_pt)
    ]
    assert len(faces) >= 6
    for (r, n), s, mu_t, mu_s in itertools.product(
        faces, (0.0, 0.4), (0.0, math.tan(math.radians(10)), 0.6), (0.0, 1.0)
    ):
        contacts = [
            Contact("P", (0.0, 0.0), (0.0, 1.0), mu_s),
            Contact("A'", tuple(s * apex_pt), tuple(n3), mu_t, (1.0, 0.0)),
            Contact("A", tuple(r), tuple(n), mu_t, (-1.0, 0.0)),
        ]
        rolling = mode_possible("rolling", contacts, [_STATES] * 3, com=com, omega_sign=1)
        assert not rolling.possible, (r, n, s, mu_t, mu_s)


def test_outside_the_circle_the_bound_is_positive_and_a_contact_above_the_foot_rolls():
    """The other side of the boundary, so the tests above could fail: the apex (0.5, 0.8)
    has k(apex) > 0 and the contact just below the apex on e_2 has ω > 0 with A′ at P."""
    x3, z3 = 0.5, 0.8
    a, n2, n3 = _triangle(x3, z3)
    assert _k(a, n2) > 0
    r = np.array([1.0, 0.0]) + 0.95 * (a - np.array([1.0, 0.0]))
    assert twist_two_tips(_k(r, n2), _k(np.zeros(2), n3)).omega > 0
