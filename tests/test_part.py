"""Part validation and normalisation (docs/model.md §1)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from jawopt import InvalidPartError, NonConvexPartError, Part
from jawopt.geometry.polygon import CollinearVertexWarning, centroid, signed_area

SQUARE = [(0, 0), (1, 0), (1, 1), (0, 1)]


def test_counter_clockwise_input_is_kept():
    p = Part.from_vertices(SQUARE)
    assert_allclose(p.vertices, SQUARE)
    assert p.area == pytest.approx(1.0)
    assert_allclose(p.com, [0.5, 0.5])


def test_clockwise_input_is_reversed_and_edges_map_back():
    cw = SQUARE[::-1]
    p = Part.from_vertices(cw)
    assert signed_area(p.vertices) > 0
    # input edge k joins cw[k] and cw[k+1]; find it among the canonical edges
    for k in range(4):
        m = p.edge_from_input(k)
        ends = {tuple(x) for x in p.edge(m).tolist()}
        assert ends == {tuple(map(float, cw[k])), tuple(map(float, cw[(k + 1) % 4]))}


def test_vertices_are_read_only():
    p = Part.from_vertices(SQUARE)
    with pytest.raises(ValueError):
        p.vertices[0, 0] = 5.0
    with pytest.raises(ValueError):
        p.com[0] = 5.0


@pytest.mark.parametrize(
    ("vertices", "match"),
    [
        ([(0, 0), (1, 0)], "at least 3 vertices, got 2"),
        ([], "at least 3 vertices, got 0"),
        ([(0, 0), (1, 0), (float("nan"), 1)], "finite number"),
        ([(0, 0), (1, 0), (float("inf"), 1)], "finite number"),
        ([(0, 0), (1, 0), (1, 1), (1, 0)], "coincide"),
        ([(0, 0), (1, 0), (2, 0)], "zero area"),
        ([(0, 0), (1, 1), (1, 0), (0, 1)], "intersects itself"),
        ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], r"\(n, 2\)"),
        ("abc", r"\(n, 2\)|numbers"),
    ],
)
def test_bad_outlines_are_rejected_with_a_clear_message(vertices, match):
    with pytest.raises(InvalidPartError, match=match):
        Part.from_vertices(vertices)


def test_non_convex_outline_offers_its_hull():
    arrow = [(0, 0), (2, 0), (2, 2), (1, 0.5), (0, 2)]
    with pytest.raises(NonConvexPartError, match="not convex") as info:
        Part.from_vertices(arrow)
    hull = info.value.hull
    assert_allclose(sorted(map(tuple, hull)), sorted([(0, 0), (2, 0), (2, 2), (0, 2)]))
    assert "convex projection" in str(info.value)
    # the offered hull is itself a valid part
    Part.from_vertices(hull)


def test_collinear_vertices_are_dropped_with_a_warning():
    with pytest.warns(CollinearVertexWarning, match=r"dropped collinear vertices \[1\]"):
        p = Part.from_vertices([(0, 0), (0.5, 0), (1, 0), (1, 1), (0, 1)])
    assert p.n == 4
    assert p.n_input == 5
    assert p.edge_from_input(0) == p.edge_from_input(1) == 0
    assert p.input_edge(0) == (0, 1)


@pytest.mark.parametrize(
    ("com", "match"),
    [
        ((2.0, 0.5), "outside"),
        ((1.0, 0.5), "on the outline"),
        ((0.5, float("nan")), "finite"),
        ((0.5,), "two finite numbers"),
    ],
)
def test_com_must_be_strictly_inside(com, match):
    with pytest.raises(InvalidPartError, match=match):
        Part.from_vertices(SQUARE, com=com)


def test_default_com_is_the_area_centroid():
    tri = [(0, 0), (3, 0), (0, 3)]
    assert_allclose(Part.from_vertices(tri).com, [1.0, 1.0])
    # far from the origin the centroid stays accurate
    shifted = np.array(tri) + 1e6
    assert_allclose(centroid(shifted), [1e6 + 1, 1e6 + 1], rtol=0, atol=1e-8)


def test_exterior_angles_sum_to_two_pi():
    p = Part.from_vertices([(0, 0), (4, 0), (5, 2), (2, 4), (-1, 2)])
    assert sum(p.exterior_angle(k) for k in range(p.n)) == pytest.approx(2 * np.pi)


def test_transforms_keep_numbering():
    p = Part.from_vertices([(0, 0), (4, 0), (5, 2), (2, 4)])
    q = p.transformed(0.3, (1.0, 2.0))
    assert_allclose(
        np.linalg.norm(q.vertices - q.vertices[0], axis=1),
        np.linalg.norm(p.vertices - p.vertices[0], axis=1),
    )
    m = p.mirrored()
    assert signed_area(m.vertices) > 0
    assert_allclose(sorted(m.vertices[:, 0]), sorted(-p.vertices[:, 0]))
    r = p.reindexed(2)
    assert_allclose(r.vertices[0], p.vertices[2])
    assert r.edge_from_input(2) == 0
