"""A part vertex on a flat vertical face of the right jaw (jawopt.mechanics.face): the fast
path against the contact-mode LPs, and K2's sign by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jawopt.generate import random_instance
from jawopt.mechanics.contacts import edge_at, left_chain, theta_t
from jawopt.mechanics.face import face_conditions, face_conditions_lp, rightmost_vertex
from jawopt.mechanics.functions import TipPair
from jawopt.part import Part

TAN10 = math.tan(math.radians(10))


def _case(seed: int, draw: np.random.Generator):
    """A generated part, a left-chain edge at θ = 0, an angle in [0, θ_t] and a pushing
    height on that edge there (None when the edge has no height span at that angle)."""
    part = random_instance(3 + seed % 8, seed=seed).canonical
    i = int(draw.choice(left_chain(part, 0.0)))
    th = float(draw.uniform(0.0, max(theta_t(part), 0.05)))
    e = edge_at(part, i, th)
    lo, hi = sorted((float(e.a[1]), float(e.b[1])))
    if hi - lo < 1e-6 * part.scale:
        return None
    z = lo + float(draw.uniform(0.02, 0.98)) * (hi - lo)  # off the vertices
    return part, i, th, z


@settings(max_examples=400, deadline=None)
@given(
    seed=st.integers(0, 400),
    draw_seed=st.integers(0, 2**32 - 1),
    jaw_deg=st.sampled_from([0.0, 5.0, 10.0, 20.0]),
    table_deg=st.sampled_from([2.0, 10.0, 30.0]),
)
def test_the_fast_path_agrees_with_the_lps(seed, draw_seed, jaw_deg, table_deg):
    case = _case(seed, np.random.default_rng(draw_seed))
    if case is None:
        return
    part, i, th, z = case
    pair = TipPair(
        part,
        i,
        (i + 1) % part.n,
        math.tan(math.radians(table_deg)),
        math.tan(math.radians(jaw_deg)),
    )
    fast = face_conditions(pair, [th], z)
    assert fast.vertex[0] >= 0  # A′ is on e_i at z
    got = (bool(fast.rolling[0]), bool(fast.wedge[0]), bool(fast.pinch[0]))
    assert got == face_conditions_lp(pair, th, z)


def test_many_angles_at_once_are_each_angle_alone():
    draw = np.random.default_rng(7)
    part, i, _, _ = _case(11, draw) or pytest.fail("no case")
    e0 = edge_at(part, i, 0.0)
    z = 0.3 * abs(float(e0.b[1] - e0.a[1])) + min(float(e0.a[1]), float(e0.b[1]))
    pair = TipPair(part, i, (i + 1) % part.n, TAN10, TAN10)
    thetas = np.linspace(0.0, theta_t(part), 9)
    many = face_conditions(pair, thetas, z)
    for k, th in enumerate(thetas):
        one = face_conditions(pair, [th], z)
        assert (many.rolling[k], many.wedge[k], many.pinch[k], many.vertex[k]) == (
            one.rolling[0],
            one.wedge[0],
            one.pinch[0],
            one.vertex[0],
        )


def test_k2_a_face_vertex_below_the_pushing_tips_line_turns_the_part_the_wrong_way():
    # the 2 × 1 box (wide) at θ = 5°: its lower right corner (2 cos θ, 2 sin θ) is the
    # rightmost point, k_F = 2 sin 5° = 0.174.  A′ on the left edge e_3 (from (0, 1) down to
    # P) at height z: the edge's normal is (cos θ, sin θ) and its point (−z tan θ, z), so
    # k_A′ = z + z tan²θ = z / cos²θ.  K2: counter-clockwise iff k_F > k_A′, whatever the
    # friction — so z = 0.3 (k_A′ = 0.302) cannot roll, z = 0.05 (k_A′ = 0.050) may.
    box = Part.from_vertices([(0, 0), (2, 0), (2, 1), (0, 1)])
    th = math.radians(5.0)
    k, point = rightmost_vertex(box, [th])
    assert k[0] == 1 and point[0] == pytest.approx([2 * math.cos(th), 2 * math.sin(th)])
    for mu in (0.0, TAN10, 1.0):
        pair = TipPair(box, 3, 1, 1.0, mu)
        high = face_conditions(pair, [th], 0.3)
        assert not high.rolling[0] and face_conditions_lp(pair, th, 0.3)[0] is False
    low = face_conditions(TipPair(box, 3, 1, 1.0, TAN10), [th], 0.05)
    assert bool(low.rolling[0]) == face_conditions_lp(TipPair(box, 3, 1, 1.0, TAN10), th, 0.05)[0]


def test_a_pushing_height_off_its_edge_decides_nothing():
    box = Part.from_vertices([(0, 0), (2, 0), (2, 1), (0, 1)])
    out = face_conditions(TipPair(box, 3, 1, TAN10, TAN10), [0.1], 5.0)  # above the box
    assert out.vertex[0] == -1 and not (out.rolling[0] or out.wedge[0] or out.pinch[0])
