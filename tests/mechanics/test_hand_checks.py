"""Hand-checkable cases, with their derivation, against the fast path and the LPs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jawopt import Part
from jawopt.mechanics import (
    TipPair,
    edge_at,
    jamming_height,
    possible_modes,
    rolling_height,
    rolling_set,
    theta_t,
    twist_two_tips,
)

MU = math.tan(math.radians(10))


@pytest.mark.parametrize("w", [0.5, 1.0, 2.0])
@pytest.mark.parametrize("theta_deg", [12, 25])
@pytest.mark.parametrize("mu_t", [0.0, MU, 0.4])
def test_rectangle_closed_form(w, theta_deg, mu_t):
    """A w-wide rectangle with vertical sides, A′ on the left face at z_A′, A on the right.

    Rotated by θ, the right face is the line through v_2 = w(cos θ, sin θ) with unit
    direction u = (−sin θ, cos θ).  With the pushing tip low on the left face the part
    rolls once the toppling force's line passes above P's friction-cone vertex; the
    binding vertex is P0 = f_sl ∩ f_pl, which for vertical faces sits at height z_A′ on
    the left face's normal line through A′, so the toppling cone edge (inward normal −u⊥
    tilted by φ_t) must pass above it: projecting P0 along d_t onto the right face gives
    H = z_A′ + w sin θ + μ_t w cos θ — independent of μ_s and of the COM (tests/data/vectors.md).
    Valid while θ < θ_t (then P slides right) and θ >= φ_s for J = H.
    """
    part = Part.from_vertices([(0, 0), (w, 0), (w, 2 * w), (0, 2 * w)])
    th = math.radians(theta_deg)
    if th >= theta_t(part):
        pytest.skip("beyond θ_t")
    for z_ap in (0.0, 0.03 * w):
        for mu_s in (0.0, MU, 0.5):
            h = rolling_height(TipPair(part, 3, 1, mu_s, mu_t), th, z_ap)
            assert h == pytest.approx(z_ap + w * math.sin(th) + mu_t * w * math.cos(th), abs=1e-9)


def test_square_theta_t_and_g_point():
    """Unit square, COM (½, ½): η = 45°, so θ_t = 90° − η = 45°.  With z_A′ = 0 and μ = 0,
    H = J = the height of the foot of the perpendicular from P on the right face, sin θ."""
    sq = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
    assert math.degrees(theta_t(sq)) == pytest.approx(45)
    for theta in (5, 20, 35):
        th = math.radians(theta)
        pair = TipPair(sq, 3, 1, 0.0, 0.0)
        assert rolling_height(pair, th, 0.0) == pytest.approx(math.sin(th), abs=1e-12)
        assert jamming_height(pair, th, 0.0) == pytest.approx(math.sin(th), abs=1e-12)


def _k2_check(part, i, j, theta, z_ap, z_a, mu):
    pair = TipPair(part, i, j, mu, mu)
    res = possible_modes(pair, theta, z_ap, z_a)["rolling"]
    ei, ej = edge_at(part, i, theta), edge_at(part, j, theta)
    tw = twist_two_tips(float(ej.k_value(z_a)), float(ei.k_value(z_ap)))
    return pair, res, tw, ei.point_at_height(z_ap)[0]


def test_pushing_edge_overhangs_the_pivot():
    """Left edge from (−0.5, 1) to P: A′ at height z sits at x = −z/2 < 0.  By K1 the part
    moves *down* relative to A′ (its tangent t = (−½, 1)/|·| points up), so A′ slides in
    state "sliding-" and friction on the part acts up the edge.  The LP finds the same
    state and the K2 twist; the closed form agrees on the heights."""
    part = Part.from_vertices([(0, 0), (1, 0), (1, 1), (-0.5, 1)])
    th, z_ap, z_a = math.radians(10), 0.2, 1.0  # rolling set [0.857103, 1.15846]
    pair, res, tw, x_ap = _k2_check(part, 3, 1, th, z_ap, z_a, MU)
    assert x_ap < 0
    assert res.possible and res.states[1] == "sliding-"
    assert res.twist[2] == pytest.approx(tw.omega, rel=1e-6)
    assert res.twist[0] == pytest.approx(tw.v_px, rel=1e-6)
    assert rolling_set(pair, th, z_ap).contains(z_a)


def test_pushing_edge_leans_in_over_the_pivot():
    """Left edge from (0.4, 1.5) to P: A′ at height z sits at x = 0.4 z/1.5 > 0, so the part
    moves *up* relative to A′ (state "sliding+", friction on the part down the edge) — the
    case the literal critical-polygon construction gets wrong."""
    part = Part.from_vertices([(0, 0), (2, 0), (1.6, 1.5), (0.4, 1.5)])
    th, z_ap = math.radians(8), 0.3
    pair = TipPair(part, 3, 1, MU, MU)
    s = rolling_set(pair, th, z_ap)
    assert not s.empty
    z_a = 0.5 * (s.lo + s.hi)
    pair, res, tw, x_ap = _k2_check(part, 3, 1, th, z_ap, z_a, MU)
    assert x_ap > 0
    assert res.possible and res.states[1] == "sliding+"
    assert res.twist[2] == pytest.approx(tw.omega, rel=1e-6)
    # just below H the LP finds no rolling mode either
    below = s.lo - 1e-4
    if below > min(edge_at(part, 1, th).a[1], edge_at(part, 1, th).b[1]):
        assert not possible_modes(pair, th, z_ap, below)["rolling"].possible


@pytest.mark.slow
def test_pivot_slides_left_when_k_sum_is_negative():
    """K2: under symmetric closing P slides left iff k_A + k_A′ < 0 (possible when A′ is on
    an edge not incident to P).  Among random configurations, every rolling height with
    k_A + k_A′ < 0 has the LP put P in state "sliding+" (the part moves along +t = −x)."""
    from jawopt.mechanics.agreement import random_configuration

    rng = np.random.default_rng(1)
    found = 0
    for _ in range(1500):
        cfg = random_configuration(rng)
        pair = cfg.pair
        s = rolling_set(pair, cfg.theta, cfg.z_ap)
        if s.empty or s.length == 0:
            continue
        z_a = 0.5 * (s.lo + s.hi)
        ei, ej = edge_at(pair.part, pair.i, cfg.theta), edge_at(pair.part, pair.j, cfg.theta)
        k_a, k_ap = float(ej.k_value(z_a)), float(ei.k_value(cfg.z_ap))
        if k_a + k_ap >= -1e-6:
            continue
        res = possible_modes(pair, cfg.theta, cfg.z_ap, z_a)["rolling"]
        assert res.possible
        assert res.states[0] == "sliding+" and res.twist[0] < 0
        assert res.twist[0] == pytest.approx(twist_two_tips(k_a, k_ap).v_px, rel=1e-6)
        found += 1
        if found >= 8:
            break
    assert found >= 8


def test_rolling_kinematics_matches_the_lp_states():
    """K2's twist and the K1 slip signs agree with the LP's chosen states (a case of
    tests/data/vectors.md)."""
    from jawopt.mechanics.contacts import rolling_kinematics

    sq = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
    tw, signs = rolling_kinematics(sq, 3, 1, math.radians(20), 0.05, 0.95)
    assert (tw.v_px, tw.omega) == pytest.approx((1.179218, 3.165068), abs=1e-6)
    res = possible_modes(TipPair(sq, 3, 1, MU, MU), math.radians(20), 0.05, 0.95)["rolling"]
    names = {1: "sliding+", -1: "sliding-", 0: "sticking"}
    assert tuple(names[signs[k]] for k in ("P", "A'", "A")) == res.states


def test_chain_contact_picks_the_outermost_point():
    from jawopt.mechanics.contacts import chain_contact

    hexagon = Part.from_vertices([(0, 0), (2, 0), (3, 1), (2, 2), (0, 2), (-1, 1)])
    k, p = chain_contact(hexagon, 0.0, 0.5, -1)
    assert k == 5 and p == pytest.approx([-0.5, 0.5])
    k, p = chain_contact(hexagon, 0.0, 1.5, +1)
    assert k == 2 and p == pytest.approx([2.5, 1.5])
    assert chain_contact(hexagon, 0.0, 2.5, +1) is None


@pytest.mark.parametrize("mu_s", [0.05, 0.2, 0.5])
@pytest.mark.parametrize("mu_t", [0.0, 0.1, 0.3])
@pytest.mark.parametrize("z_f", [0.3, 0.8, 1.5])
def test_final_push_against_one_vertical_face(mu_s, mu_t, z_f):
    """The part leans left on P (COM at x_c < 0) and touches the left jaw at one point
    (x_f, z_f) of a vertical face (inward normal (1, 0)); the face force is (F, G), |G| <= μ_t F.

    Sliding right at μ_s: F = μ_s N, N + G = W, and moments about P
    x_f G − z_f F − x_c W = 0, so G = W (z_f μ_s + x_c) / (x_f + z_f μ_s); the push is
    possible iff |G| <= μ_t F = μ_t μ_s (W − G) and N = W − G >= 0.
    """
    from jawopt.mechanics.phases import final_push

    part = Part.from_vertices([(0, 0), (1, 0), (0.2, 1.0)])
    radius, phi = math.hypot(*part.com), math.atan2(part.com[1], part.com[0])
    x_f = -0.35
    seen = set()
    # lean x_c around the balance value −z_f μ_s (G = 0), reached by turning the part
    for delta in np.linspace(-0.6, 0.6, 25):
        x_c = -z_f * mu_s * (1 + delta)
        if abs(x_c) >= radius:
            continue
        th = math.acos(x_c / radius) - phi
        if not 0 < th < math.pi / 2:
            continue
        g = (z_f * mu_s + x_c) / (x_f + z_f * mu_s)  # per unit weight
        if abs(abs(g) - mu_t * mu_s * (1 - g)) < 1e-6:
            continue  # on the boundary: either verdict is right
        expect = abs(g) <= mu_t * mu_s * (1 - g) and 1 - g >= 0
        why = final_push(
            part,
            th,
            np.array([[x_f, z_f]]),
            np.array([[1.0, 0.0]]),
            mu_s_max=mu_s,
            mu_t_min=mu_t,
            mu_t_max=mu_t,
        )
        slides = why is None or "cannot slide" not in why.text()
        assert slides == expect, (math.degrees(th), x_c, g, why)
        seen.add(bool(expect))
    if mu_t > 0 and z_f * mu_s < 0.3:
        assert seen == {True, False}  # the sweep crosses the boundary


@pytest.mark.parametrize(("mu_s", "jams"), [(0.2, False), (0.5, True)])
def test_final_push_jams_when_the_face_force_line_falls_in_the_table_cone(mu_s, jams):
    """A frictionless face at r = (−0.35, 1) whose normal points along r → P: without
    gravity the face force and the table force at P balance iff they lie on the line
    through r and P, i.e. iff the table cone holds (−0.35, 1): μ_s >= 0.35."""
    from jawopt.mechanics.phases import final_push

    part = Part.from_vertices([(0, 0), (1, 0), (0.2, 1.0)])
    n = np.array([0.35, -1.0]) / math.hypot(0.35, 1.0)
    why = final_push(
        part,
        math.radians(30),
        np.array([[-0.35, 1.0]]),
        n[None],
        mu_s_max=mu_s,
        mu_t_min=0.0,
        mu_t_max=0.0,
    )
    assert (why is not None and why.what == "jam" and "jams" in why.text()) == jams


def _ladder(part, theta, a, b, normal):
    """The ladder condition in closed form for one frictionless face (μ_t = 0) from a to b
    (canonical frame at θ) with inward normal n: a force F n at r on the face, the table's
    (T, N) at P, gravity 1 at the COM.  F (r × n) = x_c, N = 1 − F n_z, |T| = F |n_x|, so the
    friction needed, F |n_x| / (1 − F n_z), grows with F: the best r is the end of the face
    with the largest r × n (the least F)."""
    c, s = math.cos(theta), math.sin(theta)
    x_c = c * part.com[0] - s * part.com[1]
    best = math.inf
    for r in (a, b):
        cross = r[0] * normal[1] - r[1] * normal[0]
        if cross == 0:
            continue
        f = x_c / cross
        if f < 0 or 1 - f * normal[1] <= 0:
            continue
        best = min(best, f * abs(normal[0]) / (1 - f * normal[1]))
    return best


@pytest.mark.parametrize("seed", range(12))
def test_lean_friction_is_the_ladder_condition_for_a_frictionless_face(seed):
    """The least table friction that holds a part leaning on one frictionless flush face
    at θ_d (the lean after the fall) equals the ladder condition in closed form, on random
    parts, edges and angles past θ_t (the COM beyond the pivot)."""
    from jawopt.generate import random_convex_polygon
    from jawopt.mechanics.contacts import edge_at, theta_t
    from jawopt.mechanics.phases import lean_friction
    from jawopt.poses import place_on_edge, stable_poses

    rng = np.random.default_rng(seed)
    raw = Part.from_vertices(random_convex_polygon(6, rng=seed) * 10)
    part = place_on_edge(raw, stable_poses(raw)[0].edge)
    checked = 0
    for k in range(1, part.n):
        theta = theta_t(part) + rng.uniform(0.02, 0.4)
        e = edge_at(part, k, theta)
        if e.normal[0] <= 1e-6:  # faces the left jaw only when its normal points right
            continue
        a, b = e.point_at_height(e.heights(0.0)[0]), e.point_at_height(e.heights(0.0)[1])
        pts, nrm = np.array([a, b]), np.array([e.normal, e.normal])
        expect = _ladder(part, theta, a, b, e.normal)
        got = lean_friction(part, theta, pts, nrm, mu_t=0.0)
        if math.isinf(expect):
            assert math.isinf(got) or got > 50
        else:
            assert got == pytest.approx(expect, rel=1e-6, abs=1e-9)
            checked += 1
    assert checked >= 1  # some edge faced the left jaw with a finite ladder friction


def test_a_vertical_face_needs_the_classic_ladder_friction():
    """A face on a vertical edge of a part leaning past its pivot: μ_s* = |x_c| / z_top —
    the classic ladder against a frictionless wall, with the contact at the face's top."""
    from jawopt.mechanics.phases import lean_friction

    # a part whose COM sits left of P (x_c = -0.3) and whose left face is vertical at x = -1,
    # from z = 0.5 to z = 2 (the part itself is irrelevant beyond its COM)
    part = Part.from_vertices([(-1, 0.5), (0, 0), (0.5, 1), (-1, 2)], com=(-0.3, 0.8))
    pts, nrm = np.array([[-1.0, 0.5], [-1.0, 2.0]]), np.array([[1.0, 0.0], [1.0, 0.0]])
    assert lean_friction(part, 0.0, pts, nrm, mu_t=0.0) == pytest.approx(0.3 / 2.0, rel=1e-6)
    # jaw friction helps: the face can also push up
    assert lean_friction(part, 0.0, pts, nrm, mu_t=0.2) < 0.3 / 2.0
