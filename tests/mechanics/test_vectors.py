"""Known answers of tests/data/vectors.md (what each number means, and its conventions),
fast path and LP reference alike."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from jawopt import Part
from jawopt.mechanics import (
    TipPair,
    jamming_height,
    possible_modes,
    pushing_safe_set,
    rest_possible,
    rest_windows,
    rolling_height,
    rolling_set,
    theta_t,
)

MU = math.tan(math.radians(10))
SQUARE = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])


def rect(w, h):
    return Part.from_vertices([(0, 0), (w, 0), (w, h), (0, h)])


def tri(x3, z3):
    return Part.from_vertices([(0, 0), (1, 0), (x3, z3)])


def test_theta_t_of_the_square_and_rectangles():
    assert math.degrees(theta_t(SQUARE)) == pytest.approx(45)
    assert math.degrees(theta_t(rect(1, 2))) == pytest.approx(26.5651, abs=1e-4)
    assert math.degrees(theta_t(rect(2, 1))) == pytest.approx(63.4349, abs=1e-4)


SQUARE_H = {  # θ: (H at z_A′ = 0, μ = tan 10°; H = J at μ = 0, z_A′ = 0)
    10: (0.347296, 0.173648),
    20: (0.507713, 0.342020),
    30: (0.652704, 0.500000),
    40: (0.777862, 0.642788),
}


@pytest.mark.parametrize("theta", sorted(SQUARE_H))
@pytest.mark.parametrize("z_ap", [0.0, 0.05, 0.10])
def test_square_rolling_and_jamming_functions(theta, z_ap):
    th = math.radians(theta)
    pair = TipPair(SQUARE, 3, 1, MU, MU)
    h, h0 = SQUARE_H[theta]
    assert rolling_height(pair, th, z_ap) == pytest.approx(h + z_ap, abs=1e-6)
    assert jamming_height(pair, th, z_ap) == pytest.approx(h + z_ap, abs=1e-6)  # = H for θ >= φ_s
    frictionless = TipPair(SQUARE, 3, 1, 0.0, 0.0)
    assert rolling_height(frictionless, th, z_ap) == pytest.approx(h0 + z_ap, abs=1e-6)
    assert jamming_height(frictionless, th, z_ap) == pytest.approx(h0 + z_ap, abs=1e-6)


@pytest.mark.parametrize(
    ("z_ap", "h", "j"),
    [(0.0, 0.176327, 0.176327), (0.05, 0.226327, 0.229536), (0.10, 0.276327, 0.282745)],
)
def test_square_at_theta_zero(z_ap, h, j):
    pair = TipPair(SQUARE, 3, 1, MU, MU)
    assert rolling_height(pair, 0.0, z_ap) == pytest.approx(h, abs=1e-6)
    assert jamming_height(pair, 0.0, z_ap) == pytest.approx(j, abs=1e-6)
    assert rolling_height(TipPair(SQUARE, 3, 1, 0, 0), 0.0, z_ap) == pytest.approx(z_ap, abs=1e-9)


def test_square_j_minus_h_closed_form_below_phi_s():
    # J − H = 2 μ_t z_A′ τ/(1 − μ_t τ), τ = tan(φ_s − θ), for θ < φ_s
    th, z_ap = math.radians(5), 0.05
    pair = TipPair(SQUARE, 3, 1, MU, MU)
    tau = math.tan(math.radians(10) - th)
    h, j = rolling_height(pair, th, z_ap), jamming_height(pair, th, z_ap)
    assert h == pytest.approx(0.312812, abs=1e-6)
    assert j == pytest.approx(0.314379, abs=1e-6)
    assert j - h == pytest.approx(2 * MU * z_ap * tau / (1 - MU * tau), abs=1e-9)


def test_h_does_not_depend_on_mu_s_for_the_square():
    for mu_s in (0.0, 0.1, 0.5, 1.0):
        pair = TipPair(SQUARE, 3, 1, mu_s, MU)
        assert rolling_height(pair, math.radians(20), 0.05) == pytest.approx(0.557713, abs=1e-6)


@pytest.mark.parametrize(
    ("theta", "z_ap", "z_a", "twist", "normals"),
    [
        (20, 0.05, 0.95, (1.179218, 3.165068), (0.907604, 0.921020, 0.739035)),
        (40, 0.10, 0.99, (1.809021, 4.747530), (0.826352, 0.843312, 0.620074)),
    ],
)
def test_square_rolling_mode_solution(theta, z_ap, z_a, twist, normals):
    res = possible_modes(TipPair(SQUARE, 3, 1, MU, MU), math.radians(theta), z_ap, z_a)["rolling"]
    assert res.possible
    assert (res.twist[0], res.twist[2]) == pytest.approx(twist, abs=1e-5)
    n = (res.forces["P"][0], res.forces["A'"][0], res.forces["A"][0])
    assert n == pytest.approx(normals, abs=1e-5)


def test_square_rolling_mode_frictionless():
    res = possible_modes(TipPair(SQUARE, 3, 1, 0, 0), math.radians(20), 0.05, 0.95)["rolling"]
    assert (res.twist[0], res.twist[2]) == pytest.approx((1.179218, 3.165068), abs=1e-5)
    n = (res.forces["P"][0], res.forces["A'"][0], res.forces["A"][0])
    assert n == pytest.approx((1, 0.503269, 0.503269), abs=1e-5)


def test_tall_rectangle_matches_the_square_below_theta_t():
    tall = rect(1, 2)
    for theta in (0, 10, 20):
        th = math.radians(theta)
        for z_ap in (0.0, 0.05):
            a = TipPair(tall, 3, 1, MU, MU)
            b = TipPair(SQUARE, 3, 1, MU, MU)
            assert rolling_height(a, th, z_ap) == pytest.approx(
                rolling_height(b, th, z_ap), abs=1e-9
            )
            assert jamming_height(a, th, z_ap) == pytest.approx(
                jamming_height(b, th, z_ap), abs=1e-9
            )


def test_flat_rectangle():
    flat = TipPair(rect(2, 1), 3, 1, MU, MU)
    for z_ap, h, j in (
        (0, 0.352654, 0.352654),
        (0.05, 0.402654, 0.405863),
        (0.1, 0.452654, 0.459072),
    ):
        assert rolling_height(flat, 0.0, z_ap) == pytest.approx(h, abs=1e-6)
        assert jamming_height(flat, 0.0, z_ap) == pytest.approx(j, abs=1e-6)
    for theta, h, h0 in (
        (10, 0.694593, 0.347296),
        (20, 1.015427, 0.684040),
        (30, 1.305407, 1.0),
        (40, 1.555724, 1.285575),
    ):
        th = math.radians(theta)
        for z_ap in (0.0, 0.05):
            assert rolling_height(flat, th, z_ap) == pytest.approx(h + z_ap, abs=1e-6)
            assert jamming_height(flat, th, z_ap) == pytest.approx(h + z_ap, abs=1e-6)
            f0 = TipPair(rect(2, 1), 3, 1, 0, 0)
            assert rolling_height(f0, th, z_ap) == pytest.approx(h0 + z_ap, abs=1e-6)


def test_flat_rectangle_cannot_reach_theta_t():
    # v_2 at θ_t stands higher than the top of e_2 at θ = 0
    part = rect(2, 1)
    th = theta_t(part)
    v2 = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]]) @ part.vertices[1]
    assert v2[1] == pytest.approx(1.788854, abs=1e-6)
    assert v2[1] > part.vertices[2][1]


def test_triangle_rolling_mode_solution():
    res = possible_modes(TipPair(tri(0.5, 1.2), 2, 1, MU, MU), math.radians(30), 0.05, 1.0)[
        "rolling"
    ]
    assert res.possible
    assert (res.twist[0], res.twist[2]) == pytest.approx((1.151256, 2.975199), abs=1e-5)
    n = (res.forces["P"][0], res.forces["A'"][0], res.forces["A"][0])
    assert n == pytest.approx((1.653072, 0.775535, 0.985174), abs=1e-5)


@pytest.mark.parametrize(
    ("part", "i", "mu_s", "mu_t", "limit"),
    [
        (rect(1, 2), 3, 0.5, 0.5, 1.25),
        (rect(1, 4), 3, MU, MU, 2.923804),
        (rect(1, 4), 3, MU, 0.0, 2.835641),
        (rect(1, 4), 3, MU, 1.0, 3.335641),
        (tri(0.5, 2), 2, 0.5, 0.5, 1.17647),
        (tri(0.5, 2), 2, 0.5, 0.0, 1.05882),
    ],
)
def test_pushing_limits(part, i, mu_s, mu_t, limit):
    safe, fails = pushing_safe_set(TipPair(part, i, 1, mu_s, mu_t))
    assert safe.lo == pytest.approx(0.0)
    assert safe.hi == pytest.approx(limit, abs=1e-5)
    assert fails["premature rolling"].lo == pytest.approx(limit, abs=1e-5)
    # the closed form for a vertical e_i: (L − c_x(1 − μ_s μ_t))/μ_s
    if part.vertices[3 if part.n == 4 else 2][0] == 0 and part.n == 4:
        c_x = part.com[0]
        assert safe.hi == pytest.approx((1 - c_x * (1 - mu_s * mu_t)) / mu_s, abs=1e-9)


@pytest.mark.parametrize("part", [SQUARE, rect(1, 2), rect(2, 1)])
@pytest.mark.parametrize("mu_t", [MU, 0.0])
def test_pushing_whole_face_safe(part, mu_t):
    safe, _ = pushing_safe_set(TipPair(part, 3, 1, MU, mu_t))
    assert_allclose(safe.spans, [(0.0, float(part.vertices[3][1]))], atol=1e-9)


def test_triangle_that_jams():
    low = tri(0.9, 0.2)  # β = 77.5°: β + φ_s + φ_t >= 90° jams
    safe, fails = pushing_safe_set(TipPair(low, 2, 1, MU, MU))
    assert safe.empty
    assert_allclose(fails["jamming"].spans, [(0.0, 0.2)], atol=1e-9)
    safe0, _ = pushing_safe_set(TipPair(low, 2, 1, MU, 0.0))
    assert_allclose(safe0.spans, [(0.0, 0.2)], atol=1e-9)


TRIANGLES = [  # apex, lowest μ = 0, lowest μ_t = tan 10°
    ((0.5, 0.8), 0.449438, 0.576235),
    ((0.5, math.sqrt(3) / 2), 0.433013, 0.565258),
    ((0.5, 1.0), 0.400000, 0.541062),
    ((0.5, 2.0), 0.235294, 0.401249),
    ((1.0, 1.0), 0.0, 0.176327),
    ((0.0, 1.0), 0.5, 0.588163),
]


@pytest.mark.parametrize(("apex", "low0", "low10"), TRIANGLES)
def test_triangles_at_theta_zero_with_the_pushing_tip_at_the_pivot(apex, low0, low10):
    part = tri(*apex)
    for mu_s in (0.0, MU, 0.8):  # μ_s is irrelevant
        s0 = rolling_set(TipPair(part, 2, 1, mu_s, 0.0), 0.0, 0.0)
        s10 = rolling_set(TipPair(part, 2, 1, mu_s, MU), 0.0, 0.0)
        assert s0.lo == pytest.approx(low0, abs=1e-6)
        assert s0.hi == pytest.approx(apex[1], abs=1e-9)
        assert s10.lo == pytest.approx(low10, abs=1e-6)
        assert jamming_height(TipPair(part, 2, 1, mu_s, MU), 0.0, 0.0) == pytest.approx(
            low10, abs=1e-6
        )


@pytest.mark.parametrize("apex", [(0.5, 0.4), (0.3, 0.3), (0.5, 0.5)])
def test_triangles_inside_or_on_the_thales_circle_have_no_height(apex):
    part = tri(*apex)
    for mu_t in (0.0, MU):
        s = rolling_set(TipPair(part, 2, 1, 0.0, mu_t), 0.0, 0.0)
        # on the circle the only candidate is the apex itself, which the model excludes
        assert s.empty or (s.lo == pytest.approx(apex[1]) and s.length == pytest.approx(0))


@pytest.mark.parametrize(("z_ap", "theta_f"), [(0.05, 46.460215), (0.10, 48.109560)])
def test_theta_f_of_the_square(z_ap, theta_f):
    pair = TipPair(SQUARE, 3, 1, MU, MU)
    w = rest_windows(pair, z_ap, math.radians(89.9))
    assert math.degrees(w.theta_f) == pytest.approx(theta_f, abs=1e-5)
    # the LP reference agrees on either side of θ_f
    assert rest_possible(pair, w.theta_f - 1e-6, z_ap).possible
    assert not rest_possible(pair, w.theta_f + 1e-6, z_ap).possible


def test_theta_f_equals_theta_t_without_offset_or_table_friction():
    assert math.degrees(
        rest_windows(TipPair(SQUARE, 3, 1, MU, MU), 0.0, 1.5).theta_f
    ) == pytest.approx(45, abs=1e-6)
    assert math.degrees(
        rest_windows(TipPair(SQUARE, 3, 1, 0.0, MU), 0.05, 1.5).theta_f
    ) == pytest.approx(45, abs=1e-6)


@pytest.mark.parametrize(("z_ap", "vectors_deg"), [(0.05, 83.55), (0.10, 77.81)])
def test_second_rest_window(z_ap, vectors_deg):
    """The first known-answer table gave 83.55° and 77.81°; the LP reference puts the
    openings at 83.5228° and 77.8022°, which our closed form reproduces.  The earlier
    figures read as sampled values (within 0.03°), so the test holds the closed form to the
    LP and to those figures within 0.05° (tests/data/vectors.md, "Corrections")."""
    pair = TipPair(SQUARE, 3, 1, MU, MU)
    w = rest_windows(pair, z_ap, math.radians(89.9))
    assert math.degrees(w.next_rest) == pytest.approx(vectors_deg, abs=0.05)
    assert not rest_possible(pair, w.next_rest - 1e-6, z_ap).possible
    assert rest_possible(pair, w.next_rest + 1e-6, z_ap).possible
